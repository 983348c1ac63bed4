"""Files that ship with the package: templates of the note and the embedded examples.

In a wheel, ``templates/`` and ``examples/`` are installed as ``calc/templates`` and
``calc/examples``; in the source tree they sit beside ``calc/``.
"""

from __future__ import annotations

from pathlib import Path

_PKG = Path(__file__).resolve().parent


def _candidates(name: str) -> tuple[Path, Path]:
    return (_PKG / name, _PKG.parent / name)


def resource_dir(name: str) -> Path:
    """The installed ``calc/<name>`` directory, else the source tree's top-level ``<name>``."""
    for cand in _candidates(name):
        if cand.is_dir():
            return cand
    raise FileNotFoundError(f"bridge-check resource directory '{name}' is missing")


def resource_file(name: str, filename: str) -> Path:
    """The file ``<name>/<filename>`` of the first resource directory that has it."""
    for cand in _candidates(name):
        if (cand / filename).is_file():
            return cand / filename
    raise FileNotFoundError(
        f"bridge-check resource '{name}/{filename}' is missing (looked in calc/ and beside it)"
    )


def default_example() -> Path:
    """Path of the embedded default example input."""
    return resource_file("examples", "default.yaml")


def template_input() -> str:
    """Text of the commented template input written by ``bridge-check init``."""
    return resource_file("examples", "template.yaml").read_text(encoding="utf-8")

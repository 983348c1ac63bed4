"""Files that ship with the package: templates of the note and the embedded examples.

In a wheel, ``templates/`` and ``examples/`` are installed as ``calc/templates`` and
``calc/examples``; in the source tree they sit beside ``calc/``.
"""

from __future__ import annotations

from pathlib import Path

_PKG = Path(__file__).resolve().parent


def resource_dir(name: str) -> Path:
    """The installed ``calc/<name>`` directory, else the source tree's top-level ``<name>``."""
    for cand in (_PKG / name, _PKG.parent / name):
        if cand.is_dir():
            return cand
    raise FileNotFoundError(f"bridge-check resource directory '{name}' is missing")


def default_example() -> Path:
    """Path of the embedded default example input."""
    return resource_dir("examples") / "default.yaml"


def template_input() -> str:
    """Text of the commented template input written by ``bridge-check init``."""
    return (resource_dir("examples") / "template.yaml").read_text(encoding="utf-8")

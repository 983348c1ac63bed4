"""Shared fixtures: paths, a valid input mapping, and a runner for the CLI in a subprocess."""

from __future__ import annotations

import copy
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

# A valid input in SI numbers: the paper's Table 1 case N = 15, l_m = 0.3 l, beta = 0.10.
_VALID = {
    "bridge": {"span": 20.0, "EI": 1.0e10, "mass_per_length": 1.0e4},
    "train": {"n_axles": 15, "spacing": 6.0, "axle_mass": 2.0e4},
}


@pytest.fixture
def repo() -> Path:
    """The repository root (examples/ lives here)."""
    return REPO


@pytest.fixture
def valid_input() -> dict:
    """A fresh, valid input mapping (safe to mutate)."""
    return copy.deepcopy(_VALID)


@pytest.fixture
def run_cli():
    """Run ``python -m calc.cli ARGS`` in ``cwd`` with the venv's python; return CompletedProcess."""

    def run(args: list[str], cwd: Path, timeout: float = 60) -> subprocess.CompletedProcess:
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH")]))
        return subprocess.run(
            [sys.executable, "-m", "calc.cli", *args],
            cwd=cwd,
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )

    return run

"""tests/test_report_worker.py and tests/test_report_pdfparts.py in a process of their own.

Their forking tests skip when another thread runs in the pytest process (the worker never forks
then), which is the case late in a full run; here they run in a fresh interpreter, so the full
suite exercises the forked worker too.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the worker forks")
def test_worker_tests_pass_in_a_fresh_process():
    env = dict(os.environ)
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "-rs",
            str(ROOT / "tests" / "test_report_worker.py"),
            str(ROOT / "tests" / "test_report_pdfparts.py"),
        ],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    tail = out.stdout[-2000:]
    assert out.returncode == 0, tail
    assert " passed" in tail and "skipped" not in tail, tail

"""Speed of the closed form: ``import calc`` and ``check_bridge(confirm=False)``.

Run: ``.venv/bin/python benchmarks/bench_closed_form.py`` from the repository root.
Prints the median wall time of ``import calc`` in a fresh interpreter (5 runs) and the median
time per call of ``check_bridge(inp, confirm=False)`` on the default example, with a BridgeInput
already loaded and from the file path. Target: <= 5 ms per call after import (issue #2).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

TARGET_MS = 5.0
IMPORT_RUNS = 5


def import_time_ms() -> list[float]:
    """Wall time of `import calc` measured inside fresh interpreters (excludes start-up)."""
    code = (
        "import time; t = time.perf_counter(); import calc; print((time.perf_counter() - t) * 1e3)"
    )
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH")]))
    out = []
    for _ in range(IMPORT_RUNS):
        r = subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            env=env,
            cwd=REPO,
            check=True,
        )
        out.append(float(r.stdout.strip()))
    return out


def per_call_ms(fn, min_calls: int = 50, min_seconds: float = 1.0) -> tuple[float, int]:
    """Median time per call [ms] over at least min_calls calls and min_seconds."""
    fn()  # warm-up (first-use imports such as pint)
    times = []
    start = time.perf_counter()
    while len(times) < min_calls or time.perf_counter() - start < min_seconds:
        t = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times), len(times)


def main() -> int:
    imp = import_time_ms()
    print(
        f"import calc (fresh interpreter, median of {IMPORT_RUNS}): "
        f"{statistics.median(imp):.1f} ms  (runs: {', '.join(f'{x:.1f}' for x in imp)})"
    )

    from calc import check_bridge, load_input
    from calc.resources import default_example

    path = default_example()
    inp = load_input(path)
    ok = True
    for label, fn in (
        ("check_bridge(BridgeInput, confirm=False)", lambda: check_bridge(inp, confirm=False)),
        ("check_bridge(path, confirm=False)", lambda: check_bridge(path, confirm=False)),
        ("load_input(path)", lambda: load_input(path)),
    ):
        med, n = per_call_ms(fn)
        flag = ""
        if label.startswith("check_bridge"):
            good = med <= TARGET_MS
            ok &= good
            flag = f"  [{'OK' if good else 'ABOVE'} target {TARGET_MS:g} ms]"
        print(f"{label:<42} median {med:7.3f} ms/call over {n} calls{flag}")
    print(f"default example: {path}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())

"""Time of a full check (confirmation + all design checks) of the default example.

Target (issue "Design verdicts"): <= 3 s on the 2-core reference machine. The first call in a
process pays numba's cache load (or compile); the figure that counts is the warm call, printed
beside it. Run: python benchmarks/bench_checks.py
"""

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from calc import check_bridge, load_input  # noqa: E402
from calc.resources import default_example  # noqa: E402


def main() -> None:
    inp = load_input(default_example())
    t0 = time.perf_counter()
    res = check_bridge(inp)
    first = time.perf_counter() - t0
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        res = check_bridge(inp)
        times.append(time.perf_counter() - t0)
    warm = statistics.median(times)
    rs = res.range_sweep
    print(f"full check, default example: first call {first:.3f} s, warm median {warm:.3f} s"
          f" (target <= 3 s) -> {'OK' if warm <= 3.0 else 'OVER'}")
    print(f"  range sweep: {len(rs.speeds)} speeds, {rs.n_modes} modes;"
          f" confirmation spectrum {res.confirmation.settings.n_speeds} speeds x 2 models")
    for c in res.checks:
        print(f"  {c.status:<4} {c.name}: {c.value if c.value is None else round(c.value, 4)}")


if __name__ == "__main__":
    main()

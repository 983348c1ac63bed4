"""Time of a full check (confirmation + all design checks) of the default example, and of the
EN 1991-2 dynamic check of the 40 m public bridge under HSLM-A (issue 11), in one run.

Targets: <= 3 s each on the 2-core reference machine (default example: issue "Design verdicts";
EN check: issue 11, all ten HSLM-A trains, both axle models, all checks, no note). The first call
in a process pays numba's cache load (or compile); the figure that counts is the warm call,
printed beside it. The EN check is also timed per axle model (forces only, masses only) so the
share of each is visible, and the EN stage alone is timed under its former scheme (one train x
model at a time) beside the current one (all side by side), interleaved. Run: python benchmarks/bench_checks.py [--quick]  (--quick: one warm
call instead of three).
"""

import json
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from calc import check_bridge, load_input  # noqa: E402
from calc.resources import default_example  # noqa: E402

EN_40 = {
    # SincBridgeDynamics.jl README bridge: span 40 m, EI = 3.09e10 x 8.59 N m^2, rhoA = 34 610
    # kg/m, zeta = 1 %; line speed 300 km/h -> speeds 144-360 km/h every 1 km/h
    "bridge": {
        "span": 40.0,
        "EI": 3.09e10 * 8.59,
        "mass_per_length": 34610.0,
        "damping_ratio": 0.01,
    },
    "train": {"n_axles": 10, "spacing": 18.0, "axle_mass": 17000.0},
    "trains": ["HSLM-A"],
    "line": {"max_speed": "300 km/h"},
    "analysis": {"models": ["force", "mass"], "confirm": False},
}


def _timed(d: dict, repeat: int) -> tuple[float, float, object]:
    t0 = time.perf_counter()
    res = check_bridge(d)
    first = time.perf_counter() - t0
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = check_bridge(d)
        times.append(time.perf_counter() - t0)
    return first, statistics.median(times), res


def _dump(dyn: object) -> str:
    """Every number of a DynamicResult but its wall time, as text (NaN compares equal)."""
    d = dyn.model_dump()  # type: ignore[attr-defined]
    d.pop("wall_time")
    return json.dumps(d, sort_keys=True)


def bench_en_schemes(repeat: int) -> None:
    """The EN stage alone (calc.dynamic.run_dynamic), former scheme (trains x models one after
    the other, each sweep on the solver's threads) against the current one (trains x models side
    by side, one thread each), interleaved in this run; the results must be identical."""
    from calc.case import build_case
    from calc.closed_form import closed_form
    from calc.dynamic import run_dynamic

    case = build_case(EN_40)
    cf = closed_form(case)
    run_dynamic(case, cf)  # warm
    times: dict[bool, list[float]] = {False: [], True: []}
    dumps = {}
    for _ in range(max(3, repeat)):
        for parallel in (False, True):
            t0 = time.perf_counter()
            st = run_dynamic(case, cf, parallel=parallel)
            times[parallel].append(time.perf_counter() - t0)
            dumps[parallel] = _dump(st.result)
    old, new = (statistics.median(times[p]) for p in (False, True))
    same = "identical" if dumps[False] == dumps[True] else "DIFFERENT"
    print(
        f"  EN stage alone (run_dynamic), warm medians of {len(times[True])}, interleaved:"
        f" one job at a time {old:.3f} s, jobs side by side {new:.3f} s -> {old / new:.2f}x;"
        f" results {same}; load average {os.getloadavg()[0]:.2f}"
    )


def bench_en(repeat: int) -> None:
    first, warm, res = _timed(EN_40, repeat)
    dyn = res.dynamic
    n = sum(len(r.speeds) for t in dyn.trains for r in t.runs)
    print(
        f"EN 1991-2 check, 40 m bridge x HSLM-A1..A10 x forces+masses: first call {first:.3f} s,"
        f" warm median {warm:.3f} s (target <= 3 s) -> {'OK' if warm <= 3.0 else 'OVER'}"
    )
    print(
        f"  {n} passages ({len(dyn.envelope_speeds)} grid speeds x {len(dyn.trains)} trains x"
        f" {len(dyn.models)} models + peak refinement), {dyn.n_modes} modes; speed resolution"
        f" at the peaks {dyn.refine_step * 3.6:g} km/h; solver DAF accuracy ~1e-4 (solver docs)"
    )
    for model in ("force", "mass"):
        d = {**EN_40, "analysis": {**EN_40["analysis"], "models": [model]}}
        _, w, r = _timed(d, 1)
        g = r.dynamic.acceleration
        print(
            f"  {model:<5} only: warm {w:.3f} s; peak {g.value:.4f} m/s^2 ({g.train},"
            f" {g.speed * 3.6:.1f} km/h)"
        )
    for c in res.checks:
        print(f"  {c.status:<4} {c.name}: {c.value if c.value is None else round(c.value, 4)}")
    bench_en_schemes(repeat)


def main() -> None:
    repeat = 1 if "--quick" in sys.argv else 3
    inp = load_input(default_example())
    t0 = time.perf_counter()
    res = check_bridge(inp)
    first = time.perf_counter() - t0
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = check_bridge(inp)
        times.append(time.perf_counter() - t0)
    warm = statistics.median(times)
    rs = res.range_sweep
    print(
        f"full check, default example: first call {first:.3f} s, warm median {warm:.3f} s"
        f" (target <= 3 s) -> {'OK' if warm <= 3.0 else 'OVER'}"
    )
    print(
        f"  range sweep: {len(rs.speeds)} speeds, {rs.n_modes} modes;"
        f" confirmation spectrum {res.confirmation.settings.n_speeds} speeds x 2 models"
    )
    for c in res.checks:
        print(f"  {c.status:<4} {c.name}: {c.value if c.value is None else round(c.value, 4)}")
    bench_en(repeat)


if __name__ == "__main__":
    main()

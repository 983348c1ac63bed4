"""Throughput of ``bridge-check batch`` on the example inventory: 1 and 2 local workers and a
2-worker dask LocalCluster, side by side in one run, all with one solver thread per worker.

Prints bridges per second (wall time, including the start of the workers), the scaling of 2
workers against 1 (target >= 1.7 on the 2-core reference machine), the mean worker seconds per
bridge, and the wall time projected for a 5 000-span inventory on 16 cores from that cost.

Accuracy: each figure is one timed run (perf_counter, resolution << 1 ms); on a shared machine
the spread between runs is set by the other load, printed as the load average before and after,
and by the CPU share each run obtained (its workers' CPU seconds / (wall x workers)); the scaling
is also printed normalised by that share. The projection uses the CPU seconds per bridge.

Run: python benchmarks/bench_batch.py [--rows N] [--repeat N] [--no-dask]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from calc.batch import run_batch  # noqa: E402
from calc.batch_io import read_defaults, read_inventory  # noqa: E402
from calc.resources import resource_dir  # noqa: E402

PROJECT_SPANS, PROJECT_CORES = 5000, 16


def _run(rows, label: str, workers: int, **kw) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        o = run_batch(rows, Path(tmp) / "r.csv", t0=t0, workers=workers, **kw)
        wall = time.perf_counter() - t0
    n = o.ran
    rate = n / wall
    cost = statistics.fmean(o.per_bridge)
    cpu = statistics.fmean(o.per_bridge_cpu)
    share = sum(o.per_bridge_cpu) / (wall * workers)
    print(
        f"  {label:<34} {n:3d} bridges  {wall:7.1f} s  {rate:6.3f} bridges/s"
        f"  per bridge: wall {cost:5.2f} s, CPU {cpu:5.2f} s; CPU share of its"
        f" {workers} core(s) {share:4.0%}  (errors {o.n_errors})"
    )
    return {"rate": rate, "cost": cost, "cpu": cpu, "wall": wall, "n": n, "share": share}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=None, help="first N rows of the inventory")
    ap.add_argument("--no-dask", action="store_true", help="skip the LocalCluster run")
    ap.add_argument(
        "--repeat",
        type=int,
        default=1,
        help="run the configurations N times, interleaved; keep each one's fastest",
    )
    args = ap.parse_args()
    ex = resource_dir("examples")
    rows = read_inventory(ex / "inventory.csv", read_defaults(ex / "inventory-defaults.yaml"))
    if args.rows:
        rows = rows[: args.rows]
    good = [r for r in rows if r.error is None]
    print(
        f"example inventory: {len(rows)} rows ({len(good)} runnable), full check of each;"
        f" cores {os.cpu_count()}, load average {os.getloadavg()[0]:.2f} at start"
    )
    # numba's on-disk cache is filled once here, so that no worker compiles the kernel
    from calc import check_bridge

    t0 = time.perf_counter()
    check_bridge(good[0].data, confirm=True)
    print(f"  warm-up (numba cache) in this process: {time.perf_counter() - t0:.1f} s")

    configs = {
        "one": ("process pool, 1 worker x 1 thread", dict(workers=1, threads=1)),
        "two": ("process pool, 2 workers x 1 thread", dict(workers=2, threads=1)),
    }
    if not args.no_dask:
        configs["dask"] = (
            "dask LocalCluster, 2 workers x 1",
            dict(workers=2, threads=1, scheduler="local"),
        )
    best: dict[str, dict] = {}
    for _ in range(max(1, args.repeat)):  # interleaved, so a burst of other load hits all alike
        for key, (label, kw) in configs.items():
            r = _run(rows, label, **kw)
            if key not in best or r["rate"] > best[key]["rate"]:
                best[key] = r
    one, two, dask = best["one"], best["two"], best.get("dask")
    speedup = two["rate"] / one["rate"]
    print(
        f"scaling 2 workers vs 1 (wall throughput): {speedup:.2f} x (target >= 1.7)"
        f" -> {'OK' if speedup >= 1.7 else 'BELOW'}"
    )
    # The same ratio with each run's wall time scaled to the CPU it was given: what the cores
    # would deliver without other load (the CPU seconds per bridge are the work itself).
    norm = (two["rate"] / two["share"]) / (one["rate"] / one["share"])
    print(
        f"scaling 2 workers vs 1, per CPU share obtained: {norm:.2f} x"
        f" (CPU s/bridge {one['cpu']:.2f} with 1 worker, {two['cpu']:.2f} with 2)"
    )
    if dask is not None:
        print(f"dask LocalCluster vs process pool (2 workers): {dask['rate'] / two['rate']:.2f} x")
    cost = one["cpu"]
    eff = speedup / 2
    hours = PROJECT_SPANS * cost / (PROJECT_CORES * min(eff, 1.0)) / 3600
    print(
        f"projection: {PROJECT_SPANS} spans x {cost:.2f} CPU s/bridge (1 train, 1 worker) on"
        f" {PROJECT_CORES} cores at the measured parallel efficiency {min(eff, 1.0):.0%}:"
        f" {hours:.2f} h wall; at 100 %: {PROJECT_SPANS * cost / PROJECT_CORES / 3600:.2f} h"
        " (x the number of trains per span for more trains)"
    )
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()

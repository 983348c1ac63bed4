"""Design workload benchmark (run: python benchmarks/bench_trains.py [--quick]).

All ten HSLM-A trains (EN 1991-2; axle lists from the recipe in tests/_solver_trains.py) x 277
speeds (40 m/s = 144 km/h to 1.2 x 350 km/h at 1 km/h steps) x moving forces and moving masses,
3 modes, 20 m span, rhoA = 15000 kg/m, EI for f_1 = 5 Hz, no damping.

Prints, all measured in this one run:
* cold compile time (empty NUMBA_CACHE_DIR, fresh interpreter);
* the workload with today's solver (exact moving forces sampled at 8 points per period of the
  top mode with quintic peak refinement; moving masses in lock-step batches, 6th-order Runge-Kutta
  with the long-passage step rule), total and per model, with its accuracy: DAF and peak
  acceleration against a reference run (forces: 4x denser sampling; masses: 4x the steps, on a
  subset);
* the same passages through the kernel as it was when the real-train work began (commit
  8191338, benchmarks/_kernel_8191338.py: fixed-step RK4 at 24 steps per period for both models,
  one call per speed; generalised only to arbitrary axle positions, at the same cost per step),
  with its accuracy against the same references, and the speed ratio old/new, in wall time
  (default threads) and in single-thread CPU time (the machine may be shared: CPU time is the
  steadier figure);
* for context, the 8191338 kernel at OLD_SPP_EQUAL steps per period (about the new accuracy), on
  the reference subset, scaled to the workload.
``--quick`` uses every 4th speed (for a smoke run); ``--no-cold`` skips the cold-compile run.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import _kernel_8191338 as _OLD  # noqa: E402
from _solver_trains import hslm_a  # noqa: E402

import solver  # noqa: E402
from solver import core  # noqa: E402

_DUMMY = (np.empty(1), np.empty(1), np.empty(1), np.empty((1, 1)), np.empty((1, 1)))

G = 9.80665
L, RHOA, F1 = 20.0, 15000.0, 5.0
EI = (2.0 * F1 * L**2 / math.pi) ** 2 * RHOA
SPEEDS = np.arange(144, 421) / 3.6  # m/s, 277 speeds
TRAINS = {i: hslm_a(i) for i in range(1, 11)}
#: Steps per period at which the 8191338 kernel (peaks at nodes, no refinement) reaches about the
#: new solver's accuracy: a sampled sinusoid's maximum is off by 1 - cos(pi / spp) ~ 1e-4 at 222.
OLD_SPP_EQUAL = 240

COLD = """
import math, sys, time, numpy as np
t = time.perf_counter()
import solver
x = np.array([0.0, 3.0, 14.0, 17.0, 20.5, 22.5])
kw = dict(EI=1e10, rhoA=1.5e4, span=20.0, axle_positions=x, axle_masses=17e3)
solver.sweep(**kw, speeds=[60.0, 61.0], model="force")
a = time.perf_counter() - t
t = time.perf_counter()
solver.sweep(**kw, speeds=[60.0, 61.0], model="mass")
b = time.perf_counter() - t
t = time.perf_counter()
solver.simulate(**kw, speed=60.0)
c = time.perf_counter() - t
print(f"import + force sweep {a:.1f} s, mass sweep (lock-step kernel) {b:.1f} s, "
      f"mass simulate (RK4 kernel) {c:.1f} s")
"""


def cold_compile():
    with tempfile.TemporaryDirectory() as d:
        env = dict(os.environ, NUMBA_CACHE_DIR=d, PYTHONPATH=ROOT)
        t = time.perf_counter()
        out = subprocess.run(
            [sys.executable, "-c", COLD], env=env, capture_output=True, text=True, timeout=900
        )
        total = time.perf_counter() - t
    return (out.stdout.strip() or out.stderr.strip()[-300:]) + f"; process total {total:.1f} s"


def kw(i):
    x, p = TRAINS[i]
    return dict(EI=EI, rhoA=RHOA, span=L, axle_positions=x, axle_masses=p / G, n_modes=3, gravity=G)


def run_new(speeds, model, **extra):
    """{train: SweepResult} and the wall time of the whole set (default threads)."""
    t = time.perf_counter()
    out = {i: solver.sweep(**kw(i), speeds=speeds, model=model, **extra) for i in TRAINS}
    return out, time.perf_counter() - t


def cpu_one_thread(fn):
    """CPU seconds of fn() run in this thread only (robust on a shared, loaded machine)."""
    t = time.thread_time()
    fn()
    return time.thread_time() - t


def _old_args(i, spp=24):
    """Arguments of the 8191338 kernel for HSLM-A{i}: its own setup (omega_i = (i pi/l)^2
    sqrt(EI/rhoA), h = T_3 / spp (its default 24), one mass for all axles - every HSLM-A axle has
    the same load)."""
    x, p = TRAINS[i]
    p = np.atleast_1d(np.asarray(p, dtype=float))
    if not np.all(p == p[0]):
        raise SystemExit(f"HSLM-A{i}: unequal axle loads; the 8191338 kernel takes one mass")
    omega = np.array([((j + 1) * math.pi / L) ** 2 * math.sqrt(EI / RHOA) for j in range(3)])
    h = 2.0 * math.pi / omega[-1] / spp
    return np.ascontiguousarray(x, dtype=float), omega, float(p[0]) / G, h


def _old_one(model, args, v):
    x, omega, mass, h = args
    return _OLD.run(model, 3, x, L, RHOA, omega, 0.0, mass, G, v, 0.0, 0.0, h, 0.0, False, *_DUMMY)


def run_legacy(speeds, model, trains=TRAINS):
    """The 8191338 kernel (benchmarks/_kernel_8191338.py) on the same passages, called as its
    solver.core did: one call per speed, speeds interleaved over the default number of threads.
    Returns {train: (daf, acc)} and the wall time."""
    from concurrent.futures import ThreadPoolExecutor

    code = _OLD.MODEL_FORCE if model == "force" else _OLD.MODEL_MASS
    nth = core._n_threads()
    out = {}
    t = time.perf_counter()
    with ThreadPoolExecutor(nth) as pool:
        for i in trains:
            args = _old_args(i)
            w = np.empty(speeds.size)
            a = np.empty(speeds.size)

            def part(j, args=args, w=w, a=a):
                for m in range(j, speeds.size, nth):
                    w[m], a[m], _, _ = _old_one(code, args, float(speeds[m]))

            list(pool.map(part, range(nth)))
            x, omega, mass, h = args
            out[i] = (w / (mass * G * L**3 / (48.0 * EI)), a)
    return out, time.perf_counter() - t


def legacy_serial(i, speeds, model, spp=24):
    code = _OLD.MODEL_FORCE if model == "force" else _OLD.MODEL_MASS
    args = _old_args(i, spp)
    return [_old_one(code, args, float(v)) for v in speeds]


def err(a, b):
    return float(np.max(np.abs(np.asarray(a) / np.asarray(b) - 1.0)))


def main():
    speeds = SPEEDS[::4] if "--quick" in sys.argv else SPEEDS
    import numba

    print(
        f"numba {numba.__version__}, {core._n_threads()} threads, {os.cpu_count()} cpus; "
        f"{len(TRAINS)} HSLM-A trains ({min(x.size for x, _ in TRAINS.values())}-"
        f"{max(x.size for x, _ in TRAINS.values())} axles) x {speeds.size} speeds "
        f"({speeds[0]:.2f}-{speeds[-1]:.2f} m/s), span {L} m, f_1 = {F1} Hz, 3 modes"
    )
    if "--no-cold" not in sys.argv:
        print(f"cold compile (empty NUMBA_CACHE_DIR, subprocess): {cold_compile()}")
    run_new(speeds[:2], "force")  # warm (cache load)
    run_new(speeds[:2], "mass")
    run_legacy(speeds[:2], "force", trains=[1])
    run_legacy(speeds[:2], "mass", trains=[1])

    f_new, t_f = run_new(speeds, "force")
    m_new, t_m = run_new(speeds, "mass")
    print(
        f"NEW  workload: forces {t_f:.2f} s + masses {t_m:.2f} s = {t_f + t_m:.2f} s "
        f"({2 * len(TRAINS) * speeds.size} passages)"
    )

    # accuracy of the new path
    f_ref, _ = run_new(speeds, "force", steps_per_period=96)
    e_fd = max(err(f_new[i].daf, f_ref[i].daf) for i in TRAINS)
    e_fa = max(err(f_new[i].acc_max, f_ref[i].acc_max) for i in TRAINS)
    print(
        f"  forces: max |DAF - ref| / ref = {e_fd:.1e}, acceleration {e_fa:.1e} "
        f"(ref: same exact solver sampled 4x denser)"
    )
    sub = speeds[::8]
    sub_idx = np.arange(speeds.size)[::8]
    trains_sub = [1, 5, 10]
    e_md = e_ma = 0.0
    for i in trains_sub:
        ref = solver.sweep(**kw(i), speeds=sub, model="mass", steps_per_period=96)
        e_md = max(e_md, err(m_new[i].daf[sub_idx], ref.daf))
        e_ma = max(e_ma, err(m_new[i].acc_max[sub_idx], ref.acc_max))
    print(
        f"  masses: max DAF error = {e_md:.1e}, acceleration {e_ma:.1e} (ref: 4x the steps, "
        f"HSLM-A{trains_sub}, {sub.size} speeds each)"
    )

    # pre-change paths on the same passages
    f_old, t_fo = run_legacy(speeds, "force")
    m_old, t_mo = run_legacy(speeds, "mass")
    print(
        f"OLD  workload (kernel of 8191338, fixed-step RK4, 24 steps/period): forces {t_fo:.2f} s + masses "
        f"{t_mo:.2f} s = {t_fo + t_mo:.2f} s"
    )
    e_ofd = max(err(f_old[i][0], f_ref[i].daf) for i in TRAINS)
    e_ofa = max(err(f_old[i][1], f_ref[i].acc_max) for i in TRAINS)
    m_ref = {
        i: solver.sweep(**kw(i), speeds=sub, model="mass", steps_per_period=96) for i in trains_sub
    }
    e_omd = max(err(m_old[i][0][sub_idx], m_ref[i].daf) for i in trains_sub)
    e_oma = max(err(m_old[i][1][sub_idx], m_ref[i].acc_max) for i in trains_sub)
    print(
        f"  old forces: DAF error {e_ofd:.1e}, acceleration {e_ofa:.1e}; old masses: DAF "
        f"error {e_omd:.1e}, acceleration {e_oma:.1e} (same references)"
    )
    # single-thread CPU time of both on the same passages (robust to other load on the machine)
    c_fn = cpu_one_thread(
        lambda: [solver.sweep(**kw(i), speeds=speeds, model="force", workers=1) for i in TRAINS]
    )
    c_mn = cpu_one_thread(
        lambda: [solver.sweep(**kw(i), speeds=speeds, model="mass", workers=1) for i in TRAINS]
    )
    c_fo = cpu_one_thread(lambda: [legacy_serial(i, speeds, "force") for i in TRAINS])
    c_mo = cpu_one_thread(lambda: [legacy_serial(i, speeds, "mass") for i in TRAINS])
    print(
        f"CPU, one thread: new forces {c_fn:.2f} s + masses {c_mn:.2f} s = {c_fn + c_mn:.2f} s; "
        f"old forces {c_fo:.2f} s + masses {c_mo:.2f} s; ratio old/new forces "
        f"{c_fo / c_fn:.1f}x, masses {c_mo / c_mn:.2f}x, whole {(c_fo + c_mo) / (c_fn + c_mn):.2f}x"
    )
    print(
        f"RATIO (wall) old/new: forces {t_fo / t_f:.1f}x, masses {t_mo / t_m:.2f}x, whole workload "
        f"{(t_fo + t_mo) / (t_f + t_m):.2f}x"
    )
    print(
        f"target whole workload <= 2 s: {'met' if t_f + t_m <= 2.0 else 'NOT met'} "
        f"({t_f + t_m:.2f} s)"
    )
    worst = max(e_fd, e_fa, e_md, e_ma)
    print(
        f"target DAF and acceleration converged to 1e-4: {'met' if worst <= 1e-4 else 'NOT met'} "
        f"(worst {worst:.1e})"
    )
    ratio = (c_fo + c_mo) / (c_fn + c_mn)
    print(
        f"target >= 20x the 8191338 kernel on the same passages: "
        f"{'met' if ratio >= 20.0 else 'NOT met'} ({ratio:.1f}x CPU one thread, "
        f"{(t_fo + t_mo) / (t_f + t_m):.1f}x wall)"
    )
    equal_accuracy(speeds, sub, sub_idx, trains_sub, f_ref, c_fn, c_mn)


def equal_accuracy(speeds, sub, sub_idx, trains_sub, f_ref, c_fn, c_mn):
    """Context for the ratio: the 8191338 kernel at the step that brings it to the accuracy the
    new solver has (its peaks are node maxima, so the acceleration needs many more steps), timed
    on the reference subset (HSLM-A trains_sub x sub speeds) and scaled to the whole workload by
    the passage count."""
    spp = OLD_SPP_EQUAL
    n_sub = len(trains_sub) * sub.size
    scale = len(TRAINS) * speeds.size / n_sub
    out = {}
    for model in ("force", "mass"):
        ea = ed = 0.0
        t = time.thread_time()
        runs = {i: legacy_serial(i, sub, model, spp) for i in trains_sub}
        cpu = time.thread_time() - t
        for i in trains_sub:
            if model == "force":
                ref_d, ref_a = f_ref[i].daf[sub_idx], f_ref[i].acc_max[sub_idx]
            else:
                r = solver.sweep(**kw(i), speeds=sub, model="mass", steps_per_period=96)
                ref_d, ref_a = r.daf, r.acc_max
            args = _old_args(i, spp)
            w = np.array([o[0] for o in runs[i]]) / (args[2] * G * L**3 / (48.0 * EI))
            a = np.array([o[1] for o in runs[i]])
            ed = max(ed, err(w, ref_d))
            ea = max(ea, err(a, ref_a))
        out[model] = (cpu * scale, ed, ea)
    (cf, edf, eaf), (cm, edm, eam) = out["force"], out["mass"]
    print(
        f"OLD at {spp} steps/period (8191338 kernel, HSLM-A{trains_sub} x {sub.size} speeds, CPU "
        f"one thread scaled to the workload): forces {cf:.1f} s (DAF error {edf:.1e}, "
        f"acceleration {eaf:.1e}), masses {cm:.1f} s (DAF {edm:.1e}, acceleration {eam:.1e}); "
        f"against the new solver at its default: {(cf + cm) / (c_fn + c_mn):.0f}x"
    )


if __name__ == "__main__":
    main()

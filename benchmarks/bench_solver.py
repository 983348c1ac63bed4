"""Benchmark of the bridge-check solver (run: python benchmarks/bench_solver.py).

Prints, all measured in this one run: first-call (compile or cache load) time, one N = 15,
3-mode moving-mass simulation (l_m = 0.3 l, near resonance) with its DAF and a converged
reference, a plain scipy solve_ivp(DOP853, rtol=1e-8) implementation of the same equations
(paper Eq. 9-18, written here independently) with its DAF and time, the speed-up, workload P1
(nine Table 1 peaks to 0.001 in v/v_p) and one N = 15 oscillator simulation.
"""

from __future__ import annotations

import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

t0 = time.perf_counter()
import solver  # noqa: E402
from solver import find_resonance, simulate, sweep  # noqa: E402

T_IMPORT = time.perf_counter() - t0

L, EI, RHOA, G = 20.0, 1.0e10, 1.0e4, 9.80665
OMEGA1 = (math.pi / L) ** 2 * math.sqrt(EI / RHOA)


def vp_of(ratio):
    return ratio * L * OMEGA1 / (2.0 * math.pi)


def reference_solve_ivp(*, n_axles, spacing, mass, speed, n_modes=3, rtol=1e-8):
    """Plain solve_ivp(DOP853) of M(t) a'' + C(t) a' + K(t) a = F(t) (paper Eq. 9-18, W up)."""
    n = n_modes
    A = math.sqrt(2.0 / (RHOA * L))
    kk = np.arange(1, n + 1) * math.pi / L
    om2 = (kk**2 * math.sqrt(EI / RHOA)) ** 2
    v = speed
    t_end = ((n_axles - 1) * spacing + L) / v

    def rhs(t, y):
        a, ad = y[:n], y[n:]
        Mm = np.eye(n)
        C = np.zeros((n, n))
        K = np.diag(om2)
        F = np.zeros(n)
        for k in range(n_axles):
            x = v * t - k * spacing
            if 0.0 <= x <= L:
                w = A * np.sin(kk * x)
                dw = A * kk * np.cos(kk * x)
                ddw = -A * kk**2 * np.sin(kk * x)
                Mm += mass * np.outer(w, w)  # Eq. 11
                C += mass * 2.0 * v * np.outer(w, dw)  # Eq. 13
                K += mass * v * v * np.outer(w, ddw)  # Eq. 15
                F += -mass * G * w  # Eq. 17
        add = np.linalg.solve(Mm, F - C @ ad - K @ a)
        return np.concatenate((ad, add))

    wstat = mass * G * L**3 / (48 * EI)
    scale = wstat / A
    sol = solve_ivp(
        rhs,
        (0.0, t_end),
        np.zeros(2 * n),
        method="DOP853",
        rtol=rtol,
        atol=1e-10 * scale,
        dense_output=True,
    )
    wmid = A * np.sin(kk * L / 2)

    def wn(t):
        return -(wmid @ sol.sol(t)[:n]) / wstat  # flip to positive down

    tt = np.linspace(0.0, t_end, 40001)
    vals = wn(tt)
    i = int(np.argmax(vals))
    lo, hi = tt[max(i - 1, 0)], tt[min(i + 1, tt.size - 1)]
    r = minimize_scalar(
        lambda s: -wn(s), bounds=(lo, hi), method="bounded", options={"xatol": 1e-13 * t_end}
    )
    return max(vals[i], -r.fun), sol.nfev


COLD = """
import time, numpy as np
t = time.perf_counter()
from solver import simulate, sweep
kw = dict(EI=1e10, rhoA=1e4, span=20.0, n_axles=15, spacing=6.0, axle_mass=3e4)
simulate(**kw, speed=30.0)
a = time.perf_counter() - t
t = time.perf_counter()
sweep(**kw, speeds=np.array([30.0, 31.0]))
b = time.perf_counter() - t
print(f"simulate (incl. import) {a:.1f} s, sweep (threaded, same kernel) {b:.1f} s, "
      f"total {a + b:.1f} s")
"""


def cold_compile():
    """First-call time with an empty numba cache, measured in a fresh interpreter."""
    import subprocess
    import tempfile

    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    with tempfile.TemporaryDirectory() as d:
        env = dict(os.environ, NUMBA_CACHE_DIR=d, PYTHONPATH=root)
        out = subprocess.run(
            [sys.executable, "-c", COLD], env=env, capture_output=True, text=True, timeout=600
        )
    return out.stdout.strip() or out.stderr.strip()[-300:]


def median_of(fn, repeat=9, number=5):
    """Median over ``repeat`` runs of the mean time of ``number`` calls (shared machine)."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            out = fn()
        times.append((time.perf_counter() - t) / number)
    return float(np.median(times)), out


def main():
    N, ratio, beta = 15, 0.3, 0.15
    lm, M = ratio * L, beta * RHOA * L
    kw = dict(EI=EI, rhoA=RHOA, span=L, n_axles=N, spacing=lm, axle_mass=M)
    v = 0.825 * vp_of(ratio)  # near the moving-mass primary resonance
    import numba

    print(
        f"numba {numba.__version__}, {numba.get_num_threads()} threads, {os.cpu_count()} cpus; "
        f"import {T_IMPORT:.2f} s; default steps_per_period = "
        f"{solver.DEFAULT_STEPS_PER_PERIOD}"
    )
    print(f"cold compile (empty NUMBA_CACHE_DIR, subprocess): {cold_compile()}")

    t = time.perf_counter()
    simulate(**kw, speed=v)
    t_c1 = time.perf_counter() - t
    t = time.perf_counter()
    sweep(**kw, speeds=np.array([v, 1.01 * v]))
    t_c2 = time.perf_counter() - t
    t = time.perf_counter()
    simulate(**kw, speed=v, model="oscillator", suspension_stiffness=4 * M * OMEGA1**2)
    t_c3 = time.perf_counter() - t
    print(
        f"first call in this process (numba cache load): simulate {t_c1:.2f} s, "
        f"sweep {t_c2:.2f} s, oscillator simulate {t_c3:.2f} s"
    )

    t_sim, r = median_of(lambda: simulate(**kw, speed=v))
    t_sw, _ = median_of(lambda: sweep(**kw, speeds=np.array([v])))
    ref = simulate(**kw, speed=v, steps_per_period=512).daf
    print(
        f"single simulation N={N}, 3 modes, l_m=0.3 l, beta={beta}, v/v_p=0.825: "
        f"{t_sim * 1e3:.3f} ms (median; simulate, full history, {r.t.size} nodes), "
        f"{t_sw * 1e3:.3f} ms (sweep of 1 speed, scalars only)"
    )
    print(
        f"  DAF = {r.daf:.7f}; converged (steps_per_period=512) = {ref:.7f}; "
        f"rel. diff = {abs(r.daf / ref - 1):.1e}; halved step: "
        f"{simulate(**kw, speed=v, steps_per_period=2 * r.steps_per_period).daf:.7f}"
    )

    t = time.perf_counter()
    d_ivp, nfev = reference_solve_ivp(n_axles=N, spacing=lm, mass=M, speed=v)
    t_ivp = time.perf_counter() - t
    print(
        f"solve_ivp DOP853 rtol=1e-8 reference: {t_ivp:.3f} s ({nfev} RHS calls), "
        f"DAF = {d_ivp:.7f}; |DAF_numba - DAF_ivp| = {abs(r.daf - d_ivp):.1e} "
        f"(rel {abs(r.daf / d_ivp - 1):.1e})"
    )
    print(f"speed-up vs solve_ivp: {t_ivp / t_sim:.0f}x (simulate), {t_ivp / t_sw:.0f}x (sweep)")

    # Workload P1: nine Table 1 cases, each primary peak to 0.001 in v/v_p
    cases = [
        (15, 0.3, 0.10, 0.884),
        (15, 0.3, 0.15, 0.831),
        (15, 0.3, 0.20, 0.785),
        (15, 0.6, 0.10, 0.921),
        (15, 0.6, 0.15, 0.889),
        (15, 0.6, 0.20, 0.851),
        (25, 0.3, 0.10, 0.874),
        (25, 0.3, 0.15, 0.824),
        (25, 0.3, 0.20, 0.775),
    ]

    def p1():
        rows = []
        n_eval = 0
        for n_ax, rr, b, ap in cases:
            vp = vp_of(rr)
            res = find_resonance(
                EI=EI,
                rhoA=RHOA,
                span=L,
                n_axles=n_ax,
                spacing=rr * L,
                axle_mass=b * RHOA * L,
                v_min=0.6 * vp,
                v_max=1.1 * vp,
                rtol=1e-3,
            )
            rows.append((n_ax, rr, b, ap, res.speed / vp, res.daf))
            n_eval += res.n_evaluations
        return rows, n_eval

    t_p1, (rows, n_eval) = median_of(p1, repeat=5, number=1)
    print(
        f"P1 (nine Table 1 peaks, rtol 1e-3 in speed): {t_p1:.3f} s (median of 5), "
        f"{n_eval} simulations"
    )
    print("   N  l_m/l  beta  alpha_paper  alpha_here   diff    DAF")
    for n_ax, rr, b, ap, a, d in rows:
        print(f"  {n_ax:2d}  {rr:4.1f}  {b:5.2f}  {ap:10.3f}  {a:10.4f}  {a - ap:+.4f}  {d:.4f}")

    # Phase 2: one N = 15, 3-mode oscillator simulation beside the moving-mass one
    ks = (2.0 * OMEGA1) ** 2 * M  # Omega = sqrt(K_s/M)/omega_1 = 2
    t_osc, ro = median_of(
        lambda: simulate(**kw, speed=v, model="oscillator", suspension_stiffness=ks)
    )
    print(
        f"oscillator N={N}, 3 modes, Omega=2: {t_osc * 1e3:.3f} ms "
        f"({t_osc / t_sim:.2f}x the moving-mass simulate), DAF = {ro.daf:.5f}"
    )


if __name__ == "__main__":
    main()

"""Moving forces (exact per-mode solver) against an independent modal solution written here.

Reference: each mode is a damped SDOF q'' + 2 zeta w q' + w^2 q = phi_i(X_k) F_k; for one force
entering at t_k the response is the textbook steady-state + transient closed form while it is on
the span and free vibration after it leaves; the midspan response is summed over axles and modes
(superposition) and maximised on a dense time grid refined by a bounded scalar search.  Trains:
HSLM-A1 (EN 1991-2, REFERENCES.md recipe) and a made-up irregular train.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _solver_trains import hslm_a, irregular_train
from scipy.optimize import minimize_scalar

from solver import simulate, sweep

G = 9.80665
L, RHOA, F1 = 20.0, 15000.0, 5.0
EI = (2.0 * F1 * L**2 / math.pi) ** 2 * RHOA  # f_1 = (pi / 2 l^2) sqrt(EI / rhoA) = 5 Hz
N_MODES = 3


def _mode_response(tau, w, zeta, Om, T, F):
    """(q, q', q'') of q'' + 2 zeta w q' + w^2 q = F sin(Om tau) on [0, T], then free; tau < 0: 0."""
    wd = w * math.sqrt(1.0 - zeta * zeta)
    den = (w * w - Om * Om) ** 2 + (2.0 * zeta * w * Om) ** 2
    a = (w * w - Om * Om) / den
    b = -2.0 * zeta * w * Om / den
    c1 = -b
    c2 = (zeta * w * c1 - a * Om) / wd

    def forced(s):
        e = np.exp(-zeta * w * s)
        q = (
            a * np.sin(Om * s)
            + b * np.cos(Om * s)
            + e * (c1 * np.cos(wd * s) + c2 * np.sin(wd * s))
        )
        qd = (
            a * Om * np.cos(Om * s)
            - b * Om * np.sin(Om * s)
            + e
            * (
                (-zeta * w * c1 + wd * c2) * np.cos(wd * s)
                + (-zeta * w * c2 - wd * c1) * np.sin(wd * s)
            )
        )
        return F * q, F * qd

    q = np.zeros_like(tau)
    qd = np.zeros_like(tau)
    on = (tau >= 0.0) & (tau <= T)
    q[on], qd[on] = forced(tau[on])
    qT, qdT = forced(np.array([T]))
    off = tau > T
    s = tau[off] - T
    e = np.exp(-zeta * w * s)
    B = (qdT[0] + zeta * w * qT[0]) / wd
    q[off] = e * (qT[0] * np.cos(wd * s) + B * np.sin(wd * s))
    qd[off] = e * (
        (-zeta * w * qT[0] + wd * B) * np.cos(wd * s)
        + (-zeta * w * B - wd * qT[0]) * np.sin(wd * s)
    )
    f = np.where(on, F * np.sin(Om * np.clip(tau, 0.0, T)), 0.0)
    return q, qd, f - 2.0 * zeta * w * qd - w * w * q


def reference_midspan(t, x, forces, v, zeta):
    """Midspan deflection and acceleration (positive down) at times t (superposition)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    A = math.sqrt(2.0 / (RHOA * L))
    w_mid = np.zeros_like(t)
    a_mid = np.zeros_like(t)
    for i in range(1, N_MODES + 1):
        phi_mid = A * math.sin(i * math.pi / 2.0)
        if phi_mid == 0.0:
            continue
        w = (i * math.pi / L) ** 2 * math.sqrt(EI / RHOA)
        Om = i * math.pi * v / L
        for xk, Fk in zip(x, forces, strict=True):
            q, _, qdd = _mode_response(t - xk / v, w, zeta, Om, L / v, A * Fk)
            w_mid += phi_mid * q
            a_mid += phi_mid * qdd
    return w_mid, a_mid


def reference_peaks(x, forces, v, zeta):
    t_end = (x[-1] + L) / v
    t = np.linspace(0.0, t_end, 60001)
    w, a = reference_midspan(t, x, forces, v, zeta)
    out = []
    for fn, vals in (
        (lambda s: reference_midspan(s, x, forces, v, zeta)[0][0], w),
        (lambda s: abs(reference_midspan(s, x, forces, v, zeta)[1][0]), np.abs(a)),
    ):
        j = int(np.argmax(vals))
        lo, hi = t[max(j - 1, 0)], t[min(j + 1, t.size - 1)]
        r = minimize_scalar(
            lambda s, f=fn: -f(s),
            bounds=(lo, hi),
            method="bounded",
            options={"xatol": 1e-12 * t_end},
        )
        out.append(max(vals[j], -r.fun))
    return out


HX, HP = hslm_a(1)
IX, IM = irregular_train()
CASES = [  # (train, speed [m/s], zeta): HSLM-A1 resonates at v = D f_1 = 90 m/s (and 45 m/s)
    ("HSLM-A1", 90.0, 0.01),
    ("HSLM-A1", 90.0, 0.0),
    ("HSLM-A1", 45.0, 0.01),
    ("HSLM-A1", 71.3, 0.01),
    ("irregular", 33.0, 0.02),
    ("irregular", 61.7, 0.0),
]


@pytest.mark.parametrize(("train", "v", "zeta"), CASES)
def test_exact_force_matches_independent_modal_solution(train, v, zeta):
    if train == "HSLM-A1":
        x, forces, masses = HX, np.full(HX.size, HP), HP / G
    else:
        x, forces, masses = IX, IM * G, IM
    w_ref, a_ref = reference_peaks(x, forces, v, zeta)
    r = simulate(
        EI=EI,
        rhoA=RHOA,
        span=L,
        axle_positions=x,
        axle_masses=masses,
        speed=v,
        model="force",
        n_modes=N_MODES,
        damping=zeta,
        gravity=G,
    )
    print(
        f"{train} v={v}: w_max {r.w_max:.6e} ref {w_ref:.6e}, acc {r.acc_max:.5f} ref {a_ref:.5f}"
    )
    assert r.w_max == pytest.approx(w_ref, rel=1e-4)
    assert r.acc_max == pytest.approx(a_ref, rel=5e-4)
    # the history itself, at nodes
    w_hist, a_hist = reference_midspan(r.t, x, forces, v, zeta)
    assert np.max(np.abs(r.w_mid - w_hist)) < 1e-6 * np.max(np.abs(w_hist))
    assert np.max(np.abs(r.acc_mid - a_hist)) < 1e-6 * np.max(np.abs(a_hist))
    # sweep returns the same scalars; W_stat is that of the heaviest axle
    s = sweep(
        EI=EI,
        rhoA=RHOA,
        span=L,
        axle_positions=x,
        axle_masses=masses,
        speeds=[v],
        model="force",
        n_modes=N_MODES,
        damping=zeta,
        gravity=G,
    )
    # (a sweep keeps no history and samples at 1/3 of simulate's steps, core.FORCE_SWEEP_FRACTION;
    # both refine the peaks between nodes from the exact derivatives)
    assert s.w_max[0] == pytest.approx(r.w_max, rel=1e-6)
    assert s.acc_max[0] == pytest.approx(r.acc_max, rel=1e-6)
    assert s.w_stat == pytest.approx(np.max(masses) * G * L**3 / (48.0 * EI), rel=1e-14)
    assert s.daf[0] == pytest.approx(s.w_max[0] / s.w_stat, rel=1e-14)


def test_exact_force_is_independent_of_the_sampling_step():
    # exact maps: the step only sets where the history is sampled
    kw = dict(
        EI=EI,
        rhoA=RHOA,
        span=L,
        axle_positions=HX,
        axle_masses=HP / G,
        model="force",
        damping=0.01,
        speeds=np.array([60.0, 90.0, 110.0]),
    )
    a = sweep(**kw)
    b = sweep(**kw, steps_per_period=96)
    np.testing.assert_allclose(a.w_max, b.w_max, rtol=2e-6)
    np.testing.assert_allclose(a.acc_max, b.acc_max, rtol=5e-5)


@pytest.mark.parametrize("spp", [6, 8, 12])
def test_quintic_hermite_peak_of_a_sinusoid_within_its_error_bound(spp):
    # the peak refinement of the force model between nodes: for f = sin(w t + p) sampled with its
    # exact first and second derivatives, the maximum (exactly 1) within (w h)^6 / 46080
    from solver._kernel import _hermite5_max

    w = 2.0 * math.pi
    h = 1.0 / spp
    bound = (w * h) ** 6 / 46080.0
    worst = 0.0
    for p in np.linspace(0.0, 2.0 * math.pi, 37):
        t = np.arange(0.0, 1.0 + h / 2, h)
        f, d, e = np.sin(w * t + p), w * np.cos(w * t + p), -(w**2) * np.sin(w * t + p)
        k = [j for j in range(t.size - 1) if d[j] > 0.0 and d[j + 1] <= 0.0][0]
        m = _hermite5_max(f[k], d[k], e[k], f[k + 1], d[k + 1], e[k + 1], h)
        worst = max(worst, abs(m - 1.0))
    print(f"{spp} samples per period: worst peak error {worst:.2e}, bound {bound:.2e}")
    assert worst <= bound
    assert worst < 3e-5

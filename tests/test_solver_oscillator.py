"""Moving oscillators (phase 2): limits, an independent single-body solution, paper Fig. 7 trend.

Body of mass M on a spring K_s (and damper c_s) over a massless wheel in permanent contact
(Yang, Tan & Bergman 2000).  Omega = sqrt(K_s / M) / omega_1.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from solver import daf_spectrum, find_resonance, simulate

L, EI, RHOA, G = 20.0, 1.0e10, 1.0e4, 9.80665
OMEGA1 = (math.pi / L) ** 2 * math.sqrt(EI / RHOA)
LM = 0.3 * L
VP = LM * OMEGA1 / (2.0 * math.pi)


def _kw(beta, n=15):
    return dict(EI=EI, rhoA=RHOA, span=L, n_axles=n, spacing=LM, axle_mass=beta * RHOA * L)


def _ks(beta, Om):
    return beta * RHOA * L * (Om * OMEGA1) ** 2


V = np.array([0.5, 0.78, 0.9, 1.0]) * VP


def test_stiff_suspension_reproduces_moving_mass():
    # The oscillator differs from the rigid mass by the suspension's quasi-static compliance,
    # relative size ~ (omega_1/omega_s)^2 = 1/Omega^2 = 1e-4 at Omega = 100; measured ~4e-4 here
    # at the resonance, so 2e-3 leaves margin while a wrong coupling would be off by > 10 %.
    dm = daf_spectrum(**_kw(0.2), speeds=V)
    do = daf_spectrum(
        **_kw(0.2), speeds=V, model="oscillator", suspension_stiffness=_ks(0.2, 100.0)
    )
    np.testing.assert_allclose(do, dm, rtol=2e-3)


def test_soft_suspension_reproduces_moving_force():
    # K_s -> 0: the slack spring carries M g; the dynamic spring force ~ K_s * W is ~Omega^2
    # of the weight's effect: Omega = 0.01 gives ~3e-4 (measured); tolerance 2e-3.
    df = daf_spectrum(**_kw(0.2), speeds=V, model="force")
    do = daf_spectrum(**_kw(0.2), speeds=V, model="oscillator", suspension_stiffness=_ks(0.2, 0.01))
    np.testing.assert_allclose(do, df, rtol=2e-3)


def _reference_single_oscillator(v, M, ks, cs, n_modes=15):
    """Independent modal solution (positive down) of one sprung mass crossing the span."""
    A = math.sqrt(2.0 / (RHOA * L))
    kk = np.arange(1, n_modes + 1) * math.pi / L
    om2 = (kk**2 * math.sqrt(EI / RHOA)) ** 2
    n = n_modes

    def rhs(t, y):
        q, qd, z, zd = y[:n], y[n : 2 * n], y[2 * n], y[2 * n + 1]
        x = v * t
        w = A * np.sin(kk * x)
        dw = A * kk * np.cos(kk * x)
        u = w @ q
        ud = w @ qd + v * (dw @ q)
        f = ks * (z - u) + cs * (zd - ud)
        P = M * G + f
        return np.concatenate((qd, -om2 * q + w * P, [zd, -f / M]))

    T = L / v
    t = np.linspace(0.0, T, 2001)
    sol = solve_ivp(
        rhs, (0.0, T), np.zeros(2 * n + 2), method="DOP853", rtol=1e-10, atol=1e-14, t_eval=t
    )
    wmid = A * np.sin(kk * L / 2)
    return sol.t, wmid @ sol.y[:n], sol.y[2 * n]


@pytest.mark.parametrize(
    ("Om", "zeta_s", "a"), [(1.0, 0.0, 0.3), (2.0, 0.1, 0.6), (0.7, 0.05, 1.0)]
)
def test_single_oscillator_vs_independent_modal_solution(Om, zeta_s, a):
    beta = 0.2
    M = beta * RHOA * L
    ks = _ks(beta, Om)
    cs = 2.0 * zeta_s * math.sqrt(ks * M)
    v = a * OMEGA1 * L / math.pi
    t_ref, w_ref, z_ref = _reference_single_oscillator(v, M, ks, cs)
    r = simulate(
        **_kw(beta, n=1),
        speed=v,
        model="oscillator",
        n_modes=15,
        suspension_stiffness=ks,
        suspension_damping=cs,
    )
    w = np.interp(t_ref, r.t, r.w_mid)
    z = np.interp(t_ref, r.t, r.body_disp[0])
    scale = np.max(np.abs(w_ref))
    assert np.max(np.abs(w - w_ref)) < 5e-3 * scale
    assert np.max(np.abs(z - z_ref)) < 5e-3 * np.max(np.abs(z_ref))
    assert r.daf * r.w_stat == pytest.approx(np.max(w_ref), rel=5e-3)


def test_oscillator_contact_force_and_static_entry():
    beta = 0.2
    M = beta * RHOA * L
    r = simulate(
        **_kw(beta), speed=0.8 * VP, model="oscillator", suspension_stiffness=_ks(beta, 2.0)
    )
    P = r.contact_force
    assert P.shape == r.body_disp.shape == (15, r.t.size)
    # body k enters in static equilibrium: contact force M g and zero displacement at entry
    for k in (0, 5, 14):
        i = int(np.flatnonzero(~np.isnan(P[k]))[0])
        assert P[k, i] == pytest.approx(M * G, rel=1e-9)
        assert r.body_disp[k, i] == 0.0
    assert r.contact_min == pytest.approx(np.nanmin(P[:, r.t <= r.t_forced_end]), rel=1e-12)


# Paper Fig. 7: N = 15, l_m = 0.3 l, beta = 0.2, c = 0.
FIG7_OMEGAS = [1.0, 2.0, 3.0, 5.0]


def test_fig7_trend_oscillator_approaches_moving_mass():
    kw = _kw(0.2)
    rm = find_resonance(**kw, v_min=0.6 * VP, v_max=1.1 * VP)
    dv, dd = [], []
    for Om in FIG7_OMEGAS:
        ro = find_resonance(
            **kw,
            v_min=0.6 * VP,
            v_max=1.1 * VP,
            model="oscillator",
            suspension_stiffness=_ks(0.2, Om),
        )
        dv.append(abs(ro.speed / rm.speed - 1.0))
        dd.append(abs(ro.daf / rm.daf - 1.0))
        print(
            f"Omega={Om}: v_osc/v_p={ro.speed / VP:.4f} (mass {rm.speed / VP:.4f}), "
            f"DAF_osc={ro.daf:.4f} (mass {rm.daf:.4f})"
        )
    assert all(x > y for x, y in zip(dv[:-1], dv[1:], strict=True))
    assert all(x > y for x, y in zip(dd[:-1], dd[1:], strict=True))
    # paper: close agreement from Omega >= 2 (here: speed within 5 %, DAF within 7 %)
    assert dv[1] < 0.05 and dd[1] < 0.07
    assert dv[-1] < 0.01 and dd[-1] < 0.01

"""Physics checks of trains: moving-force resonances, M -> 0 limit, quasi-static limit, signs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver import daf_spectrum, find_resonance, simulate, sweep

L, EI, RHOA = 20.0, 1.0e10, 1.0e4
OMEGA1 = (math.pi / L) ** 2 * math.sqrt(EI / RHOA)
LM = 0.3 * L
VP = LM * OMEGA1 / (2.0 * math.pi)  # paper Eq. (23), j = 1
G = 9.80665


def _kw(beta, n=15, lm=LM):
    return dict(EI=EI, rhoA=RHOA, span=L, n_axles=n, spacing=lm, axle_mass=beta * RHOA * L)


def test_moving_force_train_primary_peak_at_vp():
    # moving forces: resonance at v = l_m f_1 (paper Eq. 23), independent of the load size
    r = find_resonance(**_kw(0.1), v_min=0.6 * VP, v_max=1.1 * VP, model="force")
    assert r.speed / VP == pytest.approx(1.0, abs=0.02)


def test_moving_force_train_secondary_peak_at_half_vp():
    r = find_resonance(**_kw(0.1), v_min=0.42 * VP, v_max=0.58 * VP, model="force")
    assert r.speed / VP == pytest.approx(0.5, abs=0.01)
    # it is a genuine local peak, lower than the primary one
    d = daf_spectrum(**_kw(0.1), speeds=np.array([0.44, 0.56, 1.0]) * VP, model="force")
    assert r.daf > 1.2 * max(d[0], d[1])
    assert r.daf < d[2]


def test_vanishing_mass_tends_to_moving_force():
    v = np.array([0.5, 0.8, 1.0, 1.05]) * VP
    dm = daf_spectrum(**_kw(1e-6), speeds=v, model="mass")
    df = daf_spectrum(**_kw(1e-6), speeds=v, model="force")
    np.testing.assert_allclose(dm, df, rtol=1e-4)


def test_quasi_static_single_mass():
    # very slow crossing: w_mid / W_stat -> static influence value of the 3-mode series at
    # midspan: (96/pi^4) (1 + 1/3^4) (exact series of the midspan static deflection)
    expected = 96.0 / math.pi**4 * (1.0 + 1.0 / 81.0)
    r = simulate(**_kw(0.1, n=1), speed=0.002 * VP, model="mass", damping=0.05)
    assert r.daf == pytest.approx(expected, rel=2e-3)
    on = ~np.isnan(r.contact_force[0])
    assert np.allclose(r.contact_force[0, on], 0.1 * RHOA * L * G, rtol=1e-3)
    assert np.all(np.isnan(r.contact_force[0, r.t > r.t_forced_end + 1e-12]))


def test_signs_and_shapes():
    r = simulate(**_kw(0.15), speed=0.83 * VP, tail_periods=3.0)
    assert r.daf > 1.0 and np.max(r.w_mid) > 0.0  # positive down
    assert r.contact_force.shape == (15, r.t.size) == r.body_disp.shape
    assert r.t[-1] == pytest.approx(r.t_forced_end + 3.0 * 2 * math.pi / OMEGA1)
    forced = r.t <= r.t_forced_end * (1 + 1e-12)
    assert r.daf >= np.max(r.w_n[forced]) - 1e-12
    assert r.daf <= np.max(r.w_n[forced]) * (1 + 1e-3)
    # mass k on the span exactly for k l_m / v <= t <= (k l_m + l) / v
    for k in (0, 7, 14):
        on = ~np.isnan(r.contact_force[k])
        ta, tb = k * LM / r.speed, (k * LM + L) / r.speed
        assert np.all((r.t[on] >= ta - 1e-9) & (r.t[on] <= tb + 1e-9))
        inside = (r.t > ta + 1e-6) & (r.t < tb - 1e-6)
        assert np.all(on[inside])
    # sweep agrees with simulate
    s = sweep(**_kw(0.15), speeds=np.array([0.83 * VP]))
    assert s.daf[0] == pytest.approx(r.daf, rel=1e-12)
    assert s.acc_max[0] == pytest.approx(r.acc_max, rel=1e-12)
    assert s.contact_min[0] == pytest.approx(np.nanmin(r.contact_force[:, forced]), rel=1e-12)
    # acc_max is refined between nodes (quartic through 5 nodes): at least the node maximum
    node_max = np.max(np.abs(r.acc_mid[forced]))
    assert node_max <= r.acc_max <= node_max * (1 + 2e-3)


def test_midspan_acceleration_is_second_derivative_of_deflection():
    r = simulate(**_kw(0.15), speed=0.83 * VP, steps_per_period=48)
    t, w = r.t, r.w_mid
    i = slice(200, -200)
    dt = np.diff(t)
    uniform = np.abs(dt[:-1] - dt[1:]) < 1e-12 * t[-1]
    acc_fd = (w[2:] - 2 * w[1:-1] + w[:-2]) / (dt[:-1] ** 2)
    sel = uniform[i]
    scale = np.max(np.abs(r.acc_mid))
    assert np.max(np.abs(acc_fd[i][sel] - r.acc_mid[1:-1][i][sel])) < 2e-2 * scale


def test_damping_reduces_resonant_daf():
    v = np.array([0.83 * VP])
    d0 = daf_spectrum(**_kw(0.15), speeds=v)[0]
    d1 = daf_spectrum(**_kw(0.15), speeds=v, damping=0.02)[0]
    assert d1 < 0.9 * d0

"""Time-step and mode convergence at the default settings."""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver import DEFAULT_STEPS_PER_PERIOD, daf_spectrum, find_resonance

L, EI, RHOA = 20.0, 1.0e10, 1.0e4
OMEGA1 = (math.pi / L) ** 2 * math.sqrt(EI / RHOA)


def _kw(n, ratio, beta):
    return dict(EI=EI, rhoA=RHOA, span=L, n_axles=n, spacing=ratio * L, axle_mass=beta * RHOA * L)


CASES = [
    (15, 0.3, 0.15, "mass"),
    (15, 0.6, 0.20, "mass"),
    (25, 0.3, 0.20, "mass"),
    (15, 0.3, 0.10, "force"),
]


@pytest.mark.parametrize(("n", "ratio", "beta", "model"), CASES)
def test_doubling_steps_changes_daf_below_1e4(n, ratio, beta, model):
    vp = ratio * L * OMEGA1 / (2 * math.pi)
    v = np.array([0.5, 0.78, 0.85, 0.92, 1.0, 1.1]) * vp
    d1 = daf_spectrum(**_kw(n, ratio, beta), speeds=v, model=model)
    d2 = daf_spectrum(
        **_kw(n, ratio, beta), speeds=v, model=model, steps_per_period=2 * DEFAULT_STEPS_PER_PERIOD
    )
    assert np.max(np.abs(d1 / d2 - 1.0)) < 1e-4


def test_mode_convergence_of_primary_peak():
    vp = 0.3 * L * OMEGA1 / (2 * math.pi)
    kw = _kw(15, 0.3, 0.15)
    r3 = find_resonance(**kw, v_min=0.6 * vp, v_max=1.1 * vp, n_modes=3)
    r5 = find_resonance(**kw, v_min=0.6 * vp, v_max=1.1 * vp, n_modes=5)
    assert r5.speed / r3.speed == pytest.approx(1.0, abs=3e-3)
    assert r5.daf / r3.daf == pytest.approx(1.0, abs=1e-2)


def _hslm_kw():
    from _solver_trains import hslm_a

    x, P = hslm_a(1)
    rhoA = 15000.0
    EI = (2.0 * 5.0 * L**2 / math.pi) ** 2 * rhoA  # f_1 = 5 Hz
    return dict(EI=EI, rhoA=rhoA, span=L, axle_positions=x, axle_masses=P / 9.80665)


LONG = [  # (name, kwargs, speeds [m/s]) incl. the worst speeds found on a 41/61-speed scan
    (
        "N=50, l_m=0.41 l",
        dict(EI=EI, rhoA=RHOA, span=L, n_axles=50, spacing=0.41 * L, axle_mass=0.15 * RHOA * L),
        np.array([0.6, 0.76, 0.78, 0.8013, 0.82, 0.85, 0.94, 1.0])
        * 0.41
        * L
        * OMEGA1
        / (2 * math.pi),
    ),
    ("HSLM-A1, f1=5 Hz", _hslm_kw(), np.array([40.0, 45.0, 62.0, 85.0, 89.0, 110.3, 116.7])),
]


@pytest.mark.parametrize(("name", "kw", "v"), LONG, ids=[c[0] for c in LONG])
def test_long_train_moving_mass_daf_converged_to_1e4(name, kw, v):
    # defect 15: at a fixed 24 steps per period N = 50 was off by 5.9e-4; the step now grows
    # with the passage length (core._rk4_steps_per_period).  Reference: 4x the steps.
    d1 = daf_spectrum(**kw, speeds=v, model="mass")
    d4 = daf_spectrum(**kw, speeds=v, model="mass", steps_per_period=4 * DEFAULT_STEPS_PER_PERIOD)
    err = np.max(np.abs(d1 / d4 - 1.0))
    print(f"{name}: max DAF error vs 4x steps = {err:.2e}")
    assert err < 1e-4

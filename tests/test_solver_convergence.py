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


def _rk_integrate(f, y0, t1, nsteps, a, b, c):
    """Explicit RK with tableau (a, b, c) in plain numpy, written here for the test."""
    h = t1 / nsteps
    y = np.array(y0, dtype=float)
    t = 0.0
    for _ in range(nsteps):
        k = []
        for j in range(len(b)):
            yj = y + h * sum(a[j][e] * k[e] for e in range(j))
            k.append(f(t + c[j] * h, yj))
        y = y + h * sum(bj * kj for bj, kj in zip(b, k, strict=True))
        t += h
    return y


# Test problems with exact solutions (non-autonomous, nonlinear, and a linear oscillator with a
# time-varying frequency like the moving-mass system):
#   y' = cos(t) y                                  -> y = exp(sin t)
#   y' = -2 t y^2                                  -> y = 1 / (1 + t^2)
#   y' = (1 + t) [[0, 1], [-1, 0]] y, y(0) = (0, 1) -> y = (sin th, cos th), th = t + t^2 / 2
_PROBLEMS = [
    (lambda t, y: np.cos(t) * y, [1.0], 2.0, lambda t: np.array([math.exp(math.sin(t))])),
    (lambda t, y: -2.0 * t * y * y, [1.0], 2.0, lambda t: np.array([1.0 / (1.0 + t * t)])),
    (
        lambda t, y: (1.0 + t) * np.array([y[1], -y[0]]),
        [0.0, 1.0],
        3.0,
        lambda t: np.array([math.sin(t + t * t / 2), math.cos(t + t * t / 2)]),
    ),
]


@pytest.mark.parametrize("k", range(len(_PROBLEMS)))
def test_lock_step_kernel_tableau_is_sixth_order(k):
    # the moving-mass sweep kernel's 7-stage method (solver._kernel._RK6_*): the error must fall
    # by 2^6 = 64 when the step halves (a wrong coefficient drops the order to <= 5: ratio <= 32)
    from solver import _kernel

    f, y0, t1, exact = _PROBLEMS[k]
    a, b, c = _kernel._RK6_A.tolist(), _kernel._RK6_B.tolist(), _kernel._RK6_C.tolist()
    # run_mass_batch evaluates stage j at _RK6_POS[_RK6_SET[j]] of the step (set 0: the node for
    # stage 0, the end of the step for stage 6), which must be the tableau's node c_j
    pos = [_kernel._RK6_POS[_kernel._RK6_SET[j]] for j in range(1, 7)]
    assert pos == c[1:] and c[0] == 0.0
    # ... and writes out the stage sums with exactly these coefficients left out (zero)
    zeros = {(j, e) for j in range(7) for e in range(j) if a[j][e] == 0.0}
    assert zeros == {(2, 0), (5, 0), (6, 4)} and [e for e in range(7) if b[e] == 0.0] == [1]
    assert np.allclose(np.sum(_kernel._RK6_A, axis=1), c)
    errs = [np.max(np.abs(_rk_integrate(f, y0, t1, n, a, b, c) - exact(t1))) for n in (20, 40)]
    order = math.log2(errs[0] / errs[1])
    print(f"problem {k}: errors {errs[0]:.2e}, {errs[1]:.2e}, observed order {order:.2f}")
    assert order > 5.6


@pytest.mark.parametrize(("name", "kw", "v"), LONG, ids=[c[0] for c in LONG])
def test_moving_mass_sweep_acceleration_converged_to_1e4(name, kw, v):
    # the lock-step sweep kernel (6th order) at the default steps: peak midspan acceleration and
    # DAF within 1e-4 of 4x the steps (with RK4 at 24 steps the acceleration was off by 1.3e-3)
    from solver import sweep

    r1 = sweep(**kw, speeds=v, model="mass")
    r4 = sweep(**kw, speeds=v, model="mass", steps_per_period=4 * DEFAULT_STEPS_PER_PERIOD)
    ea = np.max(np.abs(r1.acc_max / r4.acc_max - 1.0))
    ed = np.max(np.abs(r1.daf / r4.daf - 1.0))
    print(f"{name}: acceleration error {ea:.2e}, DAF error {ed:.2e} vs 4x steps")
    assert ea < 1e-4
    assert ed < 1e-4

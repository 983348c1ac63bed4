"""General axle lists: both train forms agree, input checks, per-axle data, workers, memory."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _solver_trains import hslm_a, irregular_train
from scipy.integrate import solve_ivp

from solver import (
    MAX_STEPS,
    WorkEstimate,
    daf_spectrum,
    estimate_work,
    find_resonance,
    simulate,
    sweep,
)

L, EI, RHOA, G = 20.0, 1.0e10, 1.0e4, 9.80665
OMEGA1 = (math.pi / L) ** 2 * math.sqrt(EI / RHOA)
LM = 0.3 * L
VP = LM * OMEGA1 / (2.0 * math.pi)
BEAM = dict(EI=EI, rhoA=RHOA, span=L)
OLD = dict(n_axles=15, spacing=LM, axle_mass=0.15 * RHOA * L)
NEW = dict(axle_positions=np.arange(15) * LM, axle_masses=0.15 * RHOA * L)
OSC = dict(suspension_stiffness=0.15 * RHOA * L * (2 * OMEGA1) ** 2, suspension_damping=3e4)


@pytest.mark.parametrize("model", ["force", "mass", "oscillator"])
def test_uniform_train_given_either_way_is_identical(model):
    extra = OSC if model == "oscillator" else {}
    v = np.array([0.5, 0.83, 1.0]) * VP
    a = sweep(**BEAM, **OLD, speeds=v, model=model, **extra)
    b = sweep(**BEAM, **NEW, speeds=v, model=model, **extra)
    c = sweep(
        **BEAM,
        axle_positions=list(np.arange(15) * LM),
        axle_masses=np.full(15, OLD["axle_mass"]),
        speeds=v,
        model=model,
        **extra,
    )
    for r in (b, c):
        assert np.array_equal(a.daf, r.daf) and np.array_equal(a.acc_max, r.acc_max)
        assert np.array_equal(a.contact_min, r.contact_min) and a.w_stat == r.w_stat
    ra = simulate(**BEAM, **OLD, speed=v[1], model=model, **extra)
    rb = simulate(**BEAM, **NEW, speed=v[1], model=model, **extra)
    assert np.array_equal(ra.w_mid, rb.w_mid) and ra.daf == rb.daf
    assert np.array_equal(ra.contact_force, rb.contact_force, equal_nan=True)


def test_positions_are_shifted_to_the_leading_axle():
    x, m = irregular_train()
    a = sweep(**BEAM, axle_positions=x, axle_masses=m, speeds=[25.0, 40.0])
    b = sweep(**BEAM, axle_positions=x + 7.5, axle_masses=m, speeds=[25.0, 40.0])
    np.testing.assert_allclose(a.daf, b.daf, rtol=1e-12)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        (dict(OLD, **NEW), "not both"),
        (dict(n_axles=15, spacing=LM, axle_masses=3e4), "not both"),
        (dict(), "give the train"),
        (dict(axle_positions=[0.0, 5.0]), "axle_masses"),
        (dict(axle_masses=3e4), "axle_positions"),
        (dict(axle_positions=[0.0, 5.0, 5.0], axle_masses=3e4), "strictly increasing"),
        (dict(axle_positions=[0.0, 5.0, 3.0], axle_masses=3e4), "strictly increasing"),
        (dict(axle_positions=[0.0, math.nan], axle_masses=3e4), "axle_positions"),
        (dict(axle_positions=[], axle_masses=3e4), "axle_positions"),
        (dict(axle_positions=[[0.0, 1.0]], axle_masses=3e4), "axle_positions"),
        (dict(axle_positions=[0.0, 5.0], axle_masses=[3e4, 0.0]), "axle_masses"),
        (dict(axle_positions=[0.0, 5.0], axle_masses=[3e4, -1.0]), "axle_masses"),
        (dict(axle_positions=[0.0, 5.0], axle_masses=[3e4, 3e4, 3e4]), "axle_masses"),
        (dict(axle_positions=[0.0, 5.0], axle_masses=math.inf), "axle_masses"),
        (dict(axle_positions=[0.0, 5.0], axle_masses="heavy"), "axle_masses"),
    ],
)
def test_bad_train(kw, match):
    for fn, extra in (
        (simulate, dict(speed=30.0)),
        (sweep, dict(speeds=[30.0])),
        (daf_spectrum, dict(speeds=[30.0])),
        (find_resonance, dict(v_min=20.0, v_max=30.0)),
    ):
        with pytest.raises(ValueError, match=match):
            fn(**BEAM, **kw, **extra)


def test_per_axle_suspension_and_bad_lengths():
    x, m = irregular_train()
    ks = m * (2.5 * OMEGA1) ** 2
    r = simulate(
        **BEAM,
        axle_positions=x,
        axle_masses=m,
        speed=30.0,
        model="oscillator",
        suspension_stiffness=ks,
        suspension_damping=0.05 * 2 * np.sqrt(ks * m),
    )
    assert r.contact_force.shape == (x.size, r.t.size) and np.isfinite(r.daf)
    for key, val in (("suspension_stiffness", ks[:-1]), ("suspension_damping", -ks)):
        kw = dict(suspension_stiffness=ks)
        kw[key] = val
        with pytest.raises(ValueError, match=key):
            simulate(**BEAM, axle_positions=x, axle_masses=m, speed=30.0, model="oscillator", **kw)


def test_w_stat_is_the_heaviest_axle_and_w_max_is_reported():
    x, m = irregular_train()
    r = simulate(**BEAM, axle_positions=x, axle_masses=m, speed=35.0)
    assert r.w_stat == pytest.approx(m.max() * G * L**3 / (48 * EI), rel=1e-14)
    assert r.w_max == pytest.approx(r.daf * r.w_stat, rel=1e-14)
    forced = r.t <= r.t_forced_end
    assert np.max(r.w_mid[forced]) <= r.w_max <= np.max(r.w_mid[forced]) * (1 + 1e-3)
    s = sweep(**BEAM, axle_positions=x, axle_masses=m, speeds=[35.0])
    assert s.w_max[0] == r.w_max
    # the leading axle meets a beam at rest: its contact force starts at M_0 g
    i = int(np.flatnonzero(~np.isnan(r.contact_force[0]))[0])
    assert r.contact_force[0, i] == pytest.approx(m[0] * G, rel=1e-9)
    # moving forces: M_k g while on the span, NaN off it
    f = simulate(**BEAM, axle_positions=x, axle_masses=m, speed=35.0, model="force")
    for k in (0, 4, 22):
        on = ~np.isnan(f.contact_force[k])
        assert np.all(f.contact_force[k, on] == m[k] * G)
        ta, tb = x[k] / 35.0, (x[k] + L) / 35.0
        assert np.all((f.t[on] >= ta - 1e-9) & (f.t[on] <= tb + 1e-9))
        assert np.all(on[(f.t > ta + 1e-6) & (f.t < tb - 1e-6)])
    assert f.contact_min == pytest.approx(m.min() * G, rel=1e-14)


def test_vanishing_masses_reproduce_moving_forces_for_any_train():
    x, m = irregular_train()
    v = np.array([22.0, 37.0, 51.0])
    df = daf_spectrum(**BEAM, axle_positions=x, axle_masses=m * 1e-7, speeds=v, model="force")
    dm = daf_spectrum(**BEAM, axle_positions=x, axle_masses=m * 1e-7, speeds=v, model="mass")
    np.testing.assert_allclose(dm, df, rtol=1e-4)


def test_table1_alpha_via_axle_positions():
    # paper Table 1: N = 15, l_m = 0.3 l, beta = 0.15 -> alpha = 0.831 (+/- 0.010)
    res = find_resonance(**BEAM, **NEW, v_min=0.6 * VP, v_max=1.1 * VP)
    assert abs(res.speed / VP - 0.831) <= 0.010


def _reference_mass(x, masses, v, n=3):
    """Independent solve_ivp of paper Eq. 9-18 (positive down) with per-axle masses."""
    A = math.sqrt(2.0 / (RHOA * L))
    kk = np.arange(1, n + 1) * math.pi / L
    om2 = (kk**2 * math.sqrt(EI / RHOA)) ** 2

    def rhs(t, y):
        q, qd = y[:n], y[n:]
        M = np.eye(n)
        rhs_ = -om2 * q
        for xk, mk in zip(x, masses, strict=True):
            X = v * t - xk
            if 0.0 <= X <= L:
                w, dw, ddw = (
                    A * np.sin(kk * X),
                    A * kk * np.cos(kk * X),
                    -A * kk**2 * np.sin(kk * X),
                )
                M += mk * np.outer(w, w)
                rhs_ = rhs_ + mk * w * (G - 2 * v * (dw @ qd) - v * v * (ddw @ q))
        return np.concatenate((qd, np.linalg.solve(M, rhs_)))

    t_end = (x[-1] + L) / v
    t = np.linspace(0.0, t_end, 4001)
    sol = solve_ivp(
        rhs, (0.0, t_end), np.zeros(2 * n), method="DOP853", rtol=1e-10, atol=1e-14, t_eval=t
    )
    return sol.t, (A * np.sin(kk * L / 2)) @ sol.y[:n]


def test_many_axles_on_the_span_modal_woodbury_form():
    # 1.2 m spacing: up to 17 axles on the span, more than the 3 modes (n x n system solved)
    x = np.arange(14) * 1.2
    m = np.linspace(4e3, 9e3, 14)
    t_ref, w_ref = _reference_mass(x, m, 23.0)
    r = simulate(**BEAM, axle_positions=x, axle_masses=m, speed=23.0, model="mass")
    w = np.interp(t_ref, r.t, r.w_mid)
    assert np.max(np.abs(w - w_ref)) < 2e-4 * np.max(np.abs(w_ref))


def test_few_axles_contact_form_with_unequal_masses():
    x, m = irregular_train()
    t_ref, w_ref = _reference_mass(x[:6], m[:6] * 3, 29.0)
    r = simulate(**BEAM, axle_positions=x[:6], axle_masses=m[:6] * 3, speed=29.0, model="mass")
    w = np.interp(t_ref, r.t, r.w_mid)
    assert np.max(np.abs(w - w_ref)) < 2e-4 * np.max(np.abs(w_ref))


@pytest.mark.parametrize("model", ["force", "mass"])
def test_workers_do_not_change_results(model):
    x, P = hslm_a(3)
    kw = dict(
        **BEAM, axle_positions=x, axle_masses=P / G, model=model, speeds=np.linspace(40.0, 90.0, 7)
    )
    a = sweep(**kw, workers=1)
    b = sweep(**kw, workers=2)
    c = sweep(**kw)
    assert np.array_equal(a.daf, b.daf) and np.array_equal(a.daf, c.daf)
    r1 = find_resonance(**BEAM, **OLD, v_min=0.6 * VP, v_max=1.1 * VP, workers=1)
    r2 = find_resonance(**BEAM, **OLD, v_min=0.6 * VP, v_max=1.1 * VP, workers=3)
    assert r1.speed == r2.speed and r1.daf == r2.daf


@pytest.mark.parametrize("bad", [0, -1, 1.5, "two"])
def test_bad_workers(bad):
    with pytest.raises(ValueError, match="workers"):
        sweep(**BEAM, **OLD, speeds=[20.0], workers=bad)
    with pytest.raises(ValueError, match="workers"):
        simulate(**BEAM, **OLD, speed=20.0, workers=bad)


def test_keep_axle_histories_false_drops_only_the_per_axle_arrays():
    a = simulate(**BEAM, **OLD, speed=0.83 * VP)
    b = simulate(**BEAM, **OLD, speed=0.83 * VP, keep_axle_histories=False)
    assert b.contact_force.shape == (0, a.t.size) == b.body_disp.shape
    assert np.array_equal(a.w_mid, b.w_mid) and a.daf == b.daf and a.acc_max == b.acc_max
    assert a.contact_min == b.contact_min


@pytest.mark.parametrize("model", ["force", "mass"])
def test_estimate_work_matches_a_simulation(model):
    x, P = hslm_a(1)
    est = estimate_work(EI, RHOA, L, x, [60.0, 90.0], 3, model=model)
    assert isinstance(est, WorkEstimate)
    r = simulate(**BEAM, axle_positions=x, axle_masses=P / G, speed=60.0, model=model)
    nbytes = r.t.nbytes + r.w_mid.nbytes + r.w_n.nbytes + r.acc_mid.nbytes
    nbytes += r.contact_force.nbytes + r.body_disp.nbytes
    # its step count bounds the node count from above by at most 2N + 2 per speed
    assert r.t.size <= est.history_bytes / (8 * (4 + 2 * x.size)) <= r.t.size + 2 * x.size + 3
    assert est.history_bytes == pytest.approx(nbytes, rel=0.02)
    s90 = simulate(**BEAM, axle_positions=x, axle_masses=P / G, speed=90.0, model=model).t.size
    assert r.t.size + s90 <= est.steps <= r.t.size + s90 + 4 * x.size + 6
    on = x.size * L / (x[-1] + L)
    assert est.axle_steps == pytest.approx(est.steps * on, abs=1.0)
    with pytest.raises(ValueError, match="axle_positions"):
        estimate_work(EI, RHOA, L, [0.0, -1.0], [60.0], 3)
    big = estimate_work(EI, RHOA, L, x, [0.05], 50)
    assert big.steps > MAX_STEPS


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_lock_step_mass_batches_match_single_passages(zeta):
    # sweep batches moving-mass speeds (shared distance steps, step <= each speed's own);
    # simulate runs each passage alone: DAF and accelerations agree to solver accuracy
    x, P = hslm_a(6)
    kw = dict(**BEAM, axle_positions=x, axle_masses=P / G, damping=zeta)
    v = np.linspace(40.0, 75.0, 9)
    s = sweep(**kw, speeds=v)
    for i, vi in enumerate(v):
        r = simulate(**kw, speed=float(vi), keep_axle_histories=False)
        assert s.daf[i] == pytest.approx(r.daf, rel=2e-5)
        assert s.acc_max[i] == pytest.approx(r.acc_max, rel=2e-3)
        assert s.contact_min[i] == pytest.approx(r.contact_min, rel=2e-2)


def test_batches_cover_every_speed_once_largest_work_first():
    """The lock-step batches hold each speed once, span at most _BATCH_SPREAD, hold at most
    cap speeds, and come largest estimated work first (the threads take them in that order)."""
    from solver import core

    x, P = hslm_a(1)
    s = core._setup(
        BEAM["EI"],
        BEAM["rhoA"],
        BEAM["span"],
        None,
        None,
        None,
        x,
        P / G,
        "mass",
        3,
        0.0,
        24,
        None,
        0.0,
        G,
    )
    flat = np.arange(144, 421) / 3.6
    items = core._batches(s, flat)
    assert np.array_equal(np.sort(np.concatenate(items)), np.arange(flat.size))
    cap = min(core._BATCH_MAX, max(8, -(-flat.size // 4)))
    span = s.length + s.span
    work = []
    for idx in items:
        v = flat[idx]
        assert idx.size <= cap and v.max() <= core._BATCH_SPREAD * v.min() * (1 + 1e-12)
        work.append(span / s.ds_batch(float(v.min())) * (core._BATCH_FIXED + idx.size))
    assert work == sorted(work, reverse=True) and len(items) >= 4

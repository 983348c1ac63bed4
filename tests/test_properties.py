"""Invariants of the closed form for random valid inputs (hypothesis).

Properties from [AK2016] Eq. (25)/(26) and the definition of k (§3): alpha = (1 + k beta)^-1/2 lies
in (0, 1] and falls as beta grows at fixed k; v_res = alpha v_p <= v_p for every harmonic; k is a
count of masses on the span, 1 <= k <= N, and no more than fit on it, floor(l/l_m) + 1.
"""

from __future__ import annotations

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from calc import check_bridge
from calc import equations as eq
from calc.static import static_max

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def inputs(draw):
    span = draw(st.floats(5.0, 100.0))
    EI = draw(st.floats(1e8, 1e12))
    rhoA = draw(st.floats(2e3, 5e4))
    M = draw(st.floats(1e3, 3e4))
    N = draw(st.integers(1, 60))
    ratio = draw(st.floats(0.1, 3.0))
    harmonics = draw(st.lists(st.integers(1, 10), min_size=1, max_size=5, unique=True))
    return {
        "bridge": {"span": span, "EI": EI, "mass_per_length": rhoA},
        "train": {"n_axles": N, "spacing": ratio * span, "axle_mass": M},
        "analysis": {"harmonics": harmonics},
    }


@SETTINGS
@given(inputs())
def test_check_bridge_invariants(data):
    res = check_bridge(data, confirm=False)
    l = data["bridge"]["span"]
    lm = data["train"]["spacing"]
    N = data["train"]["n_axles"]
    assert 0.0 < res.alpha <= 1.0
    assert 0.0 < res.alpha_mean <= 1.0
    assert 1 <= res.k <= N
    assert res.k <= math.floor(l / lm) + 1
    assert len(res.k_positions) == res.k
    assert all(0.0 < x < l for x in res.k_positions)
    for h in res.harmonics:
        assert h.v_res <= h.v_p
        assert h.v_res_mean <= h.v_p
        assert h.v_res > 0.0
        assert 0.0 <= h.cancellation <= 1.0
    assert res.v_res <= res.v_p
    # harmonics are v_p,1 / j
    for h in res.harmonics:
        assert math.isclose(h.v_p * h.j, res.v_p, rel_tol=1e-12)


@SETTINGS
@given(st.integers(0, 60), st.floats(0.0, 10.0), st.floats(0.0, 10.0))
def test_alpha_decreasing_in_beta(k, b1, b2):
    lo, hi = sorted((b1, b2))
    a_lo, a_hi = eq.alpha(k, lo), eq.alpha(k, hi)
    assert 0.0 < a_hi <= a_lo <= 1.0
    if k > 0 and hi > lo * (1 + 1e-9) + 1e-12:
        assert a_hi < a_lo


@SETTINGS
@given(st.integers(1, 60), st.floats(0.1, 3.0))
def test_k_bounds(N, ratio):
    s = static_max(N, ratio)
    assert 1 <= s.k <= N
    assert s.k <= math.floor(1.0 / ratio) + 1
    assert len(s.positions) == s.k
    assert all(0.0 < u < 1.0 for u in s.positions)
    # the maximum is at least one mass at midspan and at most k masses at midspan
    assert 1.0 - 1e-12 <= s.deflection <= s.k + 1e-12
    # ties within 1e-9 relative go to the larger count, so compare to that tolerance
    assert math.isclose(max(s.best_by_count.values()), s.deflection, rel_tol=1e-9)
    assert math.isclose(s.best_by_count[s.k], s.deflection, rel_tol=1e-9)


@SETTINGS
@given(st.integers(1, 40), st.floats(0.1, 3.0))
def test_k_monotone_in_train_length(N, ratio):
    """Adding masses to the train never lowers the static maximum."""
    assert static_max(N + 1, ratio).deflection >= static_max(N, ratio).deflection - 1e-12

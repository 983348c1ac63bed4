"""Static midspan maxima of calc.lm71: LM71 x alpha and any axle list, simply supported span.

Source of the expected numbers: the midspan influence lines of a simply supported span (any
strength-of-materials text) -- moment eta_M = u/2, deflection eta_w = u (3L^2 - 4u^2)/(48 EI),
u = min(x, L - x) -- written again below, independently of calc.lm71. The distributed load is
integrated here by Gauss-Legendre quadrature on pieces split at midspan (exact for these
polynomials), and every maximum is found by a brute-force search over load positions (a grid,
then local grid refinement around the best local maxima). LM71: EN 1991-2 Fig. 6.1, four 250 kN
axles at 1.6 m inside a 6.4 m group, 80 kN/m outside it. HSLM-A1: the recipe of EN 1991-2
Fig. 6.12 as written in bridge-check REFERENCES (50 axles, 397.525 m, 8 500 kN).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from calc.lm71 import (
    lm71_centred_moment,
    lm71_midspan_deflection,
    lm71_midspan_effects,
    lm71_midspan_moment,
    static_midspan_effects,
)
from calc.static import static_max

Q, q = 250e3, 80e3  # N, N/m
OFFSETS = np.array([-2.4, -0.8, 0.8, 2.4])
HALF_GROUP = 3.2
EI = 2.0e10  # N m^2
GL_T, GL_W = np.polynomial.legendre.leggauss(4)


def eta(x, L, kind):
    """Midspan influence line: moment [m per N] or deflection [m per N] for a load at x [m]."""
    x = np.asarray(x, dtype=float)
    u = np.minimum(x, L - x)
    on = (x > 0) & (x < L)
    if kind == "M":
        return np.where(on, u / 2, 0.0)
    return np.where(on, u * (3 * L * L - 4 * u * u) / (48 * EI), 0.0)


def udl(a, b, L, kind):
    """Integral of the influence line over [a, b] clipped to the span (a, b arrays)."""
    total = 0.0
    for lo, hi in ((0.0, L / 2), (L / 2, L)):
        aa = np.clip(a, lo, hi)
        bb = np.clip(b, lo, hi)
        mid, half = (aa + bb) / 2, (bb - aa) / 2
        x = mid[..., None] + half[..., None] * GL_T
        total = total + half * (eta(x, L, kind) @ GL_W)
    return total


def lm71_brute(shift, L, kind):
    """LM71 (alpha = 1) midspan effect with the group centred at L/2 + shift (array)."""
    c = L / 2 + np.asarray(shift, dtype=float)
    axles = Q * eta(c[:, None] + OFFSETS, L, kind).sum(axis=1)
    inf = np.full_like(c, 1e9)
    return axles + q * (udl(-inf, c - HALF_GROUP, L, kind) + udl(c + HALF_GROUP, inf, L, kind))


def brute_max(f, lo, hi, step, n_best=6):
    """Grid search of f on [lo, hi], then two local refinements around the best local maxima."""
    s = np.arange(lo, hi + step, step)
    v = f(s)
    peak = np.r_[True, v[1:] >= v[:-1]] & np.r_[v[:-1] >= v[1:], True]
    idx = np.flatnonzero(peak)
    idx = idx[np.argsort(v[idx])[::-1][:n_best]]
    best_v, best_s = -np.inf, None
    for i in idx:
        c, w = s[i], step
        for _ in range(3):
            ss = np.linspace(c - 2 * w, c + 2 * w, 2001)
            vv = f(ss)
            j = int(np.argmax(vv))
            c, w = ss[j], 4 * w / 2000
        if vv[j] > best_v:
            best_v, best_s = vv[j], c
    return best_v, best_s


LM71_SPANS = [
    0.5,
    1.0,
    1.6,
    2.0,
    3.0,
    4.0,
    4.8,
    5.0,
    6.0,
    6.4,
    7.0,
    8.0,
    10.0,
    15.0,
    20.0,
    30.0,
    50.0,
    100.0,
]


@pytest.mark.parametrize("L", LM71_SPANS)
def test_lm71_maxima_agree_with_brute_force_placement(L):
    r = lm71_midspan_effects(L, EI)
    hi = L / 2 + 4.0
    m_bf, _ = brute_max(lambda s: lm71_brute(s, L, "M"), -hi, hi, 1e-3)
    w_bf, _ = brute_max(lambda s: lm71_brute(s, L, "w"), -hi, hi, 1e-3)
    assert r.moment == pytest.approx(m_bf, rel=1e-8)
    assert r.deflection == pytest.approx(w_bf, rel=1e-9)
    assert r.moment >= m_bf * (1 - 1e-12) and r.deflection >= w_bf * (1 - 1e-12)
    # the positions reported give the values reported
    assert lm71_brute(np.array([r.moment_position]), L, "M")[0] == pytest.approx(
        r.moment, rel=1e-12
    )
    assert lm71_brute(np.array([r.deflection_position]), L, "w")[0] == pytest.approx(
        r.deflection, rel=1e-12
    )


@pytest.mark.parametrize("L", [6.0, 7.0, 8.0, 10.0, 20.0, 40.0, 100.0])
def test_lm71_deflection_maximum_is_the_centred_group(L):
    r = lm71_midspan_effects(L, EI)
    assert r.deflection_position == pytest.approx(0.0, abs=1e-9)
    assert r.deflection == pytest.approx(lm71_brute(np.array([0.0]), L, "w")[0], rel=1e-12)


@pytest.mark.parametrize("L", [8.0, 10.0, 20.0, 40.0, 100.0])
def test_lm71_moment_maximum_has_an_axle_at_midspan_not_the_centred_group(L):
    """The brief expected the centred group; the search says otherwise. Shifting the group by
    s <= 0.8 m keeps two axles each side of midspan (no change from the axles) and moves the
    6.4 m gap of the UDL off the peak of the influence line: + q s^2/2, i.e. q 0.8^2/2 =
    25.6 kN m at s = 0.8 m (an axle at midspan); beyond, three axles on one side lose more."""
    r = lm71_midspan_effects(L, EI)
    assert r.moment_position == pytest.approx(0.8, abs=1e-12)
    assert r.moment - lm71_centred_moment(L) == pytest.approx(q * 0.8**2 / 2, rel=1e-9)


def test_lm71_hand_values():
    # L = 20, centred: q L^2/8 - 3.2 q (L/2 - 1.6) + 2 Q (L/2 - 1.6) = 4000 - 2150.4 + 4200 kN m
    assert lm71_centred_moment(20.0) == pytest.approx(6049.6e3, rel=1e-12)
    assert lm71_midspan_moment(20.0) == pytest.approx(6075.2e3, rel=1e-12)

    # L = 20, centred deflection: 5 q L^4/384 - q * 2 * int_{6.8}^{10} x(3L^2 - 4x^2)/48 dx
    # + 2 Q [9.2 (1200 - 4 * 9.2^2) + 7.6 (1200 - 4 * 7.6^2)]/48, all / EI
    def F(x):
        return (1.5 * 400 * x**2 - x**4) / 48

    w = (
        5 * q * 20**4 / 384
        - 2 * q * (F(10.0) - F(6.8))
        + 2 * Q * (9.2 * (1200 - 4 * 9.2**2) + 7.6 * (1200 - 4 * 7.6**2)) / 48
    ) / EI
    assert lm71_midspan_deflection(20.0, EI) == pytest.approx(w, rel=1e-12)
    # L = 1 (shorter than the 1.6 m axle spacing): one axle at midspan, nothing else on the span
    assert lm71_midspan_moment(1.0) == pytest.approx(Q * 1.0 / 4, rel=1e-12)
    assert lm71_midspan_deflection(1.0, EI) == pytest.approx(Q * 1.0 / (48 * EI), rel=1e-12)
    # L = 2: axle at midspan, neighbours 1.6 m away are off, UDL 0.2 m on at the far end:
    # 250 * 0.5 + 80 * int_0^0.2 x/2 dx = 125 + 0.8 kN m
    assert lm71_midspan_moment(2.0) == pytest.approx(125.8e3, rel=1e-12)


def test_lm71_alpha_scales_both_effects():
    a = lm71_midspan_effects(20.0, EI, alpha=1.33)
    b = lm71_midspan_effects(20.0, EI)
    assert a.moment == pytest.approx(1.33 * b.moment, rel=1e-14)
    assert a.deflection == pytest.approx(1.33 * b.deflection, rel=1e-14)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"span": 0.0}, "span"),
        ({"EI": -1.0}, "EI"),
        ({"alpha": 0.0}, "alpha"),
        ({"span": float("nan")}, "span"),
    ],
)
def test_lm71_bad_input_names_the_field(kwargs, field):
    args = {"span": 20.0, "EI": EI, "alpha": 1.0} | kwargs
    with pytest.raises(ValueError, match=f"^{field} "):
        lm71_midspan_effects(**args)


# --- any axle list
def train_brute(p, P, L, kind):
    def f(s):
        return eta(s[:, None] - p[None, :], L, kind) @ P

    step = min(L, 10.0) / 500
    return brute_max(f, p.min(), p.max() + L, step)


def hslm_a1():
    N, D, d, P = 18, 18.0, 2.0, 170e3
    Lt = 37.525 + (N + 2) * D
    x = [0, 3, 14, 17, 20.525, 20.525 + d]
    for i in range(1, N + 2):
        c = 18.7625 + i * D
        x += [c - d / 2, c + d / 2]
    x += [Lt - 20.525 - d, Lt - 20.525, Lt - 17, Lt - 14, Lt - 3, Lt]
    x = np.array(x, dtype=float)
    return x, np.full(x.size, P)


def test_hslm_a1_recipe_matches_the_reference_totals():
    x, P = hslm_a1()
    assert x.size == 50 and x.max() == pytest.approx(397.525) and P.sum() == pytest.approx(8.5e6)


def random_train(seed, n):
    rng = np.random.default_rng(seed)
    p = np.r_[0.0, np.cumsum(rng.uniform(0.5, 12.0, n - 1))]
    return p, rng.uniform(50e3, 250e3, n)


TRAINS = {
    "hslm_a1": hslm_a1(),
    "random_12": random_train(1, 12),
    "random_30": random_train(2, 30),
    "unsorted": (np.array([5.0, 0.0, 2.5, 11.0]), np.array([1e5, 2e5, 1.5e5, 0.5e5])),
}


@pytest.mark.parametrize("name", sorted(TRAINS))
@pytest.mark.parametrize("L", [3.0, 13.7, 20.0, 40.0])
def test_static_midspan_effects_agree_with_brute_force(name, L):
    p, P = TRAINS[name]
    r = static_midspan_effects(p, P, L, EI)
    m_bf, _ = train_brute(p, P, L, "M")
    w_bf, _ = train_brute(p, P, L, "w")
    assert r.moment == pytest.approx(m_bf, rel=1e-8)
    assert r.deflection == pytest.approx(w_bf, rel=1e-9)
    assert r.moment >= m_bf * (1 - 1e-12) and r.deflection >= w_bf * (1 - 1e-12)
    at = np.array([r.moment_position, r.deflection_position])
    assert (eta(at[0] - p, L, "M") @ P) == pytest.approx(r.moment, rel=1e-12)
    assert (eta(at[1] - p, L, "w") @ P) == pytest.approx(r.deflection, rel=1e-12)


def test_static_midspan_effects_one_axle():
    L, P = 20.0, 170e3
    r = static_midspan_effects([0.0], [P], L, EI)
    assert r.moment == pytest.approx(P * L / 4, rel=1e-14)
    assert r.deflection == pytest.approx(P * L**3 / (48 * EI), rel=1e-12)
    assert r.moment_position == pytest.approx(L / 2) and r.deflection_position == pytest.approx(
        L / 2
    )


def test_static_midspan_effects_two_axles_by_hand():
    # d = 3 on L = 20: moment, one axle at midspan and one at 7 m: P (20/4 + 7/2) = 8.5 P;
    # deflection, symmetric at 8.5 m and 11.5 m: 2 P 8.5 (1200 - 4 * 8.5^2)/(48 EI) = 15487 P/(48 EI)
    P = 100e3
    r = static_midspan_effects([0.0, 3.0], [P, P], 20.0, EI)
    assert r.moment == pytest.approx(8.5 * P, rel=1e-14)
    assert r.deflection == pytest.approx(15487 * P / (48 * EI), rel=1e-12)
    assert r.deflection_position == pytest.approx(11.5, abs=1e-9)


@pytest.mark.parametrize(("n", "ratio"), [(15, 0.3), (15, 0.6), (15, 0.4), (15, 0.25), (3, 0.2)])
def test_static_midspan_deflection_matches_calc_static_for_regular_trains(n, ratio):
    L, P = 25.0, 200e3
    r = static_midspan_effects(np.arange(n) * ratio * L, np.full(n, P), L, EI)
    ref = static_max(n, ratio).deflection * P * L**3 / (48 * EI)
    assert r.deflection == pytest.approx(ref, rel=1e-9)


@pytest.mark.parametrize(
    ("positions", "loads", "match"),
    [
        ([], [], "positions"),
        ([0.0, 1.0], [1.0], "loads"),
        ([0.0], [-1.0], "loads"),
        ([float("nan")], [1.0], "positions"),
    ],
)
def test_static_midspan_effects_bad_input(positions, loads, match):
    with pytest.raises(ValueError, match=f"^{match}"):
        static_midspan_effects(positions, loads, 20.0, EI)


@settings(max_examples=60, deadline=None)
@given(
    gaps=st.lists(st.floats(0.3, 30.0), min_size=0, max_size=15),
    loads=st.lists(st.floats(1e3, 3e5), min_size=16, max_size=16),
    L=st.floats(1.0, 80.0),
    s=st.lists(st.floats(0.0, 1.0), min_size=20, max_size=20),
)
def test_no_train_position_exceeds_the_maxima(gaps, loads, L, s):
    p = np.r_[0.0, np.cumsum(gaps)]
    P = np.array(loads[: p.size])
    r = static_midspan_effects(p, P, L, EI)
    pos = p.min() + np.array(s) * (p.max() + L - p.min())
    assert np.all(eta(pos[:, None] - p, L, "M") @ P <= r.moment * (1 + 1e-12))
    assert np.all(eta(pos[:, None] - p, L, "w") @ P <= r.deflection * (1 + 1e-12))

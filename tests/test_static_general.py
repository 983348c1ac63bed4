"""static_max_axles: static position of maximum midspan deflection for any axle list.

Source of the expected numbers: the midspan deflection influence line of a simply supported span,
delta(a) = P a (3 l^2 - 4 a^2) / (48 EI) for a <= l/2, symmetric about midspan, re-typed below;
hand sums of it for uniform trains (the same configurations as tests/test_static_k.py, from
[AK2016] Table 1 and by hand); and a brute-force scan of every train position on a fine grid,
written here independently of calc.static.
"""

from __future__ import annotations

import numpy as np
import pytest

from calc.static import static_max, static_max_axles
from calc.trains import get


def delta_EI(a, span):
    """Midspan deflection x EI [N m^3] of a unit load at a [m] (array)."""
    a = np.asarray(a, dtype=float)
    b = np.minimum(a, span - a)
    return np.where((a > 0) & (a < span), b * (3 * span**2 - 4 * b**2) / 48.0, 0.0)


def brute(positions, loads, span, n=200_001):
    """Best midspan deflection x EI over a fine grid of lead-axle positions."""
    x = np.asarray(positions) - positions[0]
    s = np.linspace(0.0, x[-1] + span, n)
    best = 0.0
    for chunk in np.array_split(s, max(1, n // 2000)):
        f = (delta_EI(chunk[:, None] - x[None, :], span) * np.asarray(loads)[None, :]).sum(axis=1)
        best = max(best, float(f.max()))
    return best


# Uniform trains, span 10 m: (N, l_m/l, k, positions/l on the span, deflection in P l^3/48EI).
HAND = [
    (15, 0.3, 3, (0.2, 0.5, 0.8), 2.136),  # [AK2016] Table 1, k = 3
    (25, 0.3, 3, (0.2, 0.5, 0.8), 2.136),
    (15, 0.6, 2, (0.2, 0.8), 1.136),  # [AK2016] Table 1, k = 2
    (15, 0.4, 3, (0.1, 0.5, 0.9), 1.592),
    (15, 0.5, 2, (0.25, 0.75), 1.375),
    (15, 0.25, 4, (0.125, 0.375, 0.625, 0.875), 2.5625),
    (15, 0.2, 5, (0.1, 0.3, 0.5, 0.7, 0.9), 3.176),
    (15, 1.5, 1, (0.5,), 1.0),
    (2, 0.3, 2, (0.35, 0.65), 1.757),
    (3, 0.2, 3, (0.3, 0.5, 0.7), 2.584),
    (1, 0.3, 1, (0.5,), 1.0),
]


@pytest.mark.parametrize(("N", "d", "k", "pos", "f"), HAND, ids=[f"N{r[0]}-d{r[1]}" for r in HAND])
def test_uniform_train_by_hand_and_as_static_max(N, d, k, pos, f):
    span, P, M = 10.0, 2.0e5, 2.0e5 / 9.80665
    st = static_max_axles(np.arange(N) * d * span, np.full(N, P), span)
    assert st.k == k
    assert sorted(v / span for v in st.x_on_span) == pytest.approx(sorted(pos), abs=1e-9)
    assert st.deflection_EI == pytest.approx(f * P * span**3 / 48.0, rel=1e-9)
    assert st.load_on_span == pytest.approx(k * P, rel=1e-12)
    assert st.mass_on_span == pytest.approx(k * M, rel=1e-12)
    old = static_max(N, d)  # the uniform-train search it generalises
    assert (st.k, st.deflection_EI) == (old.k, pytest.approx(old.deflection * P * span**3 / 48))


def test_result_is_consistent():
    t = get("HSLM-A1")
    st = static_max_axles(t.positions, t.loads, 20.0)
    assert st.on_span == tuple(range(st.on_span[0], st.on_span[-1] + 1))
    x = st.lead_position - t.positions[list(st.on_span)]
    assert st.x_on_span == pytest.approx(x, abs=1e-12)
    assert all(0 < v < 20.0 for v in st.x_on_span)
    direct = float((delta_EI(np.array(st.x_on_span), 20.0) * t.loads[list(st.on_span)]).sum())
    assert st.deflection_EI == pytest.approx(direct, rel=1e-12)
    assert st.mass_on_span == pytest.approx(t.masses[list(st.on_span)].sum(), rel=1e-12)


CASES = [
    ("HSLM-A1", 20.0),
    ("HSLM-A4", 7.5),
    ("HSLM-A10", 40.0),
    ("ICE2", 30.0),
    ("Talgo350", 15.0),
    ("AVE", 60.0),
]


@pytest.mark.parametrize(("name", "span"), CASES)
def test_exact_search_beats_a_fine_grid(name, span):
    t = get(name)
    st = static_max_axles(t.positions, t.loads, span)
    b = brute(t.positions, t.loads, span)
    # Exact maximum >= every grid point, and the grid gets within its resolution of it.
    assert st.deflection_EI >= b * (1 - 1e-12)
    assert st.deflection_EI == pytest.approx(b, rel=1e-6)


def test_unequal_loads_by_hand():
    # Span 10 m, a heavy axle (3P) leading a light one (P) 4 m behind; lead at s (units of l).
    # Heavy axle at midspan: 3 g(0.5) + g(0.1) = 3 + 0.296. Moving on, the heavy axle's slope is 0
    # there and the light one's 2.88 > 0, so the maximum lies at s in (0.5, 0.7), where the slope
    # 3 g'(s) + g'(s - 0.4) changes sign (-3.84 at 0.7): found by bisection on a numerical slope.
    g = lambda u: min(u, 1 - u) * (3 - 4 * min(u, 1 - u) ** 2)  # noqa: E731
    f = lambda s: 3 * g(s) + g(s - 0.4)  # noqa: E731  (lead at s, in units of l)
    lo, hi = 0.5, 0.7  # derivative changes sign here
    dfun = lambda s: (f(s + 1e-7) - f(s - 1e-7)) / 2e-7  # noqa: E731
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if dfun(mid) > 0 else (lo, mid)
    s_star = 0.5 * (lo + hi)
    best = max(f(s_star), f(0.5))
    st = static_max_axles([0.0, 4.0], [3.0, 1.0], 10.0)
    assert st.deflection_EI == pytest.approx(best * 1000 / 48, rel=1e-9)
    assert st.k == 2 and st.load_on_span == 4.0


def test_rejects_bad_input():
    for args in [([], [], 10.0), ([0, 1], [1], 10.0), ([0, 1], [1, -1], 10.0),
                 ([1, 0], [1, 1], 10.0), ([0, 1], [1, 1], 0.0), ([0, np.nan], [1, 1], 10.0)]:  # fmt: skip
        with pytest.raises(ValueError):
            static_max_axles(*args)


def test_exact_tie_goes_to_more_axles():
    # A lone axle P at midspan gives 1.0 P l^3/48EI; far behind it, two axles Q = P/1.136 at
    # 0.6 l give 2 Q 0.2 (3 - 4 0.2^2) = 1.136 Q = the same at 0.2 l / 0.8 l. The paper's k is
    # "the maximum number of objects ... that will cause the maximum static deflection": 2.
    span, P = 10.0, 1.0e5
    Q = P / 1.136
    st = static_max_axles([0.0, 20.0, 26.0], [P, Q, Q], span)
    assert st.on_span == (1, 2)
    assert st.deflection_EI == pytest.approx(P * span**3 / 48, rel=1e-9)
    assert st.mass_on_span == pytest.approx(2 * Q / 9.80665, rel=1e-12)

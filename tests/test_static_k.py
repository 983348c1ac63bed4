"""k: masses on the span in the static train position of maximum midspan deflection.

Source of the expected numbers: the midspan deflection influence line of a simply supported span,
delta(a) = P a (3 l^2 - 4 a^2) / (48 EI) for a <= l/2, symmetric about midspan (any strength-of-
materials text), evaluated by hand below in units of P l^3/(48 EI); and [AK2016] Table 1
(k = 3 for l_m = 0.3 l, k = 2 for l_m = 0.6 l). The brute-force check evaluates the same
influence line on a fine grid of train positions, independently of calc.static.
"""

from __future__ import annotations

import numpy as np
import pytest

from calc import check_bridge
from calc.static import static_max


def g(u: float) -> float:
    """Midspan deflection for a unit load at u = a/l, in units of P l^3/(48 EI)."""
    if not 0.0 < u < 1.0:
        return 0.0
    u = min(u, 1.0 - u)
    return u * (3.0 - 4.0 * u * u)


# (N, l_m/l, k, positions of the governing configuration, runner-up count, its positions).
# Hand values (units of P l^3/48EI):
#  0.3: 3 at .2/.5/.8 -> 2(.568)+1 = 2.136; 4 at .05/.35/.65/.95 -> 2(.1495+.8785) = 2.056
#  0.6: 2 at .2/.8 -> 2(.568) = 1.136; 1 at .5 -> 1.0                       ([AK2016] Table 1)
#  0.4: 3 at .1/.5/.9 -> 2(.296)+1 = 1.592; 2 at .3/.7 -> 2(.792) = 1.584 (near-tie, 0.5 %)
#  0.5: 2 at .25/.75 -> 2(.6875) = 1.375; 1 at .5 -> 1.0 (3 at 0/.5/1: the end ones carry nothing)
#  0.25: 4 at .125/.375/.625/.875 -> 2(.3671875+.9140625) = 2.5625; 3 at .25/.5/.75 -> 2.375
#  0.2: 5 at .1/.3/.5/.7/.9 -> 2(.296+.792)+1 = 3.176; 4 at .2/.4/.6/.8 -> 2(.568+.944) = 3.024
#  1.0, 1.5, 3.0: only one mass fits -> 1 at .5 -> 1.0
#  N = 2, 0.3: only two masses exist -> 2 at .35/.65 -> 2(.8785) = 1.757; one alone on the
#             span needs the other off it (u <= .3) -> 1 at .3 -> .792
#  N = 3, 0.2: 3 at .3/.5/.7 -> 2(.792)+1 = 2.584; two alone need the third off (lead <= .4)
#             -> 2 at .2/.4 -> .568+.944 = 1.512
#  N = 1: 1 at .5 -> 1.0
HAND = [
    (15, 0.3, 3, (0.2, 0.5, 0.8), 4, (0.05, 0.35, 0.65, 0.95)),
    (25, 0.3, 3, (0.2, 0.5, 0.8), 4, (0.05, 0.35, 0.65, 0.95)),
    (15, 0.6, 2, (0.2, 0.8), 1, (0.5,)),
    (15, 0.4, 3, (0.1, 0.5, 0.9), 2, (0.3, 0.7)),
    (15, 0.5, 2, (0.25, 0.75), 1, (0.5,)),
    (15, 0.25, 4, (0.125, 0.375, 0.625, 0.875), 3, (0.25, 0.5, 0.75)),
    (15, 0.2, 5, (0.1, 0.3, 0.5, 0.7, 0.9), 4, (0.2, 0.4, 0.6, 0.8)),
    (15, 1.0, 1, (0.5,), None, None),
    (15, 1.5, 1, (0.5,), None, None),
    (15, 3.0, 1, (0.5,), None, None),
    (2, 0.3, 2, (0.35, 0.65), 1, (0.3,)),
    (3, 0.2, 3, (0.3, 0.5, 0.7), 2, (0.2, 0.4)),
    (1, 0.3, 1, (0.5,), None, None),
]
HAND_DEFLECTION = {  # the sums written out above, to check g() and the table against each other
    0.3: 2.136,
    0.6: 1.136,
    0.4: 1.592,
    0.5: 1.375,
    0.25: 2.5625,
    0.2: 3.176,
    1.0: 1.0,
}


@pytest.mark.parametrize(
    ("N", "d", "k", "pos", "k2", "pos2"), HAND, ids=[f"N{r[0]}-d{r[1]}" for r in HAND]
)
def test_k_hand_derived(N, d, k, pos, k2, pos2):
    st = static_max(N, d)
    f = sum(g(u) for u in pos)
    if N >= 5 and d in HAND_DEFLECTION:
        assert f == pytest.approx(HAND_DEFLECTION[d], abs=1e-12)
    assert st.k == k
    assert st.k <= N
    assert st.deflection == pytest.approx(f, rel=1e-9)
    assert sorted(st.positions) == pytest.approx(sorted(pos), abs=1e-6)
    if k2 is not None:
        f2 = sum(g(u) for u in pos2)
        assert f2 < f
        assert st.best_by_count[k2] == pytest.approx(f2, rel=1e-9)


def test_near_tie_at_0p4_is_warned(valid_input):
    """l_m = 0.4 l: 3 masses give 1.592 against 1.584 with 2 (0.5 % apart) -> k = 3, warned."""
    valid_input["bridge"]["span"] = 20.0
    valid_input["train"]["spacing"] = 8.0
    res = check_bridge(valid_input, confirm=False)
    assert res.k == 3
    codes = [w.code for w in res.warnings]
    assert "k_near_tie" in codes
    msg = next(w.message for w in res.warnings if w.code == "k_near_tie")
    assert "2" in msg and "1.584" in msg
    assert res.k_best_by_count[2] == pytest.approx(1.584, rel=1e-9)
    assert res.k_best_by_count[3] == pytest.approx(1.592, rel=1e-9)
    # positions in metres: 0.1 l, 0.5 l, 0.9 l
    assert sorted(res.k_positions) == pytest.approx([2.0, 10.0, 18.0], abs=1e-5)


@pytest.mark.parametrize(("d", "near_tie"), [(0.3, False), (0.6, False), (0.2, False)])
def test_no_near_tie_warning_when_clear(valid_input, d, near_tie):
    valid_input["train"]["spacing"] = d * valid_input["bridge"]["span"]
    res = check_bridge(valid_input, confirm=False)
    assert ("k_near_tie" in {w.code for w in res.warnings}) is near_tie


def _brute_force(N: int, d: float, h: float) -> tuple[float, int, dict[int, float]]:
    """Max midspan deflection over lead positions s on a grid of step h (units of l)."""
    s = np.arange(0.0, (N - 1) * d + 1.0 + h, h)
    total = np.zeros_like(s)
    count = np.zeros(s.shape, dtype=int)
    for i in range(N):
        u = s - i * d
        on = (u > 0.0) & (u < 1.0)
        w = np.minimum(u, 1.0 - u)
        total += np.where(on, w * (3.0 - 4.0 * w * w), 0.0)
        count += on
    best_by_count = {int(n): float(total[count == n].max()) for n in np.unique(count)}
    i = int(np.argmax(total))
    return float(total[i]), int(count[i]), best_by_count


BRUTE = [
    (15, 0.3),
    (15, 0.6),
    (25, 0.3),
    (15, 0.5),
    (15, 0.25),
    (15, 0.2),
    (10, 0.15),
    (15, 0.35),
    (15, 0.45),
    (15, 0.7),
    (15, 0.9),
    (15, 1.2),
    (4, 0.1),
    (2, 0.3),
    (1, 0.5),
    (30, 0.12),
    (8, 0.33),
]


@pytest.mark.parametrize(("N", "d"), BRUTE, ids=[f"N{n}-d{d}" for n, d in BRUTE])
def test_k_against_brute_force_grid(N, d):
    h = 2e-5
    f_grid, k_grid, by_count = _brute_force(N, d, h)
    st = static_max(N, d)
    # The grid can only miss the maximum by slope x step: |d delta/ds| <= 3 per mass on the span.
    tol = 3.0 * N * h
    assert f_grid <= st.deflection + 1e-9  # the exact search is never beaten by the grid
    assert st.deflection == pytest.approx(f_grid, abs=tol)
    for n, f in by_count.items():
        if n == 0:
            continue
        assert st.best_by_count[n] == pytest.approx(f, abs=tol)
    # k agrees wherever the runner-up count is clearly below the maximum.
    runner_up = max((f for n, f in by_count.items() if n != k_grid), default=0.0)
    if f_grid - runner_up > 2 * tol:
        assert st.k == k_grid
    assert 1 <= st.k <= N


@pytest.mark.parametrize(
    ("N", "d"),
    [
        (0, 0.3),
        (-1, 0.3),
        (15, 0.0),
        (15, -0.3),
        (15, float("nan")),
        (15, float("inf")),
        (2.5, 0.3),
    ],
)
def test_static_max_rejects_bad_arguments(N, d):
    with pytest.raises(ValueError):
        static_max(N, d)

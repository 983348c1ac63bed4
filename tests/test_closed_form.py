"""The closed form of [AK2016] (Afghani Khoraskani et al., Scientia Iranica A 23, 2016).

Expected numbers come from outside the code under test:
- Table 1 of [AK2016], column "alpha resulted from Eq. (25)" (three decimals as printed);
- the formulas of [AK2016] Eq. (23), (25), (26), (27) and omega_i = (i pi/l)^2 sqrt(EI/rhoA)
  (§3, before Eq. 27), re-typed here independently of calc.equations;
- REFERENCES.md "Mean occupancy" (alpha-bar) and "Resonance cancellation" ([YYH1997]);
- the frequencies documented in the comments of examples/*.yaml.
"""

from __future__ import annotations

import math

import pytest

from calc import check_bridge, load_input
from calc import equations as eq

# [AK2016] Table 1: (N, l_m/l, k, beta, alpha from Eq. (25)), and the example file of each row.
TABLE1 = [
    ("table1_N15_lm03_b010.yaml", 15, 0.3, 3, 0.10, 0.877),
    ("table1_N15_lm03_b015.yaml", 15, 0.3, 3, 0.15, 0.830),
    ("table1_N15_lm03_b020.yaml", 15, 0.3, 3, 0.20, 0.791),
    ("table1_N15_lm06_b010.yaml", 15, 0.6, 2, 0.10, 0.913),
    ("table1_N15_lm06_b015.yaml", 15, 0.6, 2, 0.15, 0.877),
    ("table1_N15_lm06_b020.yaml", 15, 0.6, 2, 0.20, 0.845),
    ("table1_N25_lm03_b010.yaml", 25, 0.3, 3, 0.10, 0.877),
    ("table1_N25_lm03_b015.yaml", 25, 0.3, 3, 0.15, 0.830),
    ("table1_N25_lm03_b020.yaml", 25, 0.3, 3, 0.20, 0.791),
]
T1_IDS = [row[0].removesuffix(".yaml") for row in TABLE1]


@pytest.mark.parametrize(("fname", "N", "ratio", "k", "beta", "alpha"), TABLE1, ids=T1_IDS)
def test_table1_alpha_through_check_bridge(repo, fname, N, ratio, k, beta, alpha):
    """[AK2016] Table 1, Eq. (25) column: k and alpha to three decimals from the example file."""
    path = repo / "examples" / fname
    inp = load_input(path)
    # The example file is the Table 1 case it claims to be.
    assert inp.train.n_axles == N
    assert inp.train.spacing / inp.bridge.span == pytest.approx(ratio, rel=1e-12)
    assert inp.train.axle_mass / (inp.bridge.mass_per_length * inp.bridge.span) == pytest.approx(
        beta, rel=1e-12
    )
    res = check_bridge(path, confirm=False)
    assert res.confirmation is None
    assert res.k == k
    assert res.beta == pytest.approx(beta, rel=1e-12)
    assert round(res.alpha, 3) == alpha
    # Eq. (26) at j = 1 with the table's alpha (printed to 3 decimals: +-0.0005 relative slack).
    assert res.v_res / res.v_p == pytest.approx(alpha, abs=5e-4)


@pytest.mark.parametrize(("fname", "N", "ratio", "k", "beta", "alpha"), TABLE1, ids=T1_IDS)
def test_table1_alpha_equation(fname, N, ratio, k, beta, alpha):
    """[AK2016] Table 1, Eq. (25) column through calc.equations.alpha(k, beta)."""
    assert round(eq.alpha(k, beta), 3) == alpha
    assert eq.alpha(k, beta) == pytest.approx((1.0 + k * beta) ** -0.5, rel=1e-15)


# Independent closed form of [AK2016]; the code under test must agree to rounding.
def _omega_1(l, EI, rhoA):
    return (math.pi / l) ** 2 * math.sqrt(EI / rhoA)  # [AK2016] §3, omega_i with i = 1


CLOSED_FORM_FILES = [
    "default.yaml",
    "table1_N15_lm03_b010.yaml",
    "table1_N15_lm06_b020.yaml",
    "table1_N25_lm03_b015.yaml",
]


@pytest.mark.parametrize("fname", CLOSED_FORM_FILES)
def test_closed_form_against_independent_formulas(repo, fname):
    res = check_bridge(repo / "examples" / fname, confirm=False)
    b, tr = res.input.bridge, res.input.train
    l, EI, rhoA, lm, M = b.span, b.EI, b.mass_per_length, tr.spacing, tr.axle_mass
    w1 = _omega_1(l, EI, rhoA)
    beta = M / (rhoA * l)
    alpha = 1.0 / math.sqrt(1.0 + res.k * beta)  # Eq. (25)
    alpha_bar = (1.0 + beta * l / lm) ** -0.5  # REFERENCES.md, mean occupancy
    assert res.omega_1 == pytest.approx(w1, rel=1e-12)
    assert res.f_1 == pytest.approx(w1 / (2 * math.pi), rel=1e-12)
    assert res.beta == pytest.approx(beta, rel=1e-12)
    assert res.alpha == pytest.approx(alpha, rel=1e-12)
    assert res.alpha_mean == pytest.approx(alpha_bar, rel=1e-12)
    # Eq. (27): the primary moving-mass resonance speed of a simply supported span.
    v27 = alpha * math.sqrt(EI / rhoA) * math.pi * lm / (2 * l**2)
    assert res.v_res == pytest.approx(v27, rel=1e-12)
    assert res.v_p == pytest.approx(lm * w1 / (2 * math.pi), rel=1e-12)  # Eq. (23), j = 1
    assert res.v_res_mean == pytest.approx(alpha_bar * res.v_p, rel=1e-12)
    assert [h.j for h in res.harmonics] == res.input.analysis.harmonics
    for h in res.harmonics:
        vp = lm * w1 / (2 * math.pi * h.j)  # Eq. (23)
        assert h.v_p == pytest.approx(vp, rel=1e-12)
        assert h.v_res == pytest.approx(alpha * vp, rel=1e-12)  # Eq. (26)
        assert h.v_res_mean == pytest.approx(alpha_bar * vp, rel=1e-12)
        assert h.v_p_kmh == pytest.approx(3.6 * vp, rel=1e-12)
        assert h.v_res_kmh == pytest.approx(3.6 * alpha * vp, rel=1e-12)
        assert h.v_res_mean_kmh == pytest.approx(3.6 * alpha_bar * vp, rel=1e-12)
        assert h.cancellation == pytest.approx(abs(math.cos(math.pi * h.j * l / lm)), abs=1e-12)


# f_1 as documented in the example files' comments (rounded there to 3 significant digits).
@pytest.mark.parametrize(
    ("fname", "f1_doc"),
    [
        ("default.yaml", 3.97),
        ("table1_N15_lm03_b010.yaml", 3.93),
        ("table1_N25_lm03_b020.yaml", 3.93),
    ],
)
def test_f1_matches_example_comment(repo, fname, f1_doc):
    res = check_bridge(repo / "examples" / fname, confirm=False)
    assert round(res.f_1, 2) == f1_doc


# Hand-worked default example (examples/default.yaml: l = 25 m, EI = 4.5e10 N m^2,
# rhoA = 18000 kg/m, l_m = 13.14 m, M = 17000 kg, N = 15):
#   sqrt(EI/rhoA) = sqrt(2.5e6) = 1581.1388; (pi/25)^2 = 0.0157914; omega_1 = 24.9683 rad/s
#   v_p = 13.14 * 24.9683 / (2 pi) = 52.2162 m/s; beta = 17000/(18000*25) = 0.037778
#   l_m/l = 0.5256 -> two masses around midspan, k = 2; alpha = (1 + 2*0.037778)^-1/2 = 0.96424
#   v_res = 0.96424 * 52.2162 = 50.349 m/s
def test_default_example_hand_numbers(repo):
    res = check_bridge(repo / "examples" / "default.yaml", confirm=False)
    assert res.omega_1 == pytest.approx(24.9683, abs=1e-4)
    assert res.v_p == pytest.approx(52.2162, abs=1e-4)
    assert res.beta == pytest.approx(0.037778, abs=1e-6)
    assert res.k == 2
    assert res.alpha == pytest.approx(0.96424, abs=1e-5)
    assert res.v_res == pytest.approx(50.349, abs=1e-3)


@pytest.mark.parametrize(
    ("l", "lm", "EI", "rhoA", "expected"),
    [
        # sqrt(EI/rhoA) * pi * l_m / (2 l^2) with sqrt(1e10/1e4) = 1000 m^2/s:
        (20.0, 6.0, 1e10, 1e4, 1000 * math.pi * 6 / 800),  # 23.5619 m/s
        (20.0, 12.0, 1e10, 1e4, 1000 * math.pi * 12 / 800),  # 47.1239 m/s
        (25.0, 13.14, 4.5e10, 1.8e4, 1581.1388300841897 * math.pi * 13.14 / 1250),
    ],
)
def test_eq23_primary_equals_eq27_bracket(l, lm, EI, rhoA, expected):
    """Eq. (23) with omega_1 of the simply supported span equals the bracket of Eq. (27)."""
    w1 = eq.omega_n(1, l, EI, rhoA)
    assert eq.v_p(lm, w1, 1) == pytest.approx(expected, rel=1e-12)
    assert eq.v_res(0.9, eq.v_p(lm, w1, 1)) == pytest.approx(0.9 * expected, rel=1e-12)


@pytest.mark.parametrize(("n", "factor"), [(1, 1), (2, 4), (3, 9), (5, 25)])
def test_omega_n_scales_with_n_squared(n, factor):
    assert eq.omega_n(n, 20.0, 1e10, 1e4) == pytest.approx(
        factor * (math.pi / 20.0) ** 2 * 1000.0, rel=1e-12
    )


@pytest.mark.parametrize(
    ("beta", "l", "lm", "expected"),
    [
        (0.10, 20.0, 6.0, (1 + 0.10 / 0.3) ** -0.5),  # 0.86603
        (0.20, 20.0, 12.0, (1 + 0.20 / 0.6) ** -0.5),  # 0.86603
        (0.15, 10.0, 10.0, 1.15**-0.5),
        (0.0, 10.0, 3.0, 1.0),
    ],
)
def test_alpha_mean(beta, l, lm, expected):
    assert eq.alpha_mean(beta, l, lm) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    ("j", "l_over_lm", "expected"),
    [
        (1, 1.5, 0.0),  # YYH1997: first resonance suppressed at l/l_m = 1.5, 2.5, ...
        (1, 2.5, 0.0),
        (2, 1.25, 0.0),  # (2i-1)/(2j) with i = 3, j = 2
        (1, 1.0, 1.0),
        (2, 1.5, 1.0),
        (1, 0.3**-1, abs(math.cos(math.pi / 0.3))),  # 0.5
        (1, 0.5, 0.0),  # |cos| is 0 here too, but it is not a cancellation (K = 1), see below
    ],
)
def test_cancellation_factor(j, l_over_lm, expected):
    assert eq.cancellation(j, 10.0 * l_over_lm, 10.0) == pytest.approx(expected, abs=1e-12)


def test_primary_cancelled_at_l_over_lm_1p5(valid_input):
    """l/l_m = 1.5: |cos(pi l/l_m)| = 0, the primary resonance is suppressed ([YYH1997])."""
    valid_input["bridge"]["span"] = 30.0
    valid_input["train"]["spacing"] = 20.0
    res = check_bridge(valid_input, confirm=False)
    h = {x.j: x for x in res.harmonics}
    assert h[1].cancelled
    assert not h[2].cancelled  # |cos(3 pi)| = 1
    assert h[3].cancelled  # |cos(4.5 pi)| = 0
    assert res.governing_harmonic != 1
    assert res.governing_harmonic == 2
    assert "primary_cancelled" in {w.code for w in res.warnings}


def test_primary_not_cancelled_at_l_over_lm_0p5(valid_input):
    """l/l_m = 0.5 is not a cancellation (REFERENCES.md): K = l_m/(2 l) = 1, amplitude pi/4."""
    valid_input["bridge"]["span"] = 10.0
    valid_input["train"]["spacing"] = 20.0
    res = check_bridge(valid_input, confirm=False)
    h1 = next(x for x in res.harmonics if x.j == 1)
    assert h1.amplitude == pytest.approx(math.pi / 4, rel=1e-9)
    assert not h1.cancelled
    assert res.governing_harmonic == 1
    assert "primary_cancelled" not in {w.code for w in res.warnings}


@pytest.mark.parametrize(
    ("fn", "args"),
    [
        (eq.omega_n, (0, 20.0, 1e10, 1e4)),
        (eq.omega_n, (1, -20.0, 1e10, 1e4)),
        (eq.omega_n, (1, 20.0, float("nan"), 1e4)),
        (eq.v_p, (6.0, 24.7, 0)),
        (eq.v_p, (0.0, 24.7, 1)),
        (eq.beta, (2e4, 1e4, float("inf"))),
        (eq.alpha, (-1, 0.1)),
        (eq.alpha, (3, -0.1)),
        (eq.alpha, (3, float("nan"))),
        (eq.alpha_mean, (0.1, 20.0, 0.0)),
    ],
)
def test_equations_reject_bad_arguments(fn, args):
    with pytest.raises(ValueError):
        fn(*args)


# REFERENCES.md "Resonance cancellation": the j-th resonance is suppressed at
# l/l_m = (2i - 1)/(2j) for i >= 2; i = 1 (l/l_m = 1/(2j), K_j = 1) is not a cancellation.
CANCELLED = [
    # (l/l_m, {j: suppressed?})
    (1.5, {1: True, 2: False, 3: True}),  # j=1: i=2; j=3: 4.5 pi -> (2i-1)/6 = 1.5, i=5
    (2.5, {1: True, 2: False, 3: True}),  # j=1: i=3; j=3: 7.5 pi, i=8
    (0.5, {1: False, 2: False, 3: True}),  # j=1: i=1 (not); j=3: (2i-1)/6 = 0.5 -> i=2
    (0.25, {1: False, 2: False, 3: False}),  # j=2: (2i-1)/4 = 0.25 -> i=1 (not)
    (0.75, {1: False, 2: True, 3: False}),  # j=2: i=2
    (1.0, {1: False, 2: False, 3: False}),  # |cos(pi j)| = 1
    (1.25, {1: False, 2: True, 3: False}),  # j=2: i=3
]


@pytest.mark.parametrize(("l_over_lm", "flags"), CANCELLED, ids=[str(c[0]) for c in CANCELLED])
def test_cancelled_flags(valid_input, l_over_lm, flags):
    valid_input["train"]["spacing"] = 12.0
    valid_input["bridge"]["span"] = 12.0 * l_over_lm
    res = check_bridge(valid_input, confirm=False)
    got = {h.j: h.cancelled for h in res.harmonics}
    assert got == flags
    assert not got[res.governing_harmonic]  # a suppressed harmonic never governs
    assert ("primary_cancelled" in {w.code for w in res.warnings}) is flags[1]

"""Closed form for any train (calc.signature).

Expected numbers come from outside the code under test:
- the DER and LIR formulas of EN 1991-2 Annex E as collected in REFERENCES.md ("Simplified train
  signature methods"), re-typed below as plain loops over complex numbers;
- the first-mode free vibration left by one force crossing an undamped simply supported span,
  from Duhamel's integral of the modal equation (m L/2) q'' + (m L/2) w0^2 q = P sin(pi v t/L),
  integrated numerically here with scipy.quad;
- [AK2016] Table 1 (N, l_m/l, k, beta, alpha from Eq. 25, three decimals) and Eq. (23);
- REFERENCES.md "Mean occupancy" / "Mass correction for any train" (alpha-bar);
- EN 1991-2 Table 6.3 (HSLM-A coach lengths D): resonance at lambda = D, v = f0 D;
- REFERENCES.md: HSLM-A9 and A10 on a 40 m span (L/D ~ 1.5) are cancelled.
"""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest
from scipy.integrate import quad

from calc import equations as eq
from calc import signature as sg
from calc.trains import HSLM_A, get, uniform

D_OF = {i: row[1] for i, row in HSLM_A.items()}
TINY = ([0.0, 2.5, 9.0], [1.5e5, 2.0e5, 1.0e5])  # a 3-axle train: x [m], P [N]


# ---- hand versions of the formulas (REFERENCES.md, re-typed) ---------------------------------


def S_hand(x, P, lam):
    return abs(sum(p * cmath.exp(2j * math.pi * xi / lam) for xi, p in zip(x, P, strict=True)))


def G_DER_hand(x, P, lam, zeta):
    best = 0.0
    for k in range(len(x)):
        X = x[k] - x[0]
        if X == 0 or zeta == 0:  # the limit of the factor
            fac = 2 * math.pi / lam
        else:
            fac = (1 - math.exp(-2 * math.pi * zeta * X / lam)) / (zeta * X)
        s = sum(P[i] * cmath.exp(2j * math.pi * x[i] / lam) for i in range(k + 1))
        best = max(best, fac * abs(s))
    return best


def A_DER_hand(r):
    return abs(math.cos(math.pi * r) / ((2 * r) ** 2 - 1))


def G_LIR_hand(x, P, lam, zeta):
    best = 0.0
    for k in range(len(x)):
        s = 0j
        for i in range(k + 1):
            d = (x[k] - x[i]) / lam
            s += P[i] * cmath.exp(2j * math.pi * d) * math.exp(-2 * math.pi * zeta * d)
        best = max(best, abs(s))
    return best


def A_LIR_hand(K, zeta):
    e = math.exp(-zeta * math.pi / K)
    return abs(K / (1 - K * K)) * math.sqrt(e * e + 1 + 2 * math.cos(math.pi / K) * e)


# ---- signature and resonance wavelengths -----------------------------------------------------


@pytest.mark.parametrize("lam", [0.7, 2.5, 3.3, 9.0, 40.0])
def test_spectrum_by_hand(lam):
    x, P = TINY
    assert sg.S_train(x, P, lam) == pytest.approx(S_hand(x, P, lam), rel=1e-12)
    # two axles: |P1 + P2 e^(i phi)| = sqrt(P1^2 + P2^2 + 2 P1 P2 cos phi)
    phi = 2 * math.pi * 2.5 / lam
    two = math.sqrt(1.5e5**2 + 2e5**2 + 2 * 1.5e5 * 2e5 * math.cos(phi))
    assert sg.S_train(x[:2], P[:2], lam) == pytest.approx(two, rel=1e-12)


def test_spectrum_vectorised():
    x, P = TINY
    lam = np.array([0.7, 2.5, 40.0])
    assert sg.S_train(x, P, lam) == pytest.approx([S_hand(x, P, v) for v in lam], rel=1e-12)


@pytest.mark.parametrize(("N", "lm"), [(15, 3.0), (25, 6.0), (5, 2.0)])
def test_uniform_train_resonates_at_lm_over_j(N, lm):
    t = uniform(N, lm, 1.0e4)
    peaks = sg.resonance_wavelengths(t.positions, t.loads, 0.3 * lm * 1.01, 1.5 * lm)
    got = [p.wavelength for p in peaks]
    assert got[:3] == pytest.approx([lm, lm / 2, lm / 3], rel=1e-6)  # ties: longest first
    for p in peaks[:3]:
        assert p.relative == pytest.approx(1.0, abs=1e-9)
        assert p.amplitude == pytest.approx(t.total_load, rel=1e-9)


@pytest.mark.parametrize("i", list(HSLM_A))
def test_hslm_a_resonates_at_coach_length(i):
    t = get(f"HSLM-A{i}")
    D = D_OF[i]
    peaks = sg.resonance_wavelengths(t.positions, t.loads, 4.0, 1.5 * D)
    assert peaks[0].wavelength == pytest.approx(D, rel=0.01)
    rel = [p.relative for p in peaks]
    assert rel == sorted(rel, reverse=True)
    assert all(4.0 < p.wavelength < 1.5 * D for p in peaks)


def test_range_end_is_not_a_peak():
    # S rises towards the total load for lambda beyond the train: no peak at lambda_max.
    t = uniform(5, 3.0, 1.0e4)
    peaks = sg.resonance_wavelengths(t.positions, t.loads, 4.0, 100.0)
    assert all(p.wavelength < 99.0 for p in peaks)


def test_resonance_speed():
    assert sg.v_j(3.0, 18.0) == pytest.approx(54.0)
    assert sg.v_j(3.0, 18.0, 2) == pytest.approx(27.0)
    assert sg.v_j(2.0, np.array([10.0, 20.0])) == pytest.approx([20.0, 40.0])
    # [AK2016] Eq. (23): v_p = l_m omega_1 / (2 pi j)
    assert sg.v_j(2.5, 3.0, 3) == pytest.approx(eq.v_p(3.0, 2 * math.pi * 2.5, 3), rel=1e-14)
    with pytest.raises(ValueError):
        sg.v_j(2.5, 3.0, 0)


# ---- mass correction -------------------------------------------------------------------------

TABLE1 = [  # [AK2016] Table 1: (N, l_m/l, k, beta, alpha from Eq. 25)
    (15, 0.3, 3, 0.10, 0.877), (15, 0.3, 3, 0.15, 0.830), (15, 0.3, 3, 0.20, 0.791),
    (15, 0.6, 2, 0.10, 0.913), (15, 0.6, 2, 0.15, 0.877), (15, 0.6, 2, 0.20, 0.845),
    (25, 0.3, 3, 0.10, 0.877), (25, 0.3, 3, 0.15, 0.830), (25, 0.3, 3, 0.20, 0.791),
]  # fmt: skip


@pytest.mark.parametrize(("N", "ratio", "k", "beta", "alpha"), TABLE1)
def test_alpha_k_reproduces_eq25_for_table1(N, ratio, k, beta, alpha):
    span, rhoA = 25.0, 12000.0
    M = beta * rhoA * span
    t = uniform(N, ratio * span, M)
    mc = sg.mass_correction(t.positions, t.loads, span, rhoA)
    assert mc.static.k == k
    assert mc.static.mass_on_span == pytest.approx(k * M, rel=1e-12)
    assert mc.alpha_k == pytest.approx(eq.alpha(k, beta), rel=1e-13)
    assert round(mc.alpha_k, 3) == alpha
    # alpha-bar: the uniform train occupies N l_m, so m_bar = M / l_m and alpha_bar = alpha_mean
    assert sg.train_length(t.positions) == pytest.approx(N * ratio * span, rel=1e-13)
    assert mc.m_bar == pytest.approx(M / (ratio * span), rel=1e-12)
    assert mc.alpha_bar == pytest.approx(eq.alpha_mean(beta, span, ratio * span), rel=1e-13)


def test_mass_correction_of_a_real_train_by_hand():
    t = get("ICE2")
    span, rhoA = 30.0, 15000.0
    mc = sg.mass_correction(t.positions, t.loads, span, rhoA)
    on = list(mc.static.on_span)
    assert mc.alpha_k == pytest.approx((1 + t.masses[on].sum() / (rhoA * span)) ** -0.5)
    L_occ = 350.52 * 56 / 55
    assert mc.alpha_bar == pytest.approx((1 + t.total_mass / L_occ / rhoA) ** -0.5, rel=1e-12)
    assert 0 < mc.alpha_k < 1 and 0 < mc.alpha_bar < 1


def test_mass_correction_inputs():
    assert sg.alpha_k(0.0, 1000.0, 10.0) == 1.0
    assert sg.alpha_bar(0.0, 1000.0) == 1.0
    assert sg.alpha_bar(3000.0, 1000.0) == pytest.approx(0.5)
    assert sg.m_bar([0.0], [1000.0], length=4.0) == 250.0
    with pytest.raises(ValueError, match="single axle"):
        sg.train_length([0.0])
    with pytest.raises(ValueError):
        sg.alpha_k(-1.0, 1000.0, 10.0)
    with pytest.raises(ValueError):
        sg.alpha_bar(1.0, 0.0)


# ---- DER / LIR -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("r", "expected"),
    [(1.0, 1 / 3), (2.0, 1 / 15), (1.5, 0.0), (2.5, 0.0), (0.5, math.pi / 4), (0.25, 0.0)],
)
def test_A_DER_values(r, expected):
    # cos(pi)/(4-1) = -1/3; cos(2 pi)/15; zeros at 1.5, 2.5; limit pi/4 at 1/2; cos(pi/4)/(-3/4)
    if r == 0.25:
        expected = math.cos(math.pi / 4) / 0.75
    assert sg.A_DER(r) == pytest.approx(expected, abs=1e-12)
    assert sg.A_DER(0.5 + 1e-5) == pytest.approx(math.pi / 4, rel=1e-4)  # continuous


@pytest.mark.parametrize("i", list(HSLM_A))
def test_suppression_on_40m(i):
    D = D_OF[i]
    flagged = sg.is_suppressed(40.0, D)
    assert flagged == (i in (9, 10))  # L/D = 1.54 and 1.48 (REFERENCES.md)
    c = sg.cancellation_DER(40.0, D)
    assert c == pytest.approx(abs(math.cos(math.pi * 40.0 / D)), rel=1e-12)
    assert sg.A_DER(40.0 / D) == pytest.approx(c / ((80.0 / D) ** 2 - 1), rel=1e-12)


def test_suppression_is_not_flagged_at_half():
    # L/lambda = 0.5: the cosine vanishes but A tends to pi/4 ([YYH1997]): no cancellation.
    assert not sg.is_suppressed(10.0, 20.0)
    assert sg.is_suppressed(30.0, 20.0)  # L/lambda = 1.5
    assert list(sg.is_suppressed(30.0, np.array([20.0, 30.0]))) == [True, False]


@pytest.mark.parametrize("lam", [2.0, 2.5, 4.4, 9.0, 30.0])
@pytest.mark.parametrize("zeta", [0.0, 0.01, 0.05])
def test_G_by_hand(lam, zeta):
    x, P = TINY
    assert sg.G_DER(x, P, lam, zeta) == pytest.approx(G_DER_hand(x, P, lam, zeta), rel=1e-12)
    assert sg.G_LIR(x, P, lam, zeta) == pytest.approx(G_LIR_hand(x, P, lam, zeta), rel=1e-12)


@pytest.mark.parametrize("v", [25.0, 42.0, 61.0, 83.0])
def test_a_max_by_hand(v):
    x, P = TINY
    L, m, f0, zeta = 12.0, 9000.0, 5.0, 0.02
    lam = v / f0
    der = 4 / (math.pi * m) * A_DER_hand(L / lam) * G_DER_hand(x, P, lam, zeta)
    lir = 2 / (m * L) * A_LIR_hand(lam / (2 * L), zeta) * G_LIR_hand(x, P, lam, zeta)
    assert sg.a_max_DER(x, P, L, m, f0, zeta, v) == pytest.approx(der, rel=1e-12)
    assert sg.a_max_LIR(x, P, L, m, f0, zeta, v) == pytest.approx(lir, rel=1e-12)


def test_a_max_vectorised_over_speeds():
    x, P = TINY
    v = np.array([25.0, 42.0, 61.0])
    vec = sg.a_max_DER(x, P, 12.0, 9000.0, 5.0, 0.02, v)
    assert vec == pytest.approx([sg.a_max_DER(x, P, 12.0, 9000.0, 5.0, 0.02, s) for s in v])
    vec = sg.a_max_LIR(x, P, 12.0, 9000.0, 5.0, 0.02, v)
    assert vec == pytest.approx([sg.a_max_LIR(x, P, 12.0, 9000.0, 5.0, 0.02, s) for s in v])


@pytest.mark.parametrize("v", [30.0, 55.0, 80.0, 120.0])
def test_one_force_matches_the_free_vibration_of_mode_1(v):
    """DER and LIR for one undamped force = w0^2 x free-vibration amplitude after it leaves."""
    L, m, f0, P = 20.0, 12000.0, 4.0, 2.0e5
    w, Om, T, Mm = 2 * math.pi * f0, math.pi * v / L, L / v, m * L / 2
    q = quad(lambda t: P * math.sin(Om * t) * math.sin(w * (T - t)), 0, T)[0] / (Mm * w)
    qd = quad(lambda t: P * math.sin(Om * t) * math.cos(w * (T - t)), 0, T)[0] / Mm
    a_free = w * w * math.hypot(q, qd / w)
    assert sg.a_max_DER([0.0], [P], L, m, f0, 0.0, v) == pytest.approx(a_free, rel=1e-9)
    assert sg.a_max_LIR([0.0], [P], L, m, f0, 0.0, v) == pytest.approx(a_free, rel=1e-9)


@pytest.mark.parametrize("i", list(HSLM_A))
def test_der_and_lir_peak_at_f0_D_for_hslm_a(i):
    t = get(f"HSLM-A{i}")
    D, f0, L, m, zeta = D_OF[i], 3.0, 20.0, 15000.0, 0.01
    v = np.linspace(0.7, 1.3, 1201) * f0 * D
    der = sg.a_max_DER(t.positions, t.loads, L, m, f0, zeta, v)
    lir = sg.a_max_LIR(t.positions, t.loads, L, m, f0, zeta, v)
    assert v[der.argmax()] == pytest.approx(f0 * D, rel=0.01)
    assert v[lir.argmax()] == pytest.approx(f0 * D, rel=0.01)
    assert der.max() == pytest.approx(lir.max(), rel=0.1)  # two methods, one physics


def test_A_LIR_limits():
    assert sg.A_LIR(1.0, 0.0) == pytest.approx(math.pi / 2)
    assert sg.A_LIR(1.0 + 1e-5, 0.0) == pytest.approx(math.pi / 2, rel=1e-4)
    assert math.isinf(sg.A_LIR(1.0, 0.02))
    assert sg.A_LIR(0.4, 0.02) == pytest.approx(A_LIR_hand(0.4, 0.02), rel=1e-12)


def test_bad_inputs():
    x, P = TINY
    for call in [
        lambda: sg.S_train(x, P[:2], 3.0),
        lambda: sg.S_train([], [], 3.0),
        lambda: sg.S_train(x, P, 0.0),
        lambda: sg.S_train([0.0, 2.0, 1.0], P, 3.0),
        lambda: sg.G_DER(x, P, 3.0, -0.1),
        lambda: sg.a_max_DER(x, P, 12.0, 9000.0, 5.0, 0.02, [-1.0]),
        lambda: sg.a_max_LIR(x, P, 0.0, 9000.0, 5.0, 0.02, 40.0),
        lambda: sg.resonance_wavelengths(x, P, 5.0, 4.0),
        lambda: sg.A_DER(-1.0),
    ]:
        with pytest.raises(ValueError):
            call()

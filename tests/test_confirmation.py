"""check_bridge(confirm=True): the numerical confirmation of Eq. (26).

Expected values: the paper's Table 1 (alpha from the spectra, within +/-0.010), the closed form
written out here, and physics (the DAF at the true resonance is the largest of the three speeds;
a single mass has no train resonance at all)."""

import math

import pytest

from calc import check_bridge


@pytest.fixture(scope="module")
def t1():
    # Paper Table 1: N = 15, l_m = 0.3 l, beta = 0.20 -> alpha from the spectra 0.785
    return check_bridge("examples/table1_N15_lm03_b020.yaml")


def test_alpha_true_against_table1(t1):
    c = t1.confirmation
    assert abs(c.alpha_true - 0.785) <= 0.010
    assert c.peak_inside


def test_confirmation_is_consistent_with_the_closed_form(t1):
    c = t1.confirmation
    span, EI, rhoA, lm = 20.0, 1e10, 1e4, 6.0
    vp = lm * (math.pi / span) ** 2 * math.sqrt(EI / rhoA) / (2 * math.pi)
    assert c.v_true / vp == pytest.approx(c.alpha_true, rel=1e-12)
    alpha = (1 + 3 * 0.2) ** -0.5
    assert c.err_eq26_pct == pytest.approx(100 * (alpha - c.alpha_true) / c.alpha_true)
    abar = (1 + 0.2 * span / lm) ** -0.5
    assert c.err_mean_pct == pytest.approx(100 * (abar - c.alpha_true) / c.alpha_true)
    assert c.v_true_kmh == pytest.approx(3.6 * c.v_true)
    # the true resonance has the largest DAF of the three speeds shown (paper Fig. 4)
    assert c.daf_true >= c.daf_at_v_res >= c.daf_at_v_p
    assert [h.speed for h in c.histories] == pytest.approx([c.v_true, alpha * vp, vp])
    assert c.histories[0].daf == pytest.approx(c.daf_true, rel=1e-3)


def test_spectra_cover_the_plot_range(t1):
    c = t1.confirmation
    s = c.spectrum
    assert len(s.speeds) == len(s.daf_force) == len(s.daf_mass) == c.settings.n_speeds
    vp = t1.v_p
    assert s.speeds[0] == pytest.approx(0.3 * vp) and s.speeds[-1] == pytest.approx(1.2 * vp)
    # moving forces peak near v_p, moving masses below it (the inertia lowers the frequency)
    i_f = max(range(len(s.speeds)), key=lambda i: s.daf_force[i])
    i_m = max(range(len(s.speeds)), key=lambda i: s.daf_mass[i])
    assert 0.97 < s.speeds[i_f] / vp < 1.03
    assert s.speeds[i_m] < s.speeds[i_f]


def test_convergence_indicator(t1):
    cv = t1.confirmation.convergence
    assert cv.converged
    for v in (cv.daf_change_dt_pct, cv.alpha_change_dt_pct, cv.daf_change_modes_pct,
              cv.alpha_change_modes_pct):
        assert 0 <= v < 0.5


def test_single_mass_has_no_primary_peak():
    # One mass: no periodic excitation, so no train resonance. Searched around v_p = l_m f_1
    # with l_m = 10 m, the speed parameter a = pi v/(omega_1 l) runs over 0.19-0.26, where the
    # DAF of one moving load rises monotonically (Fryba): the maximum sits at the range end.
    res = check_bridge({
        "bridge": {"span": 20.0, "EI": 1e10, "mass_per_length": 1e4},
        "train": {"n_axles": 1, "spacing": 10.0, "axle_mass": 2e4},
    })
    assert res.confirmation.peak_inside is False
    codes = {w.code for w in res.warnings}
    assert {"no_primary_peak", "single_mass"} <= codes


def test_train_has_no_single_mass_warning(t1):
    assert not {"no_primary_peak", "single_mass"} & {w.code for w in t1.warnings}

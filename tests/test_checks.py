"""Design checks (EN 1991-2 §6.4 practice): damping tables, speed range, cancellation,
acceleration and wheel contact. Expected numbers come from EN 1991-2 Table 6.6 and Eq. (6.13)
(written out here), from hand arithmetic, or from physics that the check must reproduce."""

import math

import pytest

from calc import InputError, check_bridge
from calc.en1991 import delta_zeta, modes_for_acceleration, zeta_table_6_6

# EN 1991-2 Table 6.6 lower-bound damping [%], evaluated by hand from the table's rows:
# steel/composite 0.5 + 0.125(20-L); prestressed 1.0 + 0.07(20-L); RC 1.5 + 0.07(20-L); L < 20 m.
TABLE_6_6 = [
    ("steel_composite", 5.0, 2.375),
    ("steel_composite", 10.0, 1.75),
    ("steel_composite", 20.0, 0.5),
    ("steel_composite", 40.0, 0.5),
    ("prestressed_concrete", 10.0, 1.7),
    ("prestressed_concrete", 15.0, 1.35),
    ("prestressed_concrete", 25.0, 1.0),
    ("reinforced_concrete", 10.0, 2.2),
    ("reinforced_concrete", 18.0, 1.64),
    ("reinforced_concrete", 30.0, 1.5),
]


@pytest.mark.parametrize("deck, L, pct", TABLE_6_6)
def test_table_6_6(deck, L, pct):
    assert 100 * zeta_table_6_6(deck, L) == pytest.approx(pct, abs=1e-12)


# EN 1991-2 Eq. (6.13), evaluated by hand: numerator 0.0187L - 0.00064L^2 over
# 1 - 0.0441L - 0.0044L^2 + 0.000255L^3, in %. L = 10: 0.123/0.374; L = 20: 0.118/0.398;
# L = 5: 0.0775/0.701375; L = 25: 0.0675/1.131875; L >= 30: 0.
DELTA_ZETA = [(5.0, 0.0775 / 0.701375), (10.0, 0.123 / 0.374), (20.0, 0.118 / 0.398),
              (25.0, 0.0675 / 1.131875), (30.0, 0.0), (45.0, 0.0)]


@pytest.mark.parametrize("L, pct", DELTA_ZETA)
def test_delta_zeta(L, pct):
    assert 100 * delta_zeta(L) == pytest.approx(pct, rel=1e-9, abs=1e-12)


def base(**over):
    d = {
        "bridge": {"span": 20.0, "EI": 1e10, "mass_per_length": 1e4},
        "train": {"n_axles": 15, "spacing": 6.0, "axle_mass": 1e4},
        "line": {"max_speed": 30.0, "min_speed": 10.0},
        "analysis": {"confirm": True},
    }
    for sec, vals in over.items():
        d.setdefault(sec, {}).update(vals)
    return d


def v_p1(span, EI, rhoA, spacing):
    w1 = (math.pi / span) ** 2 * math.sqrt(EI / rhoA)
    return spacing * w1 / (2 * math.pi)


def test_en1991_damping_goes_to_force_runs_only():
    res = check_bridge(
        base(bridge={"damping_ratio": "en1991-2", "deck_type": "prestressed_concrete",
                     "span": 15.0}),
        confirm=False,
    )
    assert res.damping.zeta_mass == pytest.approx(0.0135)
    dz = (0.0187 * 15 - 0.00064 * 225) / (1 - 0.0441 * 15 - 0.0044 * 225 + 0.000255 * 3375)
    assert res.damping.zeta_force == pytest.approx(0.0135 + dz / 100)
    assert "moving-force" in res.damping.source


def test_en1991_damping_needs_deck_type():
    with pytest.raises(InputError, match="deck_type"):
        check_bridge(base(bridge={"damping_ratio": "en1991-2"}), confirm=False)


@pytest.mark.parametrize("f1, n", [(4.0, 3), (1.0, 6), (0.5, 8), (25.0, 3), (2.0, 4)])
def test_modes_for_acceleration(f1, n):
    # modes n^2 f1 must reach max(30 Hz, 1.5 f1), and at least three modes
    assert modes_for_acceleration(f1) == n
    assert n**2 * f1 >= max(30.0, 1.5 * f1) - 1e-9


def range_check(res):
    return next(c for c in res.checks if c.name == "Resonance in speed range")


@pytest.mark.parametrize("factor, inside", [(1.01, True), (0.99, False)])
def test_speed_range_upper_edge(factor, inside):
    # The closed form's v_res,1 placed just inside / just outside the top of the checked range
    # (1.2 x max_speed). Without the sweep, check 1 uses Eq. (26).
    vp = v_p1(20.0, 1e10, 1e4, 6.0)
    alpha = (1 + 3 * 0.05) ** -0.5
    vres = alpha * vp
    res = check_bridge(
        base(line={"max_speed": factor * vres / 1.2, "min_speed": 0.6 * vres}),  # above v_res,2
        confirm=False,
    )
    assert res.speed_range[1] == pytest.approx(factor * vres)
    assert range_check(res).passed is (not inside)


def test_speed_range_lower_edge():
    vp = v_p1(20.0, 1e10, 1e4, 6.0)
    vres = (1 + 3 * 0.05) ** -0.5 * vp
    # range starts just above v_res,1 and ends well above: only higher speeds are checked
    res = check_bridge(
        base(line={"min_speed": 1.01 * vres, "max_speed": 2 * vres}), confirm=False
    )
    assert res.speed_range[0] == pytest.approx(1.01 * vres)
    assert range_check(res).passed is True


def test_empty_speed_range_is_an_input_error():
    with pytest.raises(InputError, match="line: the checked speed range is empty"):
        check_bridge(base(line={"max_speed": 30.0, "min_speed": 36.0}), confirm=False)


def test_no_max_speed_no_range_checks():
    d = base()
    del d["line"]
    res = check_bridge(d, confirm=False)
    assert res.checks == [] and res.passed is None
    assert any(w.code == "no_speed_range" for w in res.warnings)


def test_cancelled_primary_governing_is_second_harmonic():
    # l/l_m = 1.5: the first resonance is cancelled (Yang, Yau & Hsu 1997), the second governs.
    span, spacing = 20.0, 20.0 / 1.5
    vp = v_p1(span, 1e10, 1e4, spacing)
    res = check_bridge(
        base(train={"spacing": spacing, "axle_mass": 0.05 * 1e4 * span},
             line={"min_speed": 0.3 * vp, "max_speed": 1.15 * vp / 1.2})
    )
    h1 = next(h for h in res.harmonics if h.j == 1)
    assert h1.cancelled and res.governing_harmonic == 2
    gov = next(c for c in res.checks if c.name == "Governing resonance")
    assert gov.governing_harmonic == 2
    assert "cancelled" in gov.note
    # the governing sweep peak lies near v_p,2 = v_p,1 / 2 (within the mass shift, < 5 %)
    assert 0.45 * vp < gov.value < 0.51 * vp


def contact(res):
    return next(c for c in res.checks if c.name == "Wheel contact")


def test_separation_light_deck_heavy_fast_train():
    # beta = 0.3, N = 25 at resonance: the midspan acceleration far exceeds g, so the contact
    # force P = M (g + w'') goes negative and the permanent-contact assumption breaks.
    vp = v_p1(20.0, 1e10, 1e4, 6.0)
    res = check_bridge(
        base(train={"n_axles": 25, "axle_mass": 0.3 * 1e4 * 20},
             line={"min_speed": 0.6 * vp, "max_speed": 1.1 * vp / 1.2})
    )
    c = contact(res)
    assert not c.passed and c.value < 0
    assert "negative from" in c.note
    assert res.passed is False
    acc = next(x for x in res.checks if x.name == "Peak deck acceleration")
    assert acc.value > 9.80665  # separation needs a deck acceleration above g


def test_no_separation_heavy_deck_light_train():
    vp = v_p1(20.0, 1e10, 1e4, 6.0)
    res = check_bridge(
        base(train={"axle_mass": 0.02 * 1e4 * 20},
             line={"min_speed": 0.6 * vp, "max_speed": 1.1 * vp / 1.2})
    )
    c = contact(res)
    assert c.passed and 0 < c.value <= 0.02 * 1e4 * 20 * 9.80665
    assert c.utilisation == pytest.approx(1 - c.value / (0.02 * 1e4 * 20 * 9.80665))


def accel(res):
    return next(c for c in res.checks if c.name == "Peak deck acceleration")


@pytest.mark.parametrize("track, limit", [("ballasted", 3.5), ("direct_fastened", 5.0)])
def test_acceleration_limit_by_track(track, limit):
    vp = v_p1(20.0, 1e10, 1e4, 6.0)
    res = check_bridge(base(bridge={"track": track},
                            line={"min_speed": 0.5 * vp, "max_speed": 0.6 * vp}))
    assert accel(res).limit == limit


def test_acceleration_pass_far_below_resonance():
    # Speeds below a third of the first resonance of a light train on a heavy deck: quasi-static,
    # accelerations are a small fraction of 3.5 m/s^2.
    vp = v_p1(20.0, 1e10, 1e4, 6.0)
    res = check_bridge(
        base(train={"axle_mass": 0.02 * 1e4 * 20},
             line={"min_speed": 0.15 * vp, "max_speed": 0.3 * vp / 1.2})
    )
    a = accel(res)
    assert a.passed and a.value < 0.5 * 3.5 and res.passed is True


def test_acceleration_fail_at_resonance_and_override():
    vp = v_p1(20.0, 1e10, 1e4, 6.0)
    over = dict(line={"min_speed": 0.6 * vp, "max_speed": 1.1 * vp / 1.2},
                train={"axle_mass": 0.1 * 1e4 * 20})
    res = check_bridge(base(**over))
    a = accel(res)
    # resonance of beta = 0.1 undamped: the static midspan acceleration scale
    # DAF * beta * g * pi^4/48 (w'' ~ omega_1^2 w) already exceeds 3.5 m/s^2
    assert a.value > 3.5 and not a.passed and res.passed is False
    assert a.utilisation == pytest.approx(a.value / 3.5)
    res2 = check_bridge(base(**over, bridge={"acceleration_limit": f"{a.value * 1.5} m/s^2"}))
    assert accel(res2).passed and accel(res2).limit == pytest.approx(a.value * 1.5)


def test_suspension_soft_warning_and_applicability():
    d = base(train={"axle_mass": 0.2 * 1e4 * 20})
    w1 = (math.pi / 20.0) ** 2 * math.sqrt(1e10 / 1e4)
    d["train"]["suspension_stiffness"] = (1.0 * w1) ** 2 * 0.2 * 1e4 * 20  # Omega = 1
    res = check_bridge(d, confirm=False)
    assert res.suspension_omega == pytest.approx(1.0)
    assert any(w.code == "suspension_soft" for w in res.warnings)
    app = next(c for c in res.checks if c.name == "Applicability of Eq. (26)")
    assert not app.passed and "suspension_soft" in app.note


def test_stiff_suspension_oscillator_matches_moving_mass():
    # Omega = 10: the sprung axles follow the deck, so the oscillator train's primary resonance
    # must coincide with the moving-mass one (paper Fig. 7: agreement improves with Omega).
    d = base(train={"axle_mass": 0.15 * 1e4 * 20})
    w1 = (math.pi / 20.0) ** 2 * math.sqrt(1e10 / 1e4)
    d["train"]["suspension_stiffness"] = (10.0 * w1) ** 2 * 0.15 * 1e4 * 20
    res = check_bridge(d)
    osc = res.confirmation.oscillator
    assert osc.omega_ratio == pytest.approx(10.0)
    assert abs(osc.speed_diff_pct) < 0.5 and abs(osc.daf_diff_pct) < 1.0
    assert not any(w.code == "suspension_soft" for w in res.warnings)


def test_cli_fail_on_check_exit_status(tmp_path):
    import yaml

    from calc.cli import main

    vp = v_p1(20.0, 1e10, 1e4, 6.0)
    d = base(train={"axle_mass": 0.1 * 1e4 * 20},
             line={"min_speed": 0.6 * vp, "max_speed": 1.1 * vp / 1.2})
    p = tmp_path / "resonant.yaml"
    p.write_text(yaml.safe_dump(d))
    assert main([str(p)]) == 0  # a failed check alone does not change the exit status
    assert main([str(p), "--fail-on-check"]) == 1
    d["bridge"]["acceleration_limit"] = 1e3  # nothing fails now
    p.write_text(yaml.safe_dump(d))
    assert main([str(p), "--fail-on-check"]) == 0

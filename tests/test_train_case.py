"""The case stage for any train: solver arguments, masses on the span, the work estimate and its
refusal. Expected values are counted by hand from the axle positions (EN 1991-2 Fig. 6.12 layout
for HSLM-A1: power car axles at 0, 3, 14, 17 m)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from calc.case import MAX_WORK, SolverArgs, build_case, solver_args, uniform_train
from calc.inputs import InputError, validate_input
from calc.trains import from_axles, hslm_a

BRIDGE = {"span": 20.0, "EI": 1e10, "mass_per_length": 1e4}


def test_solver_gets_axle_positions_and_masses_of_a_general_train():
    inp = validate_input({"bridge": BRIDGE, "train": {"name": "HSLM-A1"}})
    args = solver_args(inp)
    tr = hslm_a(1)
    kw = args.kwargs()
    assert set(kw) == {"EI", "rhoA", "span", "axle_positions", "axle_masses"}
    np.testing.assert_array_equal(kw["axle_positions"], tr.positions)
    np.testing.assert_allclose(kw["axle_masses"], 170e3 / 9.80665, rtol=1e-15)
    assert not args.uniform and args.n_axles == 50


def test_paper_form_keeps_the_papers_solver_keywords():
    inp = validate_input(
        {"bridge": BRIDGE, "train": {"n_axles": 15, "spacing": 6.0, "axle_mass": 1e4}}
    )
    assert solver_args(inp).kwargs() == dict(
        EI=1e10, rhoA=1e4, span=20.0, n_axles=15, spacing=6.0, axle_mass=1e4
    )


def test_masses_on_span_counted_from_positions():
    # HSLM-A1 on 20 m: the power car (0, 3, 14, 17 m) and the end coach's bogie (20.525 m) fit
    # within 20 m: 0..17 is 4 axles; 3..20.525+2 = 22.525: 3, 14, 17, 20.525, 22.525 = 5 axles.
    args = solver_args(validate_input({"bridge": BRIDGE, "train": {"name": "HSLM-A1"}}))
    x = hslm_a(1).positions
    brute = max(int(np.sum((x >= xi) & (x <= xi + 20.0))) for xi in x)
    assert args.masses_on_span == brute == 5
    assert args.train_length == pytest.approx(37.525 + 20 * 18.0)


def test_uniform_detection():
    assert uniform_train(from_axles([0, 5, 10], masses=[1e4] * 3)) == (3, 5.0, 1e4)
    assert uniform_train(from_axles([0, 5, 11], masses=[1e4] * 3)) is None
    assert uniform_train(from_axles([0, 5, 10], masses=[1e4, 1e4, 2e4])) is None
    assert uniform_train(from_axles([0], masses=[1e4])) is None


def test_peak_width_is_the_papers_for_the_uniform_train():
    u = SolverArgs(EI=1.0, rhoA=1.0, span=20.0, n_axles=15, spacing=6.0, axle_mass=1.0)
    x = tuple(6.0 * i for i in range(15))
    g = SolverArgs(EI=1.0, rhoA=1.0, span=20.0, n_axles=15, spacing=6.0, axle_mass=1.0,
                   positions=x, masses=(1.0,) * 15)
    assert u.peak_width() == 1 / (15 + 20 / 6)
    assert g.peak_width() == pytest.approx(u.peak_width(), rel=1e-14)


def test_hslm_workload_is_estimated_and_under_the_cap():
    case = build_case(
        {"bridge": {**BRIDGE, "damping_ratio": 0.01}, "train": {"name": "HSLM-A1"},
         "line": {"max_speed": "350 km/h"}, "analysis": {"confirm": True}}
    )
    est = case.estimate
    assert est is not None and 0 < est.work < MAX_WORK
    assert set(est.by_stage) == {"confirmation", "range sweep"}
    # the history of one passage keeps 2 N rows of contact force / body displacement
    assert est.history_bytes > 8 * 2 * 50


def test_refusal_names_the_trains_axles():
    bridge = {"span": 1000.0, "EI": 1e14, "mass_per_length": 1e4}  # f_1 ~ 0.16 Hz: many modes
    d = {"bridge": bridge, "train": {"name": "HSLM-A1"}, "line": {"max_speed": "350 km/h"},
         "analysis": {"confirm": True, "n_modes": 50}}
    with pytest.raises(InputError) as ei:
        build_case(d)
    msg = str(ei.value)
    assert "\n" not in msg and "the train's axles (= 50)" in msg and "cap" in msg
    assert math.isfinite(float(msg.split("about ")[1].split(" min")[0]))

"""The EN 1991-2 stage runs its trains x models side by side (calc.dynamic._run_jobs): the
results must be the very numbers of the one-job-at-a-time scheme, in the same order.

The reference is the former scheme itself (run_dynamic(parallel=False): each train x model in
turn, each sweep on the solver's threads) and run_train called alone; the comparison is exact
(every float of the DynamicResult but the wall time), since the solver cuts its batches the same
way for any thread count.
"""

from __future__ import annotations

import json

import pytest

from calc import check_bridge
from calc import dynamic as dyn
from calc.case import build_case
from calc.closed_form import closed_form
from calc.static import static_max_axles

EI_40 = 3.09e10 * 8.59


def _input(models=("force", "mass")):
    # the 40 m public bridge (SincBridgeDynamics.jl README) under three HSLM-A trains over a
    # range that holds their first resonances, 2 km/h grid: small enough for a unit test
    return {
        "bridge": {"span": 40.0, "EI": EI_40, "mass_per_length": 34610.0, "damping_ratio": 0.01},
        "train": {"n_axles": 10, "spacing": 18.0, "axle_mass": 17000.0},
        "trains": ["HSLM-A1", "HSLM-A4", "HSLM-A7"],
        "line": {"max_speed": "200 km/h", "min_speed": "160 km/h"},
        "analysis": {"models": list(models), "confirm": False, "speed_step": "2 km/h"},
    }


def _numbers(result) -> str:
    d = result.model_dump()
    d.pop("wall_time")
    return json.dumps(d, sort_keys=True)  # NaN (contact_min of forces) compares equal as text


@pytest.fixture(scope="module")
def both():
    case = build_case(_input(), workers=2)
    cf = closed_form(case)
    serial = dyn.run_dynamic(case, cf, parallel=False).result
    side = dyn.run_dynamic(case, cf, parallel=True).result
    return case, serial, side


def test_side_by_side_equals_one_at_a_time(both):
    _, serial, side = both
    assert _numbers(side) == _numbers(serial)


def test_runs_keep_input_order_and_are_refined(both):
    _, _, side = both
    assert [t.name for t in side.trains] == ["HSLM-A1", "HSLM-A4", "HSLM-A7"]
    for t in side.trains:
        assert [r.model for r in t.runs] == ["force", "mass"]
        assert all(r.train == t.name for r in t.runs)
        # the refinement ran: more speeds than the grid, some off the 2 km/h grid
        assert len(t.runs[1].speeds) > len(side.envelope_speeds)
        assert set(t.runs[1].speeds) - set(side.envelope_speeds)


def test_each_run_equals_run_train_alone(both):
    case, _, side = both
    b = case.input.bridge
    trains = dyn.expand_trains(case.input)
    lo, hi = case.speed_range
    grid = dyn.speed_grid(lo, hi, case.input.analysis.speed_step)
    tr = trains[1]
    y_stat = static_max_axles(tr.positions, tr.loads, b.span).deflection_EI / b.EI
    alone, _ = dyn.run_train(case, tr, "mass", grid, y_stat, case.input.analysis.speed_step)
    got = side.trains[1].runs[1]
    assert got.model_dump() == alone.model_dump()


def test_thread_count_does_not_change_the_check():
    one = check_bridge(_input(models=("mass",)), workers=1).dynamic
    two = check_bridge(_input(models=("mass",)), workers=2).dynamic
    assert _numbers(one) == _numbers(two)


def test_progress_runs_from_zero_to_one():
    seen = []
    check_bridge(_input(models=("force",)), workers=2, progress=lambda f, m: seen.append((f, m)))
    fr = [f for f, m in seen if m.startswith("EN 1991-2 dynamic check")]
    assert fr[0] == 0.0 and fr[-1] == 1.0
    assert fr == sorted(fr)


def test_a_refused_run_stops_the_stage(monkeypatch):
    real = dyn.run_train

    def refuse(case, train, model, *a, **k):
        if train.name == "HSLM-A4":
            raise ValueError("speed=44 m/s would need about 6e6 time steps")
        return real(case, train, model, *a, **k)

    monkeypatch.setattr(dyn, "run_train", refuse)
    case = build_case(_input(models=("force",)), workers=2)
    with pytest.raises(ValueError, match="time steps"):
        dyn.run_dynamic(case, closed_form(case))
    with pytest.raises(ValueError, match="dynamic check cannot run"):
        check_bridge(_input(models=("force",)), workers=2)

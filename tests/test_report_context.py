"""The note's context is typed and its assumptions follow the input (HTML only, no PDF)."""

from __future__ import annotations

import pytest

pytest.importorskip("jinja2")

from calc import check_bridge  # noqa: E402
from calc.report import render_html  # noqa: E402
from calc.report.context import build_context  # noqa: E402


def base(**over):
    d = {
        "bridge": {"span": 20.0, "EI": 1e10, "mass_per_length": 1e4},
        "train": {"n_axles": 15, "spacing": 6.0, "axle_mass": 1e4},
        "line": {"max_speed": 30.0, "min_speed": 10.0},
        "analysis": {"confirm": False},
    }
    for sec, vals in over.items():
        d.setdefault(sec, {}).update(vals)
    return d


def test_sprung_axles_never_printed_as_no_suspension():
    res = check_bridge(base(train={"suspension_stiffness": 2e6}), confirm=False)
    html = render_html(res)
    assert "no suspension" not in html and "without suspension" not in html
    assert "sprung axles" in " ".join(build_context(res)["assumptions"])
    plain = render_html(check_bridge(base(), confirm=False))
    assert "without suspension" in plain


def test_note_has_no_todo():
    assert "TODO" not in render_html(check_bridge(base(), confirm=False))


def test_summary_says_when_the_headline_speed_is_outside_the_range():
    # v_res,1 = 21.97 m/s; a range of 25-36 m/s leaves it outside
    out = check_bridge(base(line={"min_speed": 25.0, "max_speed": 30.0}), confirm=False)
    assert build_context(out)["key"]["v_res_in_range"] is False
    assert "outside the checked speed range" in render_html(out)
    inside = check_bridge(base(), confirm=False)
    assert build_context(inside)["key"]["v_res_in_range"] is True
    assert "outside the checked speed range" not in render_html(inside)


def test_context_fails_on_a_missing_field():
    res = check_bridge(base(), confirm=False)

    class Renamed:  # a result whose field was renamed: the note must fail, not print "–"
        def __getattr__(self, name):
            if name == "suspension_omega":
                raise AttributeError(name)
            return getattr(res, name)

    with pytest.raises(AttributeError):
        build_context(Renamed())  # type: ignore[arg-type]


def test_summary_sentence_keeps_its_spaces():
    # Jinja's trim_blocks eats the newline after a block tag: text must not run together there.
    from calc import check_bridge
    from calc.report.render import render_html

    html = render_html(check_bridge("examples/default.yaml", confirm=False))
    assert "km/h (moving forces" in html and "km/h(" not in html

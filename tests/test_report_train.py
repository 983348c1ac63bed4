"""The train sections of the note: the train (axle diagram, axle table or summary, source), its
resonance wavelengths and both mass corrections beside the sweep."""

from __future__ import annotations

import math
import re

import pytest

from calc import check_bridge
from calc.report import render_html
from calc.report.figures_train import axle_diagram_svg, train_spectrum_svg

BRIDGE = {
    "span": 40.0,
    "EI": 20000.0 * (2 * 3.0 * 40.0**2 / math.pi) ** 2,
    "mass_per_length": 20000.0,
    "damping_ratio": 0.01,
}


def _html(train, **kw):
    res = check_bridge(
        {"bridge": BRIDGE, "train": train, "line": {"max_speed": "250 km/h"},
         "analysis": {"confirm": False}, **kw}
    )
    return res, render_html(res)


def _text(html: str) -> str:
    return re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", html))


def test_library_train_section():
    res, html = _html({"name": "HSLM-A1"})
    text = _text(html)
    assert "3.1 The train" in text and "HSLM-A1" in text
    assert "EN 1991-2:2003, §6.4.6.1.1, Fig. 6.12 and Table 6.3" in text
    assert "Axle diagram of HSLM-A1: 50 axles" in text
    assert "Summary of the train (more than 30 axles)" in text  # 50 axles: summary, no table
    assert "Resonance wavelengths of the train" in text
    lam = f"{res.wavelength_1:.3f}"
    assert f"λ 1 = {lam} m" in text
    assert "never the verdict" in text
    assert html.count("data:image/svg+xml") >= 3  # k figure, axle diagram, spectrum


def test_short_axle_list_gets_a_table_of_axles():
    axles = [{"position": x, "load": "160 kN"} for x in (0.0, 2.5, 15.0, 17.5, 30.0)]
    _, html = _html({"name": "five axles", "axles": axles})
    text = _text(html)
    assert "position behind the leading axle [m]" in text
    assert "4 17.500 160 16.32" in text  # 160 kN / 9.80665 m/s^2 = 16.32 t
    assert "Summary of the train" not in text


def test_hslm_b_says_fig_6_14_is_not_available():
    _, html = _html({"hslm_b": {"n": 12, "d": 3.0}})
    assert "curves of Fig. 6.14 are not available" in _text(html)


def test_mass_corrections_beside_the_sweep_for_a_general_train():
    res = check_bridge(
        {"bridge": BRIDGE, "train": {"name": "HSLM-A1"}, "analysis": {"confirm": True}}
    )
    text = _text(render_html(res))
    assert "α_k, mass on the span (Eq. (25) generalised)" in text
    assert "mean train mass ᾱ" in text
    c = res.confirmation
    assert f"{c.err_eq26_pct:+.2f}".replace("-", "−") in text or f"{c.err_eq26_pct:+.2f}" in text


def test_paper_form_note_keeps_its_input_rows():
    _, html = _html({"n_axles": 15, "spacing": 12.0, "axle_mass": 17000.0})
    text = _text(html)
    assert "Number of moving masses" in text and "train.spacing" in text
    assert "15 equal masses at equal spacing" in text


@pytest.mark.parametrize("fn", ["axle", "spectrum"])
def test_train_figures_are_deterministic_svg(fn):
    def make():
        if fn == "axle":
            return axle_diagram_svg([0.0, 3.0, 14.0], [170e3, 170e3, 150e3], "t")
        return train_spectrum_svg([10.0, 20.0, 30.0], [0.2, 0.9, 0.3], [0.1, 0.2, 0.3],
                                  [(20.0, "20 m")])
    a, b = make(), make()
    assert a == b and a.lstrip().startswith("<?xml") and "<svg" in a

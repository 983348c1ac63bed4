"""Tests of the note's figure and formula drawing: compact glyph paths, figures drawn once.

The outline of a compacted path is checked against the original by evaluating both curves
independently here (quadratic Bezier points from the SVG 1.1 definition), not by the code
under test.
"""

from __future__ import annotations

import re

import pytest

from calc.report import maths, plots
from calc.report.maths import compact_path, typeset

_TOKEN = re.compile(r"[A-Za-z]|[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)")


def _outline(d: str, samples: int = 4) -> list[tuple[float, float]]:
    """Points along a path of absolute M, L, Q, T, Z commands (SVG 1.1, section 8.3)."""
    toks = _TOKEN.findall(d)
    pts: list[tuple[float, float]] = []
    i = 0
    cur = start = (0.0, 0.0)
    ctrl = None
    cmd = None
    while i < len(toks):
        if toks[i].isalpha():
            cmd = toks[i]
            i += 1
        if cmd == "Z":
            pts.append(start)
            cur, ctrl = start, None
            continue
        nums = [float(x) for x in toks[i : i + {"M": 2, "L": 2, "T": 2, "Q": 4}[cmd]]]
        i += len(nums)
        if cmd in "ML":
            cur = (nums[0], nums[1])
            if cmd == "M":
                start = cur
            ctrl = None
            pts.append(cur)
            continue
        if cmd == "Q":
            c, end = (nums[0], nums[1]), (nums[2], nums[3])
        else:  # T: control point reflected about the current point (or the current point)
            c = cur if ctrl is None else (2 * cur[0] - ctrl[0], 2 * cur[1] - ctrl[1])
            end = (nums[0], nums[1])
        for k in range(1, samples + 1):
            s = k / samples
            pts.append(
                tuple(
                    (1 - s) ** 2 * cur[j] + 2 * (1 - s) * s * c[j] + s**2 * end[j] for j in (0, 1)
                )
            )
        cur, ctrl = end, c
    return pts


def _drop_repeats(pts):
    out = []
    for p in pts:
        if not out or max(abs(p[0] - out[-1][0]), abs(p[1] - out[-1][1])) > 1e-12:
            out.append(p)
    return out


def test_compact_path_keeps_the_outline():
    d = (
        "M 0 0 L 0 0 Q 1 2 2 2 Q 3 2 4 0 Q 5 -2 6 -2 L 6 -2 L 8 0 "
        "Q 9 1 10 0 Q 11 -1.0015 12 0 Z M 20 0 L 21 0 Z "
    )
    c = compact_path(d)
    assert c.count("T") == 3 and "L0 0" not in c and "L6 -2" not in c
    a, b = _drop_repeats(_outline(d)), _drop_repeats(_outline(c))
    assert len(a) == len(b)
    assert max(max(abs(p[0] - q[0]), abs(p[1] - q[1])) for p, q in zip(a, b, strict=True)) <= 2e-3


def test_compact_path_keeps_a_control_point_that_is_no_reflection():
    d = "M 0 0 Q 1 1 2 0 Q 3 2 4 0 Z"
    assert compact_path(d) == "M0 0Q1 1 2 0Q3 2 4 0Z"


@pytest.mark.parametrize("d", ["M 0 0 C 1 1 2 2 3 3 Z", "M 0 0 l 1 1 z", "M 0 0 Q 1 1"])
def test_compact_path_leaves_other_paths_alone(d):
    assert compact_path(d) == d


def test_typeset_formula_outline_unchanged_by_compaction():
    """Every glyph of a real formula: the compact outline is ziamath's within 0.002 px."""
    latex = r"c_{1} = \left|\cos\left(\frac{\pi j\, l}{l_m}\right)\right| = 0.9535"
    raw = maths._typeset.__wrapped__  # uncached
    import ziamath
    from ziamath.tex import tex2mml

    with maths._ZIAMATH_LOCK:
        saved = ziamath.config.svg2
        ziamath.config.svg2 = False
        try:
            original = ziamath.Math(tex2mml(latex), size=maths.FORMULA_SIZE_PX).svg()
        finally:
            ziamath.config.svg2 = saved
    compact = raw(latex, maths.FORMULA_SIZE_PX, False).svg
    d_orig = re.findall(r' d="([^"]*)"', original)
    d_comp = re.findall(r' d="([^"]*)"', compact)
    assert len(d_orig) == len(d_comp) > 10
    n_t = 0
    for a, b in zip(d_orig, d_comp, strict=True):
        n_t += b.count("T")
        pa, pb = _drop_repeats(_outline(a)), _drop_repeats(_outline(b))
        assert len(pa) == len(pb)
        assert (
            max(max(abs(p[0] - q[0]), abs(p[1] - q[1])) for p, q in zip(pa, pb, strict=True))
            <= 2e-3
        )
    assert n_t > 0
    assert len(compact) < 0.8 * len(original)


def test_typeset_is_cached_and_errors_are_not():
    a = typeset(r"x_{cache} = 1")
    assert typeset(r"x_{cache} = 1") is a
    for _ in range(2):
        with pytest.raises(maths.FormulaError):
            typeset(r"\notacommand{x}")


def test_figure_drawn_once(monkeypatch):
    """One draw per figure and no layout pass (``tight_layout`` lays out every text again)."""
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    draws, layouts = [], []
    draw, tight = Figure.draw, Axes.get_tightbbox

    def counting_draw(self, renderer):
        draws.append(1)
        return draw(self, renderer)

    def counting_tight(self, *args, **kwargs):
        layouts.append(1)
        return tight(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "draw", counting_draw)
    monkeypatch.setattr(Axes, "get_tightbbox", counting_tight)
    speeds = [20.0 + i for i in range(40)]
    daf = [1.0 + 5.0 / (1.0 + (v - 50.0) ** 2) for v in speeds]
    plots.daf_spectrum_svg(speeds, daf, daf, {"v_p": 52.0})
    plots.range_sweep_svg(speeds, daf, daf, 3.5, (25.0, 55.0), [50.0])
    plots.histories_svg([("a", 50.0, [0.0, 1.0, 2.0], [0.0, 1.0, 0.0])], period_1=1.0)
    plots.train_position_svg(25.0, [5.0, 18.0], 13.0)
    assert len(draws) == 4
    assert layouts == []


def test_figures_use_no_pyplot():
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    code = (
        "import sys\n"
        "from calc.report import plots\n"
        "svg = plots.train_position_svg(25.0, [5.0, 18.0], 13.0)\n"
        "assert svg.lstrip().startswith('<?xml') and '<metadata>' not in svg\n"
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'\n"
    )
    env = {**os.environ, "PYTHONPATH": str(root)}
    subprocess.run([sys.executable, "-c", code], check=True, cwd=root, env=env)


def test_figure_labels_are_text_and_anchored_inside_the_figure():
    """Fixed margins: every tick and axis label is text anchored inside the SVG's box."""
    speeds = [15.0 + 0.5 * i for i in range(100)]
    daf = [1.0 + 9.0 / (1.0 + (v - 50.0) ** 2) for v in speeds]
    svg = plots.daf_spectrum_svg(speeds, daf, daf, {"v_p": 52.0, "v_res": 50.0})
    w, h = (float(x) for x in re.search(r'viewBox="0 0 ([0-9.]+) ([0-9.]+)"', svg).groups())
    xs = [float(x) for x in re.findall(r'<text[^>]* x="(-?[0-9.]+)"', svg)]
    ys = [float(y) for y in re.findall(r'<text[^>]* y="(-?[0-9.]+)"', svg)]
    assert xs and ys
    assert all(0.0 <= x <= w for x in xs) and all(0.0 <= y <= h for y in ys)
    assert "speed [km/h]" in svg and "speed v [m/s]" in svg


_FORMULAS = [
    r"\omega_1 = \left(\frac{n\pi}{l}\right)^2\sqrt{\frac{EI}{\rho A}} = 24.97\,\mathrm{rad}/\mathrm{s}",
    r"c_{1} = \left|\cos\left(\frac{\pi j\, l}{l_m}\right)\right| = 0.9535",
    r"k = \#\{x_i \in (0,l)\}\ \text{at}\ \max_{s} \sum_i \delta_{mid}(x_i) = 2",
    r"\bar{\alpha} = \left(1 + \beta\,\frac{l}{l_m}\right)^{-1/2} = -0.9659",
    r"x",
    r"a \\ b = c",
]


@pytest.mark.parametrize("inline", [False, True])
@pytest.mark.parametrize("latex", _FORMULAS)
def test_unwrapping_the_top_row_gives_the_same_svg(latex, inline):
    """ziamath draws the formula without latex2mathml's outer row exactly as with it."""
    import ziamath
    from ziamath.tex import tex2mml

    mathml = tex2mml(latex, inline=inline)
    unwrapped = maths.unwrap_top_row(mathml)
    if "\\\\" in latex:
        assert unwrapped == mathml  # line breaks: left alone
    else:
        assert unwrapped != mathml and unwrapped.count("<mrow>") == mathml.count("<mrow>") - 1
    with maths._ZIAMATH_LOCK:
        saved = ziamath.config.svg2
        ziamath.config.svg2 = False
        try:
            a = ziamath.Math(mathml, size=maths.FORMULA_SIZE_PX).svg()
            b = ziamath.Math(unwrapped, size=maths.FORMULA_SIZE_PX).svg()
        finally:
            ziamath.config.svg2 = saved
    assert a == b


@pytest.mark.parametrize(
    "mathml",
    [
        "<math><mi>x</mi></math>",
        "<math><mrow><mi>x</mi></mrow><mi>y</mi></math>",
        '<math><mrow mathcolor="red"><mi>x</mi></mrow></math>',
        "<math><mrow><mi>x</mi></mrow>",
    ],
)
def test_unwrap_top_row_leaves_other_mathml_alone(mathml):
    assert maths.unwrap_top_row(mathml) == mathml


def _painted(svg: str) -> list[tuple[str, dict[str, str]]]:
    """(tag, own properties) of every painted element in document order: attributes, the
    universal CSS rule, then the style attribute (CSS order), ids and zero rotations left out."""
    import xml.etree.ElementTree as ET

    root = ET.fromstring(svg)
    sheet: dict[str, str] = {}
    for st in root.iter("{http://www.w3.org/2000/svg}style"):
        body = re.fullmatch(r"\s*\*\s*\{([^}]*)\}\s*", st.text or "").group(1)
        sheet = dict(
            (k.strip(), v.strip()) for k, _, v in (p.partition(":") for p in body.split(";")) if v
        )
    out = []
    for el in root.iter():
        tag = el.tag.split("}")[-1]
        if tag not in ("path", "use", "text", "tspan", "rect"):
            continue
        props = {k: v for k, v in el.attrib.items() if k not in ("style", "id")}
        props.update({k: v for k, v in sheet.items() if k not in props})
        for part in el.get("style", "").split(";"):
            k, _, v = part.partition(":")
            if v:
                props[k.strip()] = v.strip()
        if re.fullmatch(r"rotate\(-?0 [-0-9.]+ [-0-9.]+\)", props.get("transform", "")):
            del props["transform"]
        out.append((tag, props, (el.text or "").strip()))
    return out


def test_lean_svg_keeps_every_painted_element_and_its_properties():
    """lean_svg drops elements and CSS, never a painted element or one of its properties."""
    import io

    speeds = [15.0 + 0.5 * i for i in range(100)]
    daf = [1.0 + 9.0 / (1.0 + (v - 50.0) ** 2) for v in speeds]
    raw = []

    def keep_raw(fig):
        buf = io.StringIO()
        fig.savefig(buf, format="svg", metadata=plots._SVG_METADATA, bbox_inches=None)
        raw.append(buf.getvalue())
        return plots.lean_svg(raw[-1])

    mp = pytest.MonkeyPatch()
    mp.setattr(plots, "_to_svg", keep_raw)
    try:
        lean = [
            plots.daf_spectrum_svg(speeds, daf, daf, {"v_p": 52.0, "v_res": 50.0}),
            plots.histories_svg([("a", 50.0, [0.0, 1.0, 2.0], [0.0, 1.0, 0.0])], period_1=1.0),
        ]
    finally:
        mp.undo()
    for before, after in zip(raw, lean, strict=True):
        assert "<style" in before and "<style" not in after
        assert re.search(r'\sstyle="', before) and not re.search(r'\sstyle="', after)
        assert after.count("<g") < before.count("<g")
        assert _painted(after) == _painted(before)
        assert plots.lean_svg(after) == after  # nothing left to drop

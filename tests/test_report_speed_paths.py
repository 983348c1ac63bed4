"""The note's faster paths give the same note: sweep figures drawn apart and handed over, figure
labels without mathtext, tables of fixed layout that fit the page, and the CLI's fast exit."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from dataclasses import replace
from pathlib import Path

import pytest

from calc import check_bridge
from calc.report import render as render_mod
from calc.report.context import NoteFigures, build_context, sweep_figures, train_figures

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def confirmed():
    return check_bridge(ROOT / "examples" / "default.yaml")


def test_handed_over_sweep_figures_give_the_same_note(confirmed, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    figs = sweep_figures(confirmed)
    assert isinstance(figs, NoteFigures)
    assert figs.spectrum and figs.histories and figs.range_sweep
    train = train_figures(confirmed)
    assert train.axle_diagram and train.train_spectrum
    here = render_mod.render_note_html(confirmed, pdf=True, html=True)
    for given in (figs, train, replace(figs, axle_diagram=train.axle_diagram)):
        handed = render_mod.render_note_html(confirmed, pdf=True, html=True, figures=given)
        assert handed == here


def test_handed_over_figures_are_the_ones_laid_out(confirmed):
    """build_context uses the figures it is given (it does not draw them again)."""
    marker = '<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"></svg>'
    ctx = build_context(confirmed, NoteFigures(marker, marker, marker, marker, marker))
    from calc.report.maths import svg_data_uri

    uri = svg_data_uri(marker)
    assert ctx["confirmation"]["spectrum_svg"] == uri
    assert ctx["confirmation"]["histories_svg"] == uri
    assert ctx["range_sweep"]["svg"] == uri
    assert ctx["train"]["diagram_svg"] == uri
    assert ctx["wavelengths"]["svg"] == uri


def test_a_figure_handed_over_is_not_drawn_again(confirmed, monkeypatch):
    """Only the missing figures are drawn: with the spectrum missing, the histories and the
    range sweep that were handed over are not drawn a second time."""
    from calc.report import plots

    given = replace(sweep_figures(confirmed), spectrum=None)
    drawn = []
    real = plots.daf_spectrum_svg

    def refuse(*args, **kwargs):
        raise AssertionError("a handed-over figure was drawn again")

    def spectrum(*args, **kwargs):
        drawn.append("spectrum")
        return real(*args, **kwargs)

    monkeypatch.setattr(plots, "histories_svg", refuse)
    monkeypatch.setattr(plots, "range_sweep_svg", refuse)
    monkeypatch.setattr(plots, "daf_spectrum_svg", spectrum)
    ctx = build_context(confirmed, given)
    assert drawn == ["spectrum"]
    assert ctx["confirmation"]["spectrum_svg"]


def test_no_figure_label_uses_mathtext(confirmed, monkeypatch):
    """Building matplotlib's mathtext parser costs ~0.2 s per process and every label set with
    it becomes several SVG text runs for WeasyPrint: the note's labels are plain Unicode."""
    import matplotlib.mathtext

    from calc.report import context, figures_train, plots

    def refuse(*args, **kwargs):
        raise AssertionError(f"mathtext used for {args[1:2]!r}")

    monkeypatch.setattr(matplotlib.mathtext.MathTextParser, "parse", refuse)
    plots._train_position_svg.cache_clear()
    figures_train._axle_diagram_svg.cache_clear()
    figures_train._train_spectrum_svg.cache_clear()
    try:
        sweep_figures(confirmed)
        context.build_context(confirmed)
    finally:
        plots._train_position_svg.cache_clear()
        figures_train._axle_diagram_svg.cache_clear()
        figures_train._train_spectrum_svg.cache_clear()


@pytest.fixture(scope="module")
def en_check():
    return check_bridge(ROOT / "examples" / "en1991_hslm_a_40m.yaml")


@pytest.fixture(scope="module")
def axle_list():
    return check_bridge(ROOT / "examples" / "axle_list_20m.yaml")


@pytest.fixture(scope="module")
def axle_file():
    return check_bridge(ROOT / "examples" / "axle_file_25m.yaml")


@pytest.mark.parametrize("which", ["confirmed", "en_check", "axle_list", "axle_file"])
def test_note_tables_have_fixed_columns_that_fit_the_page(which, request):
    """Every table of the note (the default example's, an axle list's, and the EN 1991-2 check
    over HSLM-A with its dynamic section) has a colgroup of widths summing to 100 % with one col
    per column, and
    no laid-out table is wider than the text block (with the automatic layout the wavelength
    table was 714 px wide in a 657 px block, the EN design table 661 px), nor any text wider
    than its cell (a warning code of 11 % ran 25 px into the next column)."""
    import re

    import weasyprint
    from weasyprint.formatting_structure import boxes

    res = request.getfixturevalue(which)
    html, _ = render_mod.render_note_html(res, pdf=True, html=False)
    for m in re.finditer(
        r'<table class="fixed[^"]*"><colgroup>(.*?)</colgroup>(.*?)</table>', html, re.S
    ):
        widths = [float(w) for w in re.findall(r"width: ([0-9.]+)%", m.group(1))]
        assert sum(widths) == pytest.approx(100.0)
        first_row = re.search(r"<tr>(.*?)</tr>", m.group(2), re.S).group(1)
        assert len(re.findall(r"<t[hd][ >]", first_row)) == len(widths)
    assert html.count("<table") == html.count('<table class="fixed')
    doc = weasyprint.HTML(
        string=html, base_url=None, url_fetcher=render_mod.DataOnlyFetcher()
    ).render()
    found = 0

    def walk(box, limit, cell=None):
        nonlocal found
        if isinstance(box, boxes.TableBox):
            found += 1
            assert box.width <= limit + 0.5
        if isinstance(box, boxes.TableCellBox):
            cell = box
        if cell is not None and isinstance(box, boxes.TextBox):  # no text runs out of its cell
            assert box.position_x >= cell.position_x - 0.5, box.text
            assert box.position_x + box.width <= cell.position_x + cell.border_width() + 0.5, (
                box.text
            )
        for child in getattr(box, "children", None) or []:
            walk(child, limit, cell)

    for page in doc.pages:
        body = page._page_box.children[0]
        walk(body, body.width)
    assert found >= 10


def _run(code: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120
    )


def test_fast_exit_flushes_the_output_and_keeps_the_status():
    out = _run("import sys; sys.argv = ['bridge-check', 'schema']; import calc.cli; calc.cli.run()")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)  # the whole schema arrived (flushed before os._exit)
    bad = _run(
        "import sys; sys.argv = ['bridge-check', 'no-such.yaml']; import calc.cli; calc.cli.run()"
    )
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1


def test_fast_exit_waits_for_a_running_thread():
    """With a non-daemon thread alive, run() takes the normal exit, which waits for it."""
    code = (
        "import sys, threading, time; sys.argv = ['bridge-check', '--version'];"
        "import calc.cli;"
        "t = threading.Thread(target=lambda: (time.sleep(0.5), print('thread done', flush=True)));"
        "t.start(); calc.cli.run()"
    )
    out = _run(code)
    assert out.returncode == 0
    assert "thread done" in out.stdout


def test_others_running_sees_threads():
    from calc.cli import _others_running

    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        assert _others_running()
    finally:
        stop.set()
        t.join()


@pytest.mark.parametrize("value", ["", "2024-05-01"])
def test_malformed_source_date_epoch_is_one_line_before_the_run(run_cli, tmp_path, value):
    """numpy's f2py int()s SOURCE_DATE_EPOCH when the solver's imports load it: a value that is
    not an integer is refused up front, naming the variable (it used to read "the numerical
    confirmation cannot run: invalid literal for int() with base 10: ''")."""
    from calc.case import build_case
    from calc.inputs import InputError

    env_before = os.environ.get("SOURCE_DATE_EPOCH")
    os.environ["SOURCE_DATE_EPOCH"] = value
    try:
        with pytest.raises(InputError, match="SOURCE_DATE_EPOCH"):
            build_case(ROOT / "examples" / "default.yaml")
        build_case(ROOT / "examples" / "default.yaml", confirm=False)  # no solver run: fine
    finally:
        if env_before is None:
            del os.environ["SOURCE_DATE_EPOCH"]
        else:
            os.environ["SOURCE_DATE_EPOCH"] = env_before

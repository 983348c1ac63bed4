"""The note prepared by calc.report.prewarm during the sweep is the note of the sequential path."""

from __future__ import annotations

import pytest

from calc import check_bridge
from calc.report import figures_train, maths, plots, render_html
from calc.report.prewarm import Prewarm


@pytest.fixture
def fixed_date(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")


def _clear_caches() -> None:
    maths._typeset.cache_clear()
    maths._formula_font.cache_clear()
    plots._train_position_svg.cache_clear()
    figures_train._axle_diagram_svg.cache_clear()
    figures_train._train_spectrum_svg.cache_clear()


def test_prewarm_serves_the_formulas_and_changes_nothing(repo, fixed_date):
    src = repo / "examples" / "default.yaml"
    res = check_bridge(src)
    _clear_caches()
    sequential = render_html(res)

    _clear_caches()
    warm = Prewarm.start(src)
    warm.finish(wait_all=True)
    assert warm.done == list(Prewarm.STAGES)
    typeset_misses = maths._typeset.cache_info().misses
    figure_misses = plots._train_position_svg.cache_info().misses
    assert typeset_misses >= len(res.working) and figure_misses == 1
    font_misses = maths._formula_font.cache_info().misses
    assert font_misses == 1
    train_misses = [
        f.cache_info().misses
        for f in (figures_train._axle_diagram_svg, figures_train._train_spectrum_svg)
    ]
    assert train_misses == [1, 1]
    prewarmed = render_html(res)
    pdf_html = render_html(res, for_pdf=True)
    # every formula, the formula font and the closed-form figures came from the prewarm
    assert maths._typeset.cache_info().misses == typeset_misses
    assert maths._formula_font.cache_info().misses == font_misses
    assert plots._train_position_svg.cache_info().misses == figure_misses
    assert [
        f.cache_info().misses
        for f in (figures_train._axle_diagram_svg, figures_train._train_spectrum_svg)
    ] == train_misses
    assert prewarmed == sequential
    _clear_caches()
    assert render_html(res, for_pdf=True) == pdf_html


def test_prewarm_of_bad_input_is_silent(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("bridge: {span: 25 kg}\n")
    warm = Prewarm.start(bad)
    warm.finish(wait_all=True)
    assert warm.done == ["imports"]
    out = capsys.readouterr()
    assert out.out == "" and out.err == ""


def test_cli_note_equals_sequential_render(run_cli, repo, tmp_path, fixed_date, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    r = run_cli(
        [str(repo / "examples" / "default.yaml"), "-o", "n.pdf", "--html", "n.html"],
        cwd=tmp_path,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "n.pdf").read_bytes().startswith(b"%PDF-")
    _clear_caches()
    want = render_html(check_bridge(repo / "examples" / "default.yaml"))
    assert (tmp_path / "n.html").read_text(encoding="utf-8") == want


def test_cli_bad_input_with_note_asked(run_cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("bridge: {span: 25 kg}\ntrain: {n_axles: 3, spacing: 5 m, axle_mass: 17 t}\n")
    r = run_cli([str(bad), "-o", "n.pdf"], cwd=tmp_path)
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "bridge.span" in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "n.pdf").exists()
    assert list(tmp_path.iterdir()) == [bad]


def test_prewarm_of_an_axle_list_runs_every_stage_and_draws_the_notes_k_figure(repo):
    """The prewarm drew the k figure with the train's spacing, which an axle list lacks: the
    stage raised, was swallowed, and the train figures were never drawn. It now draws the
    figure the note uses (served from the cache when the note is built)."""
    from calc.report import context

    src = repo / "examples" / "axle_list_20m.yaml"
    warm = Prewarm(src)
    warm.run_all()
    assert warm.done == list(Prewarm.STAGES)
    misses = plots._train_position_svg.cache_info().misses
    context.k_figure_svg(check_bridge(src, confirm=False))
    assert plots._train_position_svg.cache_info().misses == misses

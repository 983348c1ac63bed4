"""write_note from several threads at once gives the notes it gives one call at a time.

Four different results (the default example with four spans) are written sequentially, then
again by four threads started together. The SVG of every figure is deterministic, so the
figures must be byte-identical; the PDFs carry a creation time, so their extracted text is
compared instead. Before the fix, concurrent calls raised mathtext errors and changed figure
layouts (pyplot and rcParams shared between threads).
"""

from __future__ import annotations

import io
import math
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

pypdf = pytest.importorskip("pypdf")

from calc import check_bridge  # noqa: E402
from calc.report import maths, plots, write_note  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ROOT / "examples" / "default.yaml"
SPANS = (19.0, 22.0, 25.0, 28.0)
N_THREADS = 4


def _with_span(span: float):
    """The default example checked (closed form only) with another span."""
    import yaml

    data = yaml.safe_load(DEFAULT.read_text())
    data["bridge"]["span"] = f"{span:g} m"
    return check_bridge(data, confirm=False)


@pytest.fixture(scope="module")
def results():
    return [_with_span(s) for s in SPANS]


def _pdf_text(pdf: bytes) -> str:
    reader = pypdf.PdfReader(io.BytesIO(pdf))
    return " ".join(" ".join(p.extract_text() or "" for p in reader.pages).split())


def _note(result, directory: Path, name: str) -> tuple[str, str]:
    pdf, html = directory / f"{name}.pdf", directory / f"{name}.html"
    write_note(result, pdf_path=pdf, html_path=html)
    return _pdf_text(pdf.read_bytes()), html.read_text(encoding="utf-8")


def _in_threads(fn, args_list):
    """fn(*args) for each args, one thread each, all released together; results in order."""
    barrier = threading.Barrier(len(args_list))

    def run(args):
        barrier.wait()
        return fn(*args)

    with ThreadPoolExecutor(max_workers=len(args_list)) as pool:
        return list(pool.map(run, args_list))


def test_results_differ(results):
    """The four inputs give four different notes (else the comparison below proves little)."""
    assert len({r.v_res for r in results}) == len(SPANS)


def test_concurrent_write_note_matches_sequential(results, tmp_path, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    seq = [_note(r, tmp_path, f"seq{i}") for i, r in enumerate(results)]
    par = _in_threads(_note, [(r, tmp_path, f"par{i}") for i, r in enumerate(results)])
    for i, ((t_seq, h_seq), (t_par, h_par)) in enumerate(zip(seq, par, strict=True)):
        assert h_par == h_seq, f"span {SPANS[i]}: HTML (figures, formulas) differs under threads"
        assert t_par == t_seq, f"span {SPANS[i]}: PDF text differs under threads"
        assert f"{SPANS[i]:g}" in t_seq
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [f"{k}{i}.{e}" for k in ("par", "seq") for i in range(N_THREADS) for e in ("html", "pdf")]
    )


def test_concurrent_figures_are_identical():
    """Many figures with mathtext labels drawn at once are the figures drawn one by one."""
    speeds = [20.0 + 0.5 * i for i in range(120)]

    def spectrum(shift: float) -> str:
        daf = [1.0 + 5.0 / (1.0 + (v - 50.0 - shift) ** 2) for v in speeds]
        return plots.daf_spectrum_svg(
            speeds, daf, [0.9 * d for d in daf], {"v_p": 52.0 + shift, "v_res": 50.0 + shift}
        )

    def history(shift: float) -> str:
        t = [0.01 * i for i in range(400)]
        w = [math.sin(2 * math.pi * (1 + 0.1 * shift) * x) for x in t]
        return plots.histories_svg([("case", 50.0 + shift, t, w)], period_1=0.25)

    def k_figure(shift: float) -> str:
        return plots.train_position_svg(25.0 + shift, [5.0, 18.0 + shift], 13.0)

    jobs = [(f, float(s)) for s in range(3) for f in (spectrum, history, k_figure)]
    seq = [f(s) for f, s in jobs]
    par = _in_threads(lambda f, s: f(s), jobs)
    assert par == seq
    assert len(set(seq)) == len(seq)


def test_concurrent_formulas_are_identical():
    """Formulas typeset at once (ziamath's settings are process-wide) are typeset one by one.

    The per-process cache is bypassed, so every call really typesets.
    """
    formulas = [rf"v_{{{i}}} = \frac{{l_m\,\omega_1}}{{2\pi\cdot {i}}} = {i}.5" for i in range(8)]

    def uncached(latex: str) -> str:
        return maths._typeset.__wrapped__(latex, maths.FORMULA_SIZE_PX, False).svg

    par = _in_threads(uncached, [(f,) for f in formulas])
    seq = [uncached(f) for f in formulas]
    assert par == seq
    assert len(set(seq)) == len(seq)
    assert all("<use" not in s and "<symbol" not in s for s in seq)

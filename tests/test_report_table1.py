"""The engineering notes of the nine [AK2016] Table 1 examples (examples/table1_*.yaml).

Each note is rendered to PDF without the sweep (closed form only, to keep the suite fast); one case
is rendered with its sweep to check alpha_true in the note. Expected numbers are computed from the
CheckResult with the note's own formatting and, independently, from the paper's Table 1.
"""

from __future__ import annotations

import io
import logging
import re
from pathlib import Path

import pytest

pypdf = pytest.importorskip("pypdf")

from calc import check_bridge  # noqa: E402
from calc.report import formatting as fm  # noqa: E402
from calc.report import render_html, render_pdf  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("table1_*.yaml"))

# [AK2016] Table 1: (N, l_m/l, beta) -> (k, alpha by Eq. (25), alpha from the spectra)
PAPER_TABLE1 = {
    (15, 0.3, 0.10): (3, 0.877, 0.884),
    (15, 0.3, 0.15): (3, 0.830, 0.831),
    (15, 0.3, 0.20): (3, 0.791, 0.785),
    (15, 0.6, 0.10): (2, 0.913, 0.921),
    (15, 0.6, 0.15): (2, 0.877, 0.889),
    (15, 0.6, 0.20): (2, 0.845, 0.851),
    (25, 0.3, 0.10): (3, 0.877, 0.874),
    (25, 0.3, 0.15): (3, 0.830, 0.824),
    (25, 0.3, 0.20): (3, 0.791, 0.775),
}


def _case(path: Path) -> tuple[int, float, float]:
    m = re.fullmatch(r"table1_N(\d+)_lm0(\d)_b(\d{3})", path.stem)
    assert m, path.name
    return int(m.group(1)), int(m.group(2)) / 10, int(m.group(3)) / 100


class _Collect(logging.Handler):
    def __init__(self) -> None:
        super().__init__(level=logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.messages.append(record.getMessage())


def _render(result) -> tuple[str, int]:
    handler = _Collect()
    logger = logging.getLogger("weasyprint")
    logger.addHandler(handler)
    try:
        pdf = render_pdf(render_html(result))
    finally:
        logger.removeHandler(handler)
    assert handler.messages == [], f"WeasyPrint warnings: {handler.messages}"
    reader = pypdf.PdfReader(io.BytesIO(pdf))
    text = " ".join(page.extract_text() or "" for page in reader.pages)
    return " ".join(text.split()), len(reader.pages)


def test_all_nine_examples_present():
    assert sorted(_case(p) for p in EXAMPLES) == sorted(PAPER_TABLE1)


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_table1_note(path):
    res = check_bridge(path, confirm=False)
    text, pages = _render(res)
    n, ratio, beta = _case(path)
    k_paper, alpha_paper, _ = PAPER_TABLE1[(n, ratio, beta)]

    assert 3 <= pages <= 20
    for title in (
        "1 Title and revision",
        "2 Summary",
        "4 Closed-form resonance speeds",
        "6 Checks",
        "Appendix B Validation against the paper's Table 1",
    ):
        assert title in text
    assert "sweep was not run" in text
    # the note's own numbers, formatted as the note promises
    assert f"k = {res.k} masses on the span" in text
    assert f"α = {fm.fmt_alpha(res.alpha)}" in text
    assert f"vres = {fm.fmt_ms(res.v_res)} m/s = {fm.fmt_kmh(res.v_res)} km/h" in text
    # independently: the paper's k and alpha by Eq. (25) = (1 + k beta)^-1/2
    assert res.k == k_paper
    assert f"k = {k_paper} masses on the span" in text
    assert f"α = {(1 + k_paper * beta) ** -0.5:.3f}" in text
    assert f"{(1 + k_paper * beta) ** -0.5:.3f}" == f"{alpha_paper:.3f}"
    # the report block of the input is echoed (escaped text)
    assert res.input.report.title in text


def test_table1_note_with_sweep():
    """One case with its sweep: alpha_true printed, close to the paper's spectra value."""
    path = ROOT / "examples" / "table1_N15_lm03_b020.yaml"
    res = check_bridge(path)
    c = res.confirmation
    assert c is not None
    text, _ = _render(res)
    assert f"αtrue = {fm.fmt_alpha(c.alpha_true)}" in text
    assert f"vtrue = {fm.fmt_ms(c.v_true)} m/s = {fm.fmt_kmh(c.v_true)} km/h" in text
    _, _, alpha_spectra = PAPER_TABLE1[(15, 0.3, 0.20)]
    assert abs(c.alpha_true - alpha_spectra) < 0.02  # [AK2016] Table 1: 0.785
    # appendix B lists every paper row: alpha by Eq. (25) and by the spectra as printed
    for _k, a25, a_spec in PAPER_TABLE1.values():
        assert f"{a25:.3f}" in text and f"{a_spec:.3f}" in text

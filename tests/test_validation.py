"""The recorded validation table of the note (calc.validation) against a fresh computation and
against the paper's Table 1 (Afghani Khoraskani et al. 2016): the numbers the appendix prints
must be the ones the solver gives today, and within +/-0.010 of the paper's spectra column."""

import pytest

from calc.validation import PAPER_TABLE1, TOOL_TABLE1, compute_table1, table1_rows

# The paper's Table 1, alpha from the spectra, copied from the paper (not from calc.validation).
PAPER_ALPHA_SPECTRA = [0.884, 0.831, 0.785, 0.921, 0.889, 0.851, 0.874, 0.824, 0.775]
PAPER_K = [3, 3, 3, 2, 2, 2, 3, 3, 3]


@pytest.fixture(scope="module")
def fresh():
    return compute_table1()


def test_paper_values_transcribed():
    assert [c.alpha_spectra for c in PAPER_TABLE1] == PAPER_ALPHA_SPECTRA
    assert [c.k for c in PAPER_TABLE1] == PAPER_K


def test_recorded_values_match_a_fresh_run(fresh):
    for rec, new in zip(TOOL_TABLE1, fresh, strict=True):
        assert new == pytest.approx(rec, abs=5e-4)


def test_fresh_run_within_paper_tolerance(fresh):
    for new, paper in zip(fresh, PAPER_ALPHA_SPECTRA, strict=True):
        assert abs(new - paper) <= 0.010


def test_rows_for_the_note():
    rows = table1_rows()
    assert len(rows) == 9
    for r, k in zip(rows, PAPER_K, strict=True):
        assert r["k_tool"] == k
        assert r["alpha_eq25_tool"] == pytest.approx((1 + k * r["beta"]) ** -0.5)
        assert round(r["alpha_eq25_tool"], 3) == r["alpha_eq25_paper"]

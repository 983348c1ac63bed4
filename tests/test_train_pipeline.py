"""Any train through check_bridge(): the paper's form, library names, axle lists and files.

Expected numbers come from outside the code under test: EN 1991-2 Table 6.3 (HSLM-A coach length
D), the paper's Table 1 (alpha by Eq. 25), a brute-force static search and the mean-mass formula
written out here, and -- for the uniform axle list -- the paper-form run itself (the same train in
two forms must give the same numbers).
"""

from __future__ import annotations

import hashlib
import json
import math

import numpy as np
import pytest

from calc import check_bridge
from calc.cli import main
from calc.inputs import InputError
from calc.trains import hslm_a

G = 9.80665  # standard gravity [m/s^2] (CGPM 1901)

# 40 m span, 20 t/m; EI chosen for f_1 = 3.0 Hz: EI = rhoA (2 f_1 l^2 / pi)^2
SPAN40 = {
    "span": 40.0,
    "EI": 20000.0 * (2 * 3.0 * 40.0**2 / math.pi) ** 2,
    "mass_per_length": 20000.0,
    "damping_ratio": 0.01,
}
D_TABLE_6_3 = {1: 18.0, 4: 21.0, 9: 26.0, 10: 27.0}
"""HSLM-A coach length D [m], EN 1991-2 Table 6.3."""


def _run(train, bridge=None, line=None, confirm=False, **analysis):
    inp = {"bridge": bridge or SPAN40, "train": train, "analysis": {"confirm": confirm, **analysis}}
    if line:
        inp["line"] = line
    return check_bridge(inp)


def test_f1_of_the_test_span_is_3_hz():
    assert _run({"name": "HSLM-A1"}).f_1 == pytest.approx(3.0, rel=1e-12)


@pytest.mark.parametrize("i", sorted(D_TABLE_6_3))
def test_hslm_a_first_wavelength_is_the_coach_length(i):
    """lambda_1 is the peak of the spectrum of the whole train; the power cars and end coaches
    pull it below the coach length D of the repeating part, by 0.06 % (A1) to 0.74 % (A9)."""
    res = _run({"name": f"HSLM-A{i}"})
    D = D_TABLE_6_3[i]
    assert 0.99 * D < res.wavelength_1 < D
    assert res.v_p == pytest.approx(3.0 * res.wavelength_1, rel=1e-12)
    row = next(w for w in res.wavelengths if w.harmonic == 1)
    assert row.v == pytest.approx(res.v_p, rel=1e-12)
    assert row.v_res_k == pytest.approx(res.alpha * res.v_p, rel=1e-12)
    assert row.v_res_mean == pytest.approx(res.alpha_mean * res.v_p, rel=1e-12)
    assert row.a_der > 0 and row.a_lir > 0


@pytest.mark.parametrize(("i", "suppressed"), [(1, False), (4, False), (9, True), (10, True)])
def test_hslm_a9_a10_suppressed_on_40_m(i, suppressed):
    """L/D = 40/26 = 1.54 and 40/27 = 1.48: |cos(pi L/D)| < 0.2 ([YYH1997]); A1, A4 are not."""
    res = _run({"name": f"HSLM-A{i}"})
    c = abs(math.cos(math.pi * 40.0 / D_TABLE_6_3[i]))
    assert (c < 0.2) == suppressed
    h1 = next(h for h in res.harmonics if h.j == 1)
    assert h1.cancelled == suppressed
    assert next(w for w in res.wavelengths if w.harmonic == 1).suppressed == suppressed
    assert h1.cancellation == pytest.approx(abs(math.cos(math.pi * 40.0 / res.wavelength_1)))
    assert ("primary_cancelled" in {w.code for w in res.warnings}) == suppressed


def _brute_force_mass_on_span(x, m, span, n=200_001):
    """Scan the lead-axle position; midspan influence line a(3l^2 - 4a^2) (a <= l/2) written here."""
    P = m * G
    best, best_mass = -1.0, 0.0
    for s in np.linspace(0.0, x[-1] + span, n):
        a = s - x
        on = (a > 0) & (a < span)
        aa = np.minimum(a[on], span - a[on])
        d = float(np.sum(P[on] * aa * (3 * span**2 - 4 * aa**2)))
        if d > best:
            best, best_mass = d, float(m[on].sum())
    return best_mass


@pytest.mark.parametrize("i", [1, 9])
def test_mass_corrections_of_hslm_a_independent(i):
    res = _run({"name": f"HSLM-A{i}"})
    tr = hslm_a(i)
    x, m = tr.positions, tr.masses
    mass_on = _brute_force_mass_on_span(x, m, 40.0)
    assert res.mass_on_span == pytest.approx(mass_on, rel=1e-12)
    assert res.alpha == pytest.approx((1 + mass_on / (20000.0 * 40.0)) ** -0.5, rel=1e-12)
    n = x.size
    mbar = m.sum() / (x[-1] * n / (n - 1))
    assert res.alpha_mean == pytest.approx((1 + mbar / 20000.0) ** -0.5, rel=1e-12)
    assert res.alpha == pytest.approx((1 + res.k * res.beta) ** -0.5, rel=1e-12)


def test_the_coach_resonance_a_uniform_model_misses_is_found():
    """The issue's symptom: a 40 m span with axles every 2.5 m reports no resonance in the range,
    because the coach-length resonance does not exist in the equal-mass model; HSLM-A1 on the
    same span resonates at v = f_1 D = 3.0 x 18 m = 54 m/s (194 km/h), inside the range, and the
    moving-mass range sweep finds that peak."""
    line = {"max_speed": "180 km/h"}  # checked 144-216 km/h
    uniform = _run({"n_axles": 60, "spacing": 2.5, "axle_mass": 17000.0}, line=line)
    c = next(c for c in uniform.checks if c.code == "resonance_in_range")
    assert c.passed and "no non-cancelled resonance" in c.note
    res = _run({"name": "HSLM-A1"}, line=line, confirm=True)
    c = next(c for c in res.checks if c.code == "resonance_in_range")
    assert not c.passed and "resonance inside the checked range" in c.note
    v_hand = 3.0 * 18.0
    assert res.v_p == pytest.approx(v_hand, rel=5e-3)
    sw = res.range_sweep
    assert sw is not None and not sw.max_at_end
    # the highest moving-mass DAF in the range is the coach resonance, below v_p by the mass effect
    assert 0.9 * v_hand < sw.peak_speed < v_hand
    assert res.confirmation.v_true == pytest.approx(sw.peak_speed, rel=2e-3)


def _paper_and_list(confirm):
    base = {
        "bridge": {"span": 25.0, "EI": 4.5e10, "mass_per_length": 18000.0, "damping_ratio": 0.01},
        "line": {"max_speed": "200 km/h"},
        "analysis": {"confirm": confirm},
    }
    paper = {**base, "train": {"n_axles": 15, "spacing": 13.14, "axle_mass": 17000.0}}
    listed = {
        **base,
        "train": {"axles": [{"position": 13.14 * i, "mass": 17000.0} for i in range(15)]},
    }
    return check_bridge(paper), check_bridge(listed)


@pytest.mark.parametrize("confirm", [False, True])
def test_uniform_axle_list_reproduces_the_paper_form(confirm):
    a, b = _paper_and_list(confirm)
    assert b.train.uniform and b.train.form == "axles"
    for f in ("omega_1", "beta", "alpha", "alpha_mean", "v_p", "v_res", "v_res_mean"):
        assert getattr(b, f) == pytest.approx(getattr(a, f), rel=1e-12), f
    assert b.k == a.k and b.governing_harmonic == a.governing_harmonic
    for ha, hb in zip(a.harmonics, b.harmonics, strict=True):
        assert hb.model_dump() == pytest.approx(ha.model_dump(), rel=1e-12)
    assert [w.wavelength for w in b.wavelengths] == pytest.approx(
        [w.wavelength for w in a.wavelengths], rel=1e-12
    )
    assert [c.code for c in a.checks] == [c.code for c in b.checks]
    assert [c.passed for c in a.checks] == [c.passed for c in b.checks]
    if confirm:
        ca, cb = a.confirmation, b.confirmation
        assert cb.v_true == pytest.approx(ca.v_true, rel=1e-9)
        assert cb.daf_true == pytest.approx(ca.daf_true, rel=1e-9)
        assert b.range_sweep.daf == pytest.approx(a.range_sweep.daf, rel=1e-9)


@pytest.mark.parametrize(
    ("n", "ratio", "beta", "alpha_table_1"),
    [(15, 0.3, 0.10, 0.877), (15, 0.6, 0.20, 0.845), (25, 0.3, 0.15, 0.830)],
)
def test_uniform_axle_list_reproduces_table_1_alpha(n, ratio, beta, alpha_table_1):
    """[AK2016] Table 1, alpha by Eq. (25), for the train given as an axle list."""
    span, rhoA = 20.0, 10000.0
    M = beta * rhoA * span
    res = check_bridge(
        {
            "bridge": {"span": span, "EI": 1e10, "mass_per_length": rhoA},
            "train": {"axles": [{"position": i * ratio * span, "mass": M} for i in range(n)]},
            "analysis": {"confirm": False},
        }
    )
    assert round(res.alpha, 3) == alpha_table_1
    assert res.train.uniform


def test_single_train_fields_of_the_paper_form():
    res = _run({"n_axles": 15, "spacing": 12.0, "axle_mass": 17000.0})
    assert res.train.uniform and res.train.form == "paper"
    assert res.wavelength_1 == 12.0
    assert res.mass_on_span == pytest.approx(res.k * 17000.0)
    assert res.m_bar == pytest.approx(17000.0 / 12.0)
    assert [w.harmonic for w in res.wavelengths][:3] == [1, 2, 3]
    assert [w.wavelength for w in res.wavelengths][:3] == pytest.approx([12.0, 6.0, 4.0])


def test_irregular_inline_train_and_per_axle_suspension_run():
    train = {
        "suspension_stiffness": "2000 kN/m",
        "axles": [
            {"position": 0, "load": "180 kN"},
            {"position": 2.5, "load": "180 kN"},
            {"position": 15.0, "load": "140 kN", "suspension_stiffness": "3000 kN/m"},
            {"position": 17.5, "load": "140 kN"},
            {"position": 33.0, "mass": "15 t"},
        ],
    }
    res = _run(train, confirm=True)
    assert not res.train.uniform and res.train.n_axles == 5
    assert res.confirmation.oscillator is not None
    # softest axle: Omega = min sqrt(K_i / M_i) / omega_1
    m = np.array([180e3, 180e3, 140e3, 140e3, 15000 * G]) / G
    k = np.array([2e6, 2e6, 3e6, 2e6, 2e6])
    assert res.suspension_omega == pytest.approx(np.min(np.sqrt(k / m)) / res.omega_1)
    assert "general_train" in {w.code for w in res.warnings}


def test_hslm_b_runs_and_is_uniform():
    res = _run({"hslm_b": {"n": 12, "d": "3 m"}})
    assert res.train.uniform and res.wavelength_1 == pytest.approx(3.0)
    assert res.mass_on_span == pytest.approx(res.k * 170e3 / G)


def test_axles_file_relative_to_the_yaml_through_the_cli(tmp_path, monkeypatch, capsys):
    d = tmp_path / "case"
    d.mkdir()
    (d / "t.csv").write_text("position_m,load_kN\n0,170\n3,170\n14,170\n17,170\n")
    (d / "in.yaml").write_text(
        "bridge: {span: 20 m, EI: 1.6e7 kN*m^2, mass_per_length: 12 t/m}\n"
        "train: {name: four axles, axles_file: t.csv}\nanalysis: {confirm: false}\n"
    )
    monkeypatch.chdir(tmp_path)  # not the YAML's directory
    assert main([str(d / "in.yaml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["train"]["name"] == "four axles" and out["train"]["n_axles"] == 4
    assert out["train"]["file_sha256"] == hashlib.sha256((d / "t.csv").read_bytes()).hexdigest()
    (d / "t.csv").unlink()
    assert main([str(d / "in.yaml"), "--html", str(tmp_path / "n.html")]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "train.axles_file: axle file" in err
    assert "not found" in err and "Traceback" not in err
    assert not (tmp_path / "n.html").exists()


def test_bad_csv_column_is_one_line(tmp_path):
    (tmp_path / "t.csv").write_text("position_m,weight_kN\n0,170\n")
    (tmp_path / "in.yaml").write_text(
        "bridge: {span: 20 m, EI: 1.6e7 kN*m^2, mass_per_length: 12 t/m}\n"
        "train: {axles_file: t.csv}\n"
    )
    with pytest.raises(InputError, match=r"train.axles_file: .*unknown column 'weight_kN'"):
        check_bridge(tmp_path / "in.yaml")


def test_cli_summary_names_the_library_train(capsys):
    import yaml

    from calc.cli import summary

    res = _run({"name": "HSLM-A4"})
    text = summary(res)
    assert "train: HSLM-A4 (44 axles" in text and "EN 1991-2:2003" in text
    assert "lambda_1 = 20.9" in text
    yaml.safe_dump(res.model_dump(mode="json"))  # the result stays serialisable

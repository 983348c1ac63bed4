"""Batch runs, the fast part: inventory reading, bad rows, results files, check_many, usage errors.

Expected values come from ``check_bridge`` called on each input alone (the batch must equal it),
from the input numbers themselves, and from the closed form written out here.
"""

from __future__ import annotations

import copy
import math
import subprocess
import sys
from pathlib import Path

import pytest

from calc import InputError, check_bridge
from calc.batch import EXIT_CHECK_FAILED, EXIT_ROW_ERRORS, EXIT_USAGE, main, read_results
from calc.batch_engine import check_code, flatten
from calc.batch_io import (
    check_id,
    parse_cell,
    read_inventory,
    result_columns,
    results_csv,
    results_parquet,
)

HEADER = (
    "id,bridge.span,bridge.EI,bridge.mass_per_length,train.n_axles,train.spacing,train.axle_mass,"
    "line.max_speed,analysis.confirm"
)
GOOD = "20,1e10,10000,15,6,20000,,false"  # the paper's Table 1 case N=15, l_m=0.3 l, beta=0.10
GOOD_DICT = {
    "bridge": {"span": 20, "EI": 1e10, "mass_per_length": 10000},
    "train": {"n_axles": 15, "spacing": 6, "axle_mass": 20000},
    "analysis": {"confirm": False},
}


def _write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def _f1(span: float, EI: float, rhoA: float) -> float:
    """f_1 = (pi/l)^2 sqrt(EI/rhoA) / (2 pi), written independently of calc.equations."""
    return (math.pi / span) ** 2 * math.sqrt(EI / rhoA) / (2 * math.pi)


# ---------------------------------------------------------------------------------------------
# Cells and ids


@pytest.mark.parametrize(
    ("column", "text", "value"),
    [
        ("bridge.span", "25", 25),
        ("bridge.span", "25.5", 25.5),
        ("bridge.EI", "4.5e7 kN*m^2", "4.5e7 kN*m^2"),
        ("analysis.confirm", "FALSE", False),
        ("analysis.harmonics", "1; 2;3", [1, 2, 3]),
        ("trains", "HSLM-A1;HSLM-A4", ["HSLM-A1", "HSLM-A4"]),
        ("trains", "HSLM-A1", ["HSLM-A1"]),
        ("train.name", "1", "1"),
        ("report.structure_id", "007", "007"),
    ],
)
def test_parse_cell(column, text, value):
    got = parse_cell(column, text)
    assert got == value and type(got) is type(value)


@pytest.mark.parametrize(
    ("raw", "problem"),
    [
        ("../evil", "'/'"),
        ("a\\b", "'\\\\'"),
        ("C:x", "':'"),
        (".hidden", "starts with '.'"),
        ("", "required"),
        (None, "required"),
        ("x" * 101, "longer than 100"),
        ("tab\there", "control"),
    ],
)
def test_bad_ids(raw, problem):
    _, err = check_id(raw)
    assert err is not None and err.startswith("id: ") and problem in err


def test_good_ids():
    for raw in ("PK012+345", "BR 7", "viaduct-3.a", 42):
        ident, err = check_id(raw)
        assert err is None and ident == str(raw)


# ---------------------------------------------------------------------------------------------
# Bad rows never stop the batch


def test_bad_rows_get_errors_others_run(tmp_path, capsys):
    inv = _write(
        tmp_path / "inv.csv",
        "\n".join(
            [
                HEADER + ",bridge.spann",
                "ok-1," + GOOD + ",",
                "unknown-col," + GOOD + ",21",
                "unit-slip,20,1e10,10 t," + GOOD.split(",", 3)[3] + ",",
                "ok-1," + GOOD + ",",  # duplicate id
                "," + GOOD + ",",  # missing id
                "../evil," + GOOD + ",",  # path traversal
                "ok-2,25 m,4.5e7 kN*m^2,18 t/m,15,13.14 m,17 t,,false,",
            ]
        )
        + "\n",
    )
    out = tmp_path / "res.csv"
    notes = tmp_path / "notes"
    code = main([str(inv), "-o", str(out), "--workers", "0", "--quiet"])
    assert code == EXIT_ROW_ERRORS
    rows = read_results(out)
    assert [r["id"] for r in rows] == ["ok-1", "unknown-col", "unit-slip", "ok-1", None, "../evil",
                                      "ok-2"]
    status = [r["status"] for r in rows]
    assert status == ["ok", "error", "error", "error", "error", "error", "ok"]
    err = [r["error"] for r in rows]
    assert err[0] is None and err[6] is None
    assert err[1].startswith("bridge.spann: unknown key 'spann'; did you mean 'span'")
    assert err[2].startswith("bridge.mass_per_length:") and "mass per length" in err[2]
    assert err[3] == "id: 'ok-1' repeats the id of row 2"
    assert err[4] == "id: required field is missing"
    assert err[5].startswith("id: '../evil' contains '/'")
    assert all("\n" not in e for e in err if e)
    # the good rows are what check_bridge gives for them alone (closed form checked independently)
    assert rows[0]["f_1 [Hz]"] == pytest.approx(_f1(20, 1e10, 1e4), rel=1e-12)
    assert rows[6]["f_1 [Hz]"] == pytest.approx(_f1(25, 4.5e10, 1.8e4), rel=1e-12)
    single = flatten(check_bridge(GOOD_DICT), "ok-1")
    assert {k: rows[0][k] for k in single} == single
    assert not notes.exists()
    # the summary page names the errors
    html = (tmp_path / "res.summary.html").read_text(encoding="utf-8")
    assert "repeats the id of row 2" in html and "&lt;" not in html.split("<body>")[0]


def test_notes_are_named_by_id_inside_dir(tmp_path):
    pytest.importorskip("weasyprint")
    inv = _write(tmp_path / "inv.csv", f"{HEADER}\nBR-1,{GOOD}\n../BR-2,{GOOD}\n")
    notes = tmp_path / "notes"
    code = main([str(inv), "-o", str(tmp_path / "r.csv"), "--notes", str(notes), "--workers", "0",
                 "--quiet"])
    assert code == EXIT_ROW_ERRORS
    assert sorted(p.name for p in notes.iterdir()) == ["BR-1.pdf"]
    assert (notes / "BR-1.pdf").read_bytes()[:5] == b"%PDF-"
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "inv.csv", "notes", "r.csv", "r.csv.journal", "r.summary.html"
    ]


def test_defaults_fill_and_cells_override(tmp_path):
    defaults = _write(
        tmp_path / "d.yaml",
        "defaults:\n  bridge:\n    EI: 4.5e7 kN*m^2\n    mass_per_length: 18 t/m\n"
        "  train: {n_axles: 15, spacing: 13.14 m, axle_mass: 17 t}\n  analysis: {confirm: false}\n",
    )
    inv = _write(tmp_path / "i.csv", "id,bridge.span,bridge.EI\nA,25,\nB,30,9e7 kN*m^2\n")
    rows = read_inventory(inv, __import__("calc.batch_io").batch_io.read_defaults(defaults))
    assert rows[0].data["bridge"] == {"span": 25, "EI": "4.5e7 kN*m^2", "mass_per_length": "18 t/m"}
    assert rows[1].data["bridge"]["EI"] == "9e7 kN*m^2"
    out = tmp_path / "r.csv"
    assert main([str(inv), "--defaults", str(defaults), "-o", str(out), "--workers", "0",
                 "--quiet"]) == 0
    r = read_results(out)
    assert r[0]["f_1 [Hz]"] == pytest.approx(_f1(25, 4.5e10, 1.8e4), rel=1e-12)
    assert r[1]["f_1 [Hz]"] == pytest.approx(_f1(30, 9e10, 1.8e4), rel=1e-12)


def test_yaml_inventory_list_and_mapping(tmp_path):
    a = _write(
        tmp_path / "a.yaml",
        "- id: A\n  bridge: {span: 20, EI: 1e10, mass_per_length: 10000}\n"
        "  train: {n_axles: 15, spacing: 6, axle_mass: 20000}\n"
        "- id: B\n  bridge: {span: 20, EI: 1e10}\n",
    )
    rows = read_inventory(a)
    assert [r.id for r in rows] == ["A", "B"] and rows[0].error is None
    b = _write(
        tmp_path / "b.yaml",
        "defaults:\n  train: {n_axles: 15, spacing: 6, axle_mass: 20000}\n"
        "bridges:\n  - {id: A, bridge: {span: 20, EI: 1e10, mass_per_length: 10000}}\n",
    )
    (row,) = read_inventory(b)
    assert row.data["train"]["n_axles"] == 15 and "id" not in row.data


def test_new_model_fields_pass_through(tmp_path):
    """`trains` and `train.name` reach the model unchanged; the model (not the reader) decides."""
    inv = _write(tmp_path / "i.csv", f"{HEADER},trains,train.name\nA,{GOOD},HSLM-A1;HSLM-A4,HSLM-A4\n")
    (row,) = read_inventory(inv)
    assert row.data["trains"] == ["HSLM-A1", "HSLM-A4"]
    assert row.data["train"]["name"] == "HSLM-A4"
    try:
        check_bridge(row.data)
    except InputError as exc:
        expected = str(exc).removeprefix("<input>: ")
    else:
        expected = None
    out = tmp_path / "r.csv"
    main([str(inv), "-o", str(out), "--workers", "0", "--quiet"])
    (r,) = read_results(out)
    assert r["error"] == expected


def test_fail_on_check_exit_status(tmp_path):
    # 8 m reinforced-concrete span under an articulated train at 300 km/h: the sweep finds deck
    # accelerations far above 3.5 m/s^2 (examples/inventory.csv, PK004+879)
    inv = _write(
        tmp_path / "i.csv",
        "id,bridge.span,bridge.EI,bridge.mass_per_length,bridge.damping_ratio,bridge.deck_type,"
        "train.n_axles,train.spacing,train.axle_mass,line.max_speed\n"
        "PK4,8 m,2.8e6 kN*m^2,12 t/m,en1991-2,reinforced_concrete,21,13.14 m,17 t,300 km/h\n",
    )
    out = tmp_path / "r.csv"
    assert main([str(inv), "-o", str(out), "--workers", "0", "--quiet", "--resume"]) == 0
    (r,) = read_results(out)
    assert r["passed"] is False and r["governing_check"] == "deck_acceleration"
    assert r["check.deck_acceleration.utilisation"] > 1
    assert r["check.deck_acceleration.value [m/s^2]"] == pytest.approx(
        3.5 * r["check.deck_acceleration.utilisation"], rel=1e-12
    )
    # the journal has the row: --resume reuses it, and --fail-on-check turns the failure into 1
    assert main([str(inv), "-o", str(out), "--workers", "0", "--quiet", "--resume",
                 "--fail-on-check"]) == EXIT_CHECK_FAILED


# ---------------------------------------------------------------------------------------------
# Results files


def _sample_rows() -> list[dict]:
    d2 = copy.deepcopy(GOOD_DICT)
    d2["line"] = {"max_speed": "300 km/h"}
    rows = [flatten(check_bridge(GOOD_DICT), "A"), flatten(check_bridge(d2), "B")]
    rows.append({"id": "C", "status": "error", "error": 'bridge.span: "quoted", comma'})
    rows.append({"id": None, "status": "error", "error": "id: required field is missing"})
    return rows


def test_csv_and_parquet_round_trip(tmp_path):
    rows = _sample_rows()
    cols = result_columns(rows)
    full = [{c: r.get(c) for c in cols} for r in rows]
    (tmp_path / "r.csv").write_bytes(results_csv(rows, cols))
    assert read_results(tmp_path / "r.csv") == full
    pytest.importorskip("pyarrow")
    (tmp_path / "r.parquet").write_bytes(results_parquet(rows, cols))
    assert read_results(tmp_path / "r.parquet") == full
    # the B row ran the speed-range checks: their columns carry units in the names
    assert full[1]["check.resonance_in_range.value [m/s]"] is not None
    assert isinstance(full[1]["check.applicability.passed"], bool)


def test_cli_parquet_equals_csv(tmp_path):
    pytest.importorskip("pyarrow")
    inv = _write(tmp_path / "i.csv", f"{HEADER}\nA,{GOOD}\nB,25,4.5e10,18000,15,13.14,17000,,false\n")
    for name in ("r.csv", "r.parquet"):
        assert main([str(inv), "-o", str(tmp_path / name), "--workers", "0", "--quiet"]) == 0
    assert read_results(tmp_path / "r.csv") == read_results(tmp_path / "r.parquet")


def test_check_code_is_the_registry_code():
    from calc.checks import CHECKS

    res = check_bridge({**GOOD_DICT, "line": {"max_speed": "300 km/h"}})
    codes = [check_code(c) for c in res.checks]
    registry = [code for code, _ in CHECKS]
    assert codes[0] == "resonance_in_range" and "applicability" in codes
    assert codes == [c for c in registry if c in codes]  # registry order, every code known


# ---------------------------------------------------------------------------------------------
# check_many


def test_check_many_in_order_with_errors_as_values(repo):
    from calc import check_many
    from calc.models import BridgeInput

    bad = copy.deepcopy(GOOD_DICT)
    bad["bridge"]["span"] = "20 kg"
    path = repo / "examples" / "table1_N15_lm06_b015.yaml"
    model = BridgeInput.model_validate({**GOOD_DICT, "bridge": {**GOOD_DICT["bridge"], "span": 21}})
    inputs = [GOOD_DICT, bad, path, model, tmp_missing := repo / "no-such.yaml"]
    got = check_many(inputs, confirm=False, workers=2)
    assert len(got) == 5
    assert got[0] == check_bridge(GOOD_DICT, confirm=False)
    assert isinstance(got[1], InputError)
    with pytest.raises(InputError) as exc:
        check_bridge(bad, confirm=False)
    assert str(got[1]) == str(exc.value)
    assert got[2] == check_bridge(path, confirm=False)
    assert got[3] == check_bridge(model, confirm=False)
    assert isinstance(got[4], InputError) and str(tmp_missing) in str(got[4])


# ---------------------------------------------------------------------------------------------
# Usage errors: one line, exit 2, nothing written


@pytest.mark.parametrize(
    ("files", "args", "message"),
    [
        ({}, ["missing.csv", "-o", "r.csv"], "missing.csv: no such file"),
        ({"i.csv": f"{HEADER}\nA,{GOOD}\n"}, ["i.csv", "-o", "r.xlsx"], "RESULTS must end in"),
        ({"i.csv": f"{HEADER}\nA,{GOOD}\n"}, ["i.csv", "-o", "nodir/r.csv"], "does not exist"),
        ({"i.csv": "bridge.span\n20\n"}, ["i.csv", "-o", "r.csv"], "no 'id' column"),
        ({"i.csv": f"{HEADER}\nA,{GOOD}\n"}, ["i.csv", "-o", "i.csv"], "not overwritten"),
        ({"i.csv": "id,bridge.span,bridge.span\n"}, ["i.csv", "-o", "r.csv"], "appears twice"),
        ({"i.csv": "id,bridge,bridge.span\n"}, ["i.csv", "-o", "r.csv"], "overlap"),
        ({"i.csv": "id,bridge span\n"}, ["i.csv", "-o", "r.csv"], "not a dotted input path"),
        ({"i.csv": "id\n"}, ["i.csv", "-o", "r.csv"], "has no bridges"),
        ({"i.txt": "x"}, ["i.txt", "-o", "r.csv"], "must be .csv, .yaml"),
        ({"i.yaml": "a: [1\n"}, ["i.yaml", "-o", "r.csv"], "invalid YAML"),
        ({"i.csv": f"{HEADER}\nA,{GOOD}\n"}, ["i.csv", "-o", "r.csv", "--workers", "-1"],
         "--workers"),
        ({"i.csv": f"{HEADER}\nA,{GOOD}\n"}, ["i.csv", "-o", "r.csv", "--scheduler", "nowhere"],
         "--scheduler"),
    ],
)
def test_usage_errors(tmp_path, files, args, message):
    for name, text in files.items():
        _write(tmp_path / name, text)
    before = sorted(p.name for p in tmp_path.iterdir())
    env_path = str(Path(__file__).resolve().parents[1])
    proc = subprocess.run(
        [sys.executable, "-m", "calc.batch", *args],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=60,
        env={"PYTHONPATH": env_path, "PATH": "/usr/bin:/bin"},
    )
    assert proc.returncode == EXIT_USAGE
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_import_calc_does_not_load_batch_engines():
    code = (
        "import calc, sys; assert callable(calc.check_many);"
        "print(sorted(m for m in ('scipy','numba','matplotlib','weasyprint','pint','dask',"
        "'distributed','pyarrow') if m in sys.modules))"
    )
    env_path = str(Path(__file__).resolve().parents[1])
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                         env={"PYTHONPATH": env_path, "PATH": "/usr/bin:/bin"}, check=True)
    assert out.stdout.strip() == "[]"

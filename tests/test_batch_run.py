"""Batch runs, the engine part: Table 1 as a batch, SIGKILL and --resume, Dask LocalCluster.

Expected values: ``check_bridge`` on each input alone (the batch must equal it column by column)
and the paper's Table 1 (Afghani Khoraskani et al. 2016, alpha from the spectra, +/- 0.010).
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from calc import check_bridge
from calc.batch import main, read_results
from calc.batch_engine import flatten

REPO = Path(__file__).resolve().parents[1]
TABLE1_ALPHA = {  # (N, l_m/l, beta) -> alpha from the spectra, [AK2016] Table 1
    (15, 0.3, 0.10): 0.884, (15, 0.3, 0.15): 0.831, (15, 0.3, 0.20): 0.785,
    (15, 0.6, 0.10): 0.921, (15, 0.6, 0.15): 0.889, (15, 0.6, 0.20): 0.851,
    (25, 0.3, 0.10): 0.874, (25, 0.3, 0.15): 0.824, (25, 0.3, 0.20): 0.775,
}


def _table1_inputs() -> list[tuple[str, dict, tuple[int, float, float]]]:
    out = []
    for p in sorted((REPO / "examples").glob("table1_N*_lm*_b*.yaml")):
        m = re.fullmatch(r"table1_N(\d+)_lm(\d+)_b(\d+)", p.stem)
        key = (int(m[1]), int(m[2]) / 10, int(m[3]) / 100)
        out.append((p.stem, yaml.safe_load(p.read_text(encoding="utf-8")), key))
    return out


def test_table1_batch_equals_nine_single_calls(tmp_path):
    cases = _table1_inputs()
    assert len(cases) == 9
    inv = tmp_path / "table1.yaml"
    inv.write_text(yaml.safe_dump([{"id": name, **data} for name, data, _ in cases]))
    out = tmp_path / "r.csv"
    assert main([str(inv), "-o", str(out), "--workers", "2", "--quiet"]) == 0
    rows = read_results(out)
    assert [r["id"] for r in rows] == [name for name, _, _ in cases]
    for row, (name, data, key) in zip(rows, cases, strict=True):
        res = check_bridge(data)
        expected = flatten(res, name)
        assert {k: row[k] for k in expected} == expected, name  # every column, exactly
        assert set(row) - set(expected) <= {k for k, v in row.items() if v is None}
        assert row["f_1 [Hz]"] == res.f_1 and row["alpha_true"] == res.confirmation.alpha_true
        assert abs(row["alpha_true"] - TABLE1_ALPHA[key]) <= 0.010, name


def _inventory(path: Path, n: int, span_of=lambda i: 16.0 + i) -> Path:
    lines = ["id,bridge.span,bridge.EI,bridge.mass_per_length,train.n_axles,train.spacing,"
             "train.axle_mass"]
    for i in range(n):
        lines.append(f"B{i:02d},{span_of(i):g},1e10,10000,15,6,20000")
    path.write_text("\n".join(lines) + "\n")
    return path


def _journal_lines(path: Path) -> list[dict]:
    if not path.exists():
        return []
    out = []
    for line in path.read_text().splitlines():
        try:
            out.append(json.loads(line))
        except ValueError:
            pass
    return out


def test_sigkill_then_resume_gives_one_row_per_id(tmp_path, capsys):
    n = 8
    inv = _inventory(tmp_path / "inv.csv", n)
    out = tmp_path / "r.csv"
    journal = tmp_path / "r.csv.journal"
    env = dict(os.environ, PYTHONPATH=str(REPO))
    proc = subprocess.Popen(
        [sys.executable, "-m", "calc.batch", str(inv), "-o", str(out), "--workers", "1",
         "--quiet"],
        cwd=tmp_path, env=env, start_new_session=True,
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 240
        while len(_journal_lines(journal)) < 2 and proc.poll() is None:
            assert time.monotonic() < deadline, "no journal rows appeared"
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the whole run: parent and pool workers
        proc.wait(timeout=30)
    done = _journal_lines(journal)
    if len(done) >= n:
        pytest.skip("the batch finished before it could be killed")
    assert not out.exists(), "RESULTS is written only at the end"
    assert not list(tmp_path.glob(".r.csv.*.tmp"))
    # change one finished row's input: --resume must re-check it, and reuse the others
    changed = done[0]["id"]
    i = int(changed[1:])
    lines = [
        f"{changed},{30 + i:g},1e10,10000,15,6,20000" if ln.startswith(f"{changed},") else ln
        for ln in inv.read_text().splitlines()
    ]
    inv.write_text("\n".join(lines) + "\n")
    assert main([str(inv), "-o", str(out), "--workers", "1", "--resume"]) == 0
    summary = capsys.readouterr().out
    m = re.search(r"checked now (\d+), from the journal (\d+)", summary)
    assert m is not None and int(m[2]) == len(done) - 1 and int(m[1]) == n - len(done) + 1
    rows = read_results(out)
    assert [r["id"] for r in rows] == [f"B{i:02d}" for i in range(n)]
    assert all(r["status"] == "ok" for r in rows)
    ch = next(r for r in rows if r["id"] == changed)
    expected = flatten(
        check_bridge(
            {"bridge": {"span": 30.0 + i, "EI": 1e10, "mass_per_length": 10000},
             "train": {"n_axles": 15, "spacing": 6, "axle_mass": 20000}}
        ),
        changed,
    )
    assert {k: ch[k] for k in expected} == expected


def test_dask_local_cluster_equals_process_pool(tmp_path):
    pytest.importorskip("distributed")
    inv = tmp_path / "inv.csv"
    inv.write_text(
        "id,bridge.span,bridge.EI,bridge.mass_per_length,train.n_axles,train.spacing,"
        "train.axle_mass,line.max_speed,analysis.confirm\n"
        "A,20,1e10,10000,15,6,20000,,true\n"
        "B,25 m,4.5e7 kN*m^2,18 t/m,15,13.14 m,17 t,300 km/h,false\n"
        "C,25 kg,4.5e7 kN*m^2,18 t/m,15,13.14 m,17 t,300 km/h,false\n"
        "D,12,2e9,10000,25,6,20000,250 km/h,false\n"
    )
    pool, dask = tmp_path / "pool.csv", tmp_path / "dask.csv"
    assert main([str(inv), "-o", str(pool), "--workers", "2", "--quiet"]) == 4
    t0 = time.monotonic()
    assert main([str(inv), "-o", str(dask), "--scheduler", "local", "--workers", "2",
                 "--quiet"]) == 4
    assert time.monotonic() - t0 < 240
    a, b = read_results(pool), read_results(dask)
    assert a == b
    assert [r["status"] for r in a] == ["ok", "ok", "error", "ok"]
    assert a[0]["alpha_true"] is not None

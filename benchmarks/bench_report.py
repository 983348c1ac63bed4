"""Benchmark: CLI cold start to PDF note for the default example (target <= 5 s wall time).

Runs ``python -m calc.cli examples/default.yaml -o <tmp>/note.pdf`` in a fresh interpreter a few
times and prints the wall times; then, in-process, splits one note into its stages (check,
HTML with formulas and figures, PDF) so a regression can be located.

Usage: python benchmarks/bench_report.py [--runs N] [--no-confirm]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "default.yaml"
TARGET_S = 5.0


def cold_cli(out_dir: Path, no_confirm: bool) -> float:
    pdf = out_dir / "note.pdf"
    cmd = [sys.executable, "-m", "calc.cli", str(EXAMPLE), "-o", str(pdf)]
    if no_confirm:
        cmd.append("--no-confirm")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    t0 = time.perf_counter()
    subprocess.run(
        cmd, check=True, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    dt = time.perf_counter() - t0
    if not pdf.read_bytes().startswith(b"%PDF-"):
        raise SystemExit("the CLI wrote no PDF")
    return dt


def stages(no_confirm: bool) -> dict[str, float]:
    sys.path.insert(0, str(ROOT))
    out: dict[str, float] = {}
    t0 = time.perf_counter()
    from calc import check_bridge

    res = check_bridge(EXAMPLE, confirm=False if no_confirm else None)
    out["check_bridge"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    from calc.report import render_html, render_pdf

    out["import calc.report"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    html = render_html(res)
    out["render_html (formulas, figures)"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    pdf = render_pdf(html)
    out["render_pdf (WeasyPrint)"] = time.perf_counter() - t0
    out["pdf size [MB]"] = len(pdf) / 1e6
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--no-confirm", action="store_true", help="closed form only (no sweep)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        times = [cold_cli(Path(tmp), args.no_confirm) for _ in range(args.runs)]
    best, med = min(times), statistics.median(times)
    print(
        f"CLI cold start to PDF ({EXAMPLE.name}{', --no-confirm' if args.no_confirm else ''}):"
        f" best {best:.2f} s, median {med:.2f} s over {args.runs} runs"
        f" (target <= {TARGET_S:.0f} s: {'met' if best <= TARGET_S else 'NOT met'})"
    )
    print("in-process stages (one warm-ish run):")
    for name, v in stages(args.no_confirm).items():
        unit = "" if "size" in name else " s"
        print(f"  {name:<34} {v:6.2f}{unit}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

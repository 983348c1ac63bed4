"""Benchmark: CLI cold start to PDF note for the default example, this tree against a base commit.

Both trees run side by side in one invocation: the base ref is exported with ``git archive``
into a temporary directory, and every repetition runs the base and then this tree, each in a
fresh interpreter with PYTHONPATH pointing at its tree. Reported are the median wall times and
their ratio, for

* the CLI (``python -m calc.cli examples/default.yaml -o note.pdf``; target <= 5 s), and
* the stages of one note in a fresh interpreter: check_bridge, render_html (imports of
  matplotlib and ziamath, formulas, figures; the PDF's variant of the HTML where the tree has
  one), render_pdf (import of WeasyPrint, layout, drawing).

"Cold" means a new interpreter: imports and first-use costs are included, but numba's on-disk
cache is warm (one untimed run per tree first compiles the kernels into its ``__pycache__``).
The machine may be shared: the spread [min-max] of the runs is printed with each median, base
and new alternate so that a load change hits both, and CPU times (user + system of the child
process; less sensitive to other load than wall time) are printed beside the wall times.

Usage: python benchmarks/bench_report.py [--base REF] [--runs N] [--no-confirm] [--new-only]
                                        [--cli-only]

``--cli-only`` times the CLI runs only (no stage runs): more repetitions in the same time on a
shared machine. The stage runs are sequential in one thread; only the CLI overlaps the note's
preparation with the sweep (:mod:`calc.report.prewarm`), so the CLI column shows that gain.

REF defaults to the merge-base of HEAD with ``main`` (or HEAD~1 when that is HEAD itself).
"""

from __future__ import annotations

import argparse
import io
import json
import os
import resource
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE_REL = Path("examples") / "default.yaml"
TARGET_S = 5.0

_STAGES = r"""
import json, sys, time
clock = time.process_time if sys.argv[3] == "cpu" else time.perf_counter
t0 = clock()
from calc import check_bridge
res = check_bridge(sys.argv[1], confirm=False if sys.argv[2] == "1" else None)
t1 = clock()
import inspect
from calc.report import render_html, render_pdf
# the HTML the PDF is made from (trees with a PDF variant of it: formulas as font glyphs)
pdf_variant = "for_pdf" in inspect.signature(render_html).parameters
html = render_html(res, for_pdf=True) if pdf_variant else render_html(res)
t2 = clock()
pdf = render_pdf(html)
t3 = clock()
assert pdf.startswith(b"%PDF-")
print(json.dumps({"check_bridge": t1 - t0, "render_html": t2 - t1, "render_pdf": t3 - t2,
                  "note": t3 - t1, "pdf_MB": len(pdf) / 1e6}))
"""


def _git(*args: str) -> str:
    out = subprocess.run(["git", "-C", str(ROOT), *args], check=True, capture_output=True)
    return out.stdout.decode().strip()


def default_base() -> str:
    """The merge-base of HEAD with main, or HEAD~1 when HEAD is on main."""
    head = _git("rev-parse", "HEAD")
    try:
        base = _git("merge-base", "HEAD", "main")
    except subprocess.CalledProcessError:
        base = head
    return _git("rev-parse", "HEAD~1") if base == head else base


def export(ref: str, dest: Path) -> Path:
    """The tree of ``ref`` extracted into ``dest`` (no .git)."""
    data = subprocess.run(
        ["git", "-C", str(ROOT), "archive", "--format=tar", ref], check=True, capture_output=True
    ).stdout
    with tarfile.open(fileobj=io.BytesIO(data)) as tar:
        tar.extractall(dest, filter="data")
    return dest


def _env(tree: Path) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(tree), "SOURCE_DATE_EPOCH": "1700000000"}


def _child_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def cold_cli(tree: Path, out_dir: Path, no_confirm: bool) -> tuple[float, float]:
    """Wall and CPU time [s] of one CLI run from ``tree`` in a fresh interpreter."""
    pdf = out_dir / "note.pdf"
    if pdf.exists():
        pdf.unlink()
    cmd = [sys.executable, "-m", "calc.cli", str(tree / EXAMPLE_REL), "-o", str(pdf)]
    if no_confirm:
        cmd.append("--no-confirm")
    c0, t0 = _child_cpu(), time.perf_counter()
    subprocess.run(
        cmd, check=True, cwd=tree, env=_env(tree), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    dt, dc = time.perf_counter() - t0, _child_cpu() - c0
    if not pdf.read_bytes().startswith(b"%PDF-"):
        raise SystemExit(f"the CLI of {tree} wrote no PDF")
    return dt, dc


def cold_stages(tree: Path, no_confirm: bool, clock: str) -> dict[str, float]:
    """Stage times [s] (clock "wall" or "cpu") of one note from ``tree`` in a fresh interpreter."""
    cmd = [sys.executable, "-c", _STAGES, str(tree / EXAMPLE_REL), "1" if no_confirm else "0"]
    cmd.append(clock)
    out = subprocess.run(cmd, check=True, cwd=tree, env=_env(tree), capture_output=True)
    return json.loads(out.stdout.decode().strip().splitlines()[-1])


def _fmt(xs: list[float]) -> str:
    if not xs:
        return "-"
    return f"{statistics.median(xs):5.2f} [{min(xs):.2f}-{max(xs):.2f}]"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default=None, help="git ref to compare with (default: see above)")
    ap.add_argument("--runs", type=int, default=3, help="repetitions per tree (median reported)")
    ap.add_argument("--no-confirm", action="store_true", help="closed form only (no sweep)")
    ap.add_argument("--new-only", action="store_true", help="time this tree only")
    ap.add_argument("--cli-only", action="store_true", help="time the CLI runs only")
    args = ap.parse_args()

    trees: dict[str, Path] = {}
    with tempfile.TemporaryDirectory(prefix="bench-report-") as tmp:
        tmp_path = Path(tmp)
        if not args.new_only:
            ref = args.base or default_base()
            label = f"base {_git('rev-parse', '--short', ref)}"
            trees[label] = export(ref, tmp_path / "base")
        trees[f"new  {_git('rev-parse', '--short', 'HEAD')}+tree"] = ROOT
        out_dir = tmp_path / "out"
        out_dir.mkdir()
        for tree in trees.values():  # untimed: fills numba's cache and the OS file cache
            cold_cli(tree, out_dir, args.no_confirm)
        cli: dict[str, list[tuple[float, float]]] = {k: [] for k in trees}
        stages: dict[str, dict[str, list[dict[str, float]]]] = {
            k: {"wall": [], "cpu": []} for k in trees
        }
        for _ in range(args.runs):
            for name, tree in trees.items():
                cli[name].append(cold_cli(tree, out_dir, args.no_confirm))
                for clock in () if args.cli_only else ("wall", "cpu"):
                    stages[name][clock].append(cold_stages(tree, args.no_confirm, clock))

    what = f"{EXAMPLE_REL.name}{', --no-confirm' if args.no_confirm else ''}"
    print(
        f"cold runs (fresh interpreter each, numba cache warm), {what};"
        f" median [min-max] of {args.runs} runs per tree, seconds"
    )
    keys = ["check_bridge", "render_html", "render_pdf", "note"]
    med = statistics.median
    for clock in ("wall", "cpu"):
        print(f"{clock} time:")
        print(f"  {'tree':<20} {'CLI to PDF':>17}" + "".join(f" {k:>17}" for k in keys))
        for name in trees:
            runs = stages[name][clock]
            cli_x = [c[0 if clock == "wall" else 1] for c in cli[name]]
            cols = [_fmt([r[k] for r in runs]) for k in keys]
            print(f"  {name:<20} {_fmt(cli_x):>17}" + "".join(f" {c:>17}" for c in cols))
        names = list(trees)
        if len(names) == 2:
            b, n = names
            i = 0 if clock == "wall" else 1
            r_cli = med([c[i] for c in cli[b]]) / med([c[i] for c in cli[n]])
            line = f"  speed-up base/new: CLI {r_cli:.2f}x"
            if stages[b][clock] and stages[n][clock]:
                r_note = med([r["note"] for r in stages[b][clock]]) / med(
                    [r["note"] for r in stages[n][clock]]
                )
                line += f", note (render_html + render_pdf) {r_note:.2f}x"
            print(line)
    new = list(trees)[-1]
    best = min(c[0] for c in cli[new])
    pdf = f"; PDF {stages[new]['wall'][-1]['pdf_MB']:.2f} MB" if stages[new]["wall"] else ""
    print(
        f"new CLI best wall {best:.2f} s (target <= {TARGET_S:.0f} s: "
        f"{'met' if best <= TARGET_S else 'NOT met'}){pdf}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

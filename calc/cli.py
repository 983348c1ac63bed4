"""Command line: ``bridge-check [INPUT.yaml] [--json] [-o note.pdf] [--html note.html]``.

Exit status: 0 success, 1 a design check failed (only with --fail-on-check), 2 invalid input or
usage, 3 the note could not be written. Errors are one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

from calc._version import __version__
from calc.inputs import InputError
from calc.resources import default_example, template_input

EXIT_OK, EXIT_CHECK_FAILED, EXIT_INPUT, EXIT_NOTE_FAILED = 0, 1, 2, 3
DEFAULT_NOTE = "bridge-check-note.pdf"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_INPUT, f"{self.prog}: error: {message}\n")


def _main_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="bridge-check",
        description=(
            "Resonance speed of a simply supported railway span crossed by a train of equal"
            " moving masses (Afghani Khoraskani et al. 2016, Eq. 26), confirmed by a coupled"
            " moving-mass speed sweep, with an engineering note. Without INPUT the embedded"
            " default example is checked and its note written to " + DEFAULT_NOTE + "."
        ),
        epilog=(
            "other commands:  bridge-check schema   print the JSON Schema of the input\n"
            "                 bridge-check init [PATH]   write a commented template input\n"
            "exit status: 0 ok, 1 a check failed (--fail-on-check), 2 invalid input,"
            " 3 note not written"
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("input", nargs="?", help="YAML input file (default: the embedded example)")
    p.add_argument("--json", action="store_true", help="print the CheckResult as JSON to stdout")
    p.add_argument("-o", "--output", metavar="PDF", help="write the engineering note (PDF)")
    p.add_argument("--html", metavar="HTML", help="also write the note as standalone HTML")
    p.add_argument(
        "--no-confirm", action="store_true", help="skip the numerical sweep (closed form only)"
    )
    p.add_argument(
        "--fail-on-check", action="store_true", help="exit 1 when any design check fails"
    )
    p.add_argument("--version", action="version", version=f"bridge-check {__version__}")
    return p


def _fail(msg: str, code: int = EXIT_INPUT) -> int:
    print(f"bridge-check: {msg}", file=sys.stderr)
    return code


def _progress_printer():  # type: ignore[no-untyped-def]
    if not sys.stderr.isatty():
        return None

    def show(frac: float, what: str) -> None:
        n = int(30 * frac)
        sys.stderr.write(f"\r[{'#' * n}{'.' * (30 - n)}] {100 * frac:5.1f} %  {what:<32}")
        if frac >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show


def summary(res) -> str:  # type: ignore[no-untyped-def]
    """A readable plain-text summary of a CheckResult."""
    b, tr = res.input.bridge, res.input.train
    lines = [
        f"bridge-check {res.version} - {res.input.report.title or 'resonance check'}",
        f"  span l = {b.span:g} m, EI = {b.EI:.4g} N m^2, rhoA = {b.mass_per_length:.4g} kg/m,"
        f" zeta = {b.damping_ratio:g}",
        f"  train: N = {tr.n_axles} masses of M = {tr.axle_mass:.4g} kg at l_m = {tr.spacing:g} m",
        f"  f_1 = {res.f_1:.4f} Hz (omega_1 = {res.omega_1:.4f} rad/s)",
        f"  beta = {res.beta:.4f}, k = {res.k}, alpha (Eq. 25) = {res.alpha:.4f},"
        f" alpha-bar = {res.alpha_mean:.4f}",
        "  j   v_p [km/h]  v_res Eq.26 [km/h]  v_res alpha-bar [km/h]  |cos(pi j l/l_m)|",
    ]
    for h in res.harmonics:
        flag = "  suppressed" if h.cancelled else ""
        gov = "  <- governs" if h.j == res.governing_harmonic else ""
        lines.append(
            f"  {h.j:<3} {h.v_p_kmh:11.1f}  {h.v_res_kmh:18.1f}  {h.v_res_mean_kmh:22.1f}"
            f"  {h.cancellation:17.3f}{flag}{gov}"
        )
    c = res.confirmation
    if c is not None:
        lines.append(
            f"  sweep: v_true = {c.v_true:.3f} m/s ({c.v_true_kmh:.1f} km/h), alpha_true ="
            f" {c.alpha_true:.4f}, DAF = {c.daf_true:.3f}; Eq. 26 error {c.err_eq26_pct:+.2f} %,"
            f" alpha-bar error {c.err_mean_pct:+.2f} %"
        )
        cv = c.convergence
        lines.append(
            f"  convergence: dt/2 changes DAF {cv.daf_change_dt_pct:.3f} %, alpha"
            f" {cv.alpha_change_dt_pct:.3f} %; +2 modes changes DAF {cv.daf_change_modes_pct:.3f}"
            f" %, alpha {cv.alpha_change_modes_pct:.3f} % ->"
            f" {'converged' if cv.converged else 'NOT converged'}"
        )
    else:
        lines.append("  sweep: not run (closed form only)")
    for ch in res.checks:
        lines.append(f"  check {ch.status:<4} {ch.name}: {ch.note}")
    if res.passed is not None:
        failed = [c.name for c in res.checks if not c.informative and not c.passed]
        lines.append(
            "  verdict: PASS - all verifications pass"
            if res.passed
            else f"  verdict: FAIL - {', '.join(failed)}"
        )
    for w in res.warnings:
        lines.append(f"  warning [{w.code}]: {w.message}")
    return "\n".join(lines)


def _cmd_schema(argv: Sequence[str]) -> int:
    from calc.models import BridgeInput

    if argv:
        return _fail("schema takes no arguments")
    schema = BridgeInput.model_json_schema(mode="validation")
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "bridge-check input"
    print(json.dumps(schema, indent=2))
    return EXIT_OK


def _write_atomic(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent or Path("."), prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _cmd_init(argv: Sequence[str]) -> int:
    if len(argv) > 1:
        return _fail("init takes at most one PATH")
    if not argv or argv[0] == "-":
        sys.stdout.write(template_input())
        return EXIT_OK
    path = Path(argv[0])
    if path.exists():
        return _fail(f"{path}: exists already; not overwritten")
    if not path.parent.exists():
        return _fail(f"{path}: directory {path.parent} does not exist")
    _write_atomic(path, template_input())
    print(f"wrote {path}", file=sys.stderr)
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "schema":
        return _cmd_schema(argv[1:])
    if argv and argv[0] == "init":
        return _cmd_init(argv[1:])
    args = _main_parser().parse_args(argv)

    from calc.api import check_bridge

    src = Path(args.input) if args.input else default_example()
    out = args.output
    if args.input is None and out is None and not args.json:
        out = DEFAULT_NOTE
    for target in (out, args.html):
        if target is not None and not Path(target).parent.exists():
            return _fail(f"{target}: directory {Path(target).parent} does not exist")
    try:
        res = check_bridge(
            src,
            confirm=False if args.no_confirm else None,
            progress=None if args.json else _progress_printer(),
        )
    except InputError as exc:
        return _fail(str(exc))
    if args.json:
        print(res.model_dump_json(indent=2))
    else:
        print(summary(res))
    if out is not None or args.html is not None:
        try:
            from calc.report import NoteError, write_note
        except ImportError as exc:  # the report dependencies are not importable
            return _fail(f"cannot write the note: {exc}", EXIT_NOTE_FAILED)
        try:
            write_note(
                res,
                pdf_path=Path(out) if out else None,
                html_path=Path(args.html) if args.html else None,
            )
        except (NoteError, OSError) as exc:
            return _fail(f"cannot write the note: {exc}", EXIT_NOTE_FAILED)
        for target in (out, args.html):
            if target:
                print(f"wrote {target}", file=sys.stderr)
    if args.fail_on_check and res.passed is False:
        return EXIT_CHECK_FAILED
    return EXIT_OK


if __name__ == "__main__":
    raise SystemExit(main())

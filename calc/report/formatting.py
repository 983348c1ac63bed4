"""Number and unit formatting of the engineering note.

One place for the formats the note promises, so that tests can build the expected strings with
the same functions:

- speeds: ``fmt_ms`` -> 2 decimals [m/s], ``fmt_kmh`` -> 1 decimal [km/h];
- modification factors (alpha, alpha-bar, alpha_true): 3 decimals, as the paper's Table 1;
- DAF: 2 decimals; errors and changes in percent: 2 decimals;
- input values: as given, up to 6 significant figures (``fmt_input``);
- any other quantity: 4 significant figures (``fmt_sig``), with an exponent outside 1e-3..1e5.
"""

from __future__ import annotations

import math

from calc.formulas import latex_number
from calc.formulas import sig_parts as _sig_parts

__all__ = [
    "fmt_alpha",
    "fmt_daf",
    "fmt_fixed",
    "fmt_input",
    "fmt_kmh",
    "fmt_ms",
    "fmt_pct",
    "fmt_sig",
    "latex_number",
    "latex_unit",
]

_DASH = "\u2013"  # printed for a missing value (None or not finite)
_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _bad(x: object) -> bool:
    return x is None or not isinstance(x, (int, float)) or not math.isfinite(float(x))


def fmt_fixed(x: float | None, decimals: int) -> str:
    """``x`` with a fixed number of decimals; an en dash for None/NaN/inf."""
    if _bad(x):
        return _DASH
    s = f"{float(x):.{decimals}f}"
    return "0" + s[2:] if s.startswith("-0") and float(s) == 0.0 else s


def fmt_ms(v: float | None) -> str:
    """Speed [m/s] with 2 decimals."""
    return fmt_fixed(v, 2)


def fmt_kmh(v_ms: float | None) -> str:
    """Speed given in m/s, printed in km/h with 1 decimal."""
    return _DASH if _bad(v_ms) else fmt_fixed(float(v_ms) * 3.6, 1)


def fmt_alpha(a: float | None) -> str:
    """Modification factor [-] with 3 decimals (paper Table 1 style)."""
    return fmt_fixed(a, 3)


def fmt_daf(d: float | None) -> str:
    """Dynamic amplification factor [-] with 2 decimals."""
    return fmt_fixed(d, 2)


def fmt_pct(p: float | None) -> str:
    """Percentage with 2 decimals (no % sign)."""
    return fmt_fixed(p, 2)


def fmt_sig(x: float | None, sig: int = 4) -> str:
    """``x`` with ``sig`` significant figures, plain text; outside 1e-3..1e5 as ``4.500×10¹⁰``.

    Integers (and integral floats below 1e5, such as a count stored as float) print without
    decimals."""
    if _bad(x):
        return _DASH
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, int) or (float(x).is_integer() and abs(x) < 1e5):
        return str(int(x))
    mant, exp = _sig_parts(float(x), sig)
    return mant if exp is None else f"{mant}\u00d710{str(exp).translate(_SUPERSCRIPT)}"


def fmt_input(x: float | None) -> str:
    """An input value as given: up to 6 significant figures, no trailing zeros."""
    if _bad(x):
        return _DASH
    if isinstance(x, int) or (float(x).is_integer() and abs(x) < 1e6):
        return str(int(x))
    e = math.floor(math.log10(abs(float(x))))
    if -3 <= e < 6:
        return f"{float(x):.6g}"
    mant, exp = f"{float(x):.5e}".split("e")
    mant = mant.rstrip("0").rstrip(".")
    return f"{mant}\u00d710{str(int(exp)).translate(_SUPERSCRIPT)}"


def latex_unit(unit: str | None) -> str:
    r"""LaTeX of a unit string such as ``"rad/s"``, ``"N m^2"``, ``"kg/m"``, ``"km/h"``.

    Factors separated by spaces or ``*`` get a thin space, ``^n`` becomes a superscript; ``""``,
    ``"-"`` and ``None`` (dimensionless) give ``""``. Only letters, digits, ``/``, ``^``, ``-``,
    ``%`` and spaces are accepted, so a unit can never inject LaTeX commands.
    """
    if unit is None:
        return ""
    u = unit.strip()
    if u in ("", "-", "1"):
        return ""
    if u == "%":
        return r"\,\%"
    allowed = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789/^-* ·.")
    if any(ch not in allowed for ch in u):
        raise ValueError(f"unsupported character in unit {unit!r}")
    factors = [f for f in u.replace("*", " ").replace("·", " ").replace(".", " ").split() if f]
    out = []
    for f in factors:
        # each factor may be e.g. "m^2", "rad/s", "m/s^2"
        pieces = []
        for i, part in enumerate(f.split("/")):
            base, _, power = part.partition("^")
            t = rf"\mathrm{{{base}}}" if base else ""
            if power:
                t += f"^{{{power}}}"
            pieces.append(t if i == 0 else "/" + t)
        out.append("".join(pieces))
    return r"\," + r"\,".join(out)

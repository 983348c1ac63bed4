"""Unit handling at the input boundary: numbers are SI, strings may carry a unit.

``"25 m"``, ``"17 t"``, ``"350 km/h"``, ``"2.4e7 kN*m^2"`` and ``"15 t/m"`` are converted to SI
with pint; a string of the wrong dimension is an error naming the expected one. pint is imported
only when a string with a unit is met, so ``import calc`` stays light.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import Any

# A quantity string is a number followed by a unit expression: unit names joined by spaces, '*'
# or '/', each with an optional power ('^2', '**-1'), one level of parentheses allowed. pint on
# its own is too lenient for an input file: it drops characters it cannot tokenise ('25 m?',
# '25 m#x'), multiplies juxtaposed numbers ('2 3 m' = 6 m, '25 m 3' = 75 m) and reads a bare unit
# as one of it ('m' = 1 m). Such strings are rejected here before pint sees them.
_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_ATOM = r"[A-Za-z_\u00b0\u00b5\u03bc\u03a9]+"
_POW = r"(?:\s*(?:\^|\*\*)\s*[-+]?\d+(?:\.\d+)?)?"
_FACTOR = (
    rf"(?:{_ATOM}{_POW}|\(\s*{_ATOM}{_POW}(?:\s*[*/]\s*{_ATOM}{_POW}|\s+{_ATOM}{_POW})*\s*\){_POW})"
)
_QUANTITY = re.compile(rf"\s*{_NUM}\s*{_FACTOR}(?:\s*[*/]\s*{_FACTOR}|\s+{_FACTOR})*\s*")


@lru_cache(maxsize=1)
def _registry() -> Any:
    import pint

    return pint.UnitRegistry()


# kind -> (pint dimensionality string, SI unit, example)
DIMENSIONS: dict[str, tuple[str, str, str]] = {
    "length": ("[length]", "m", "25 m"),
    "mass": ("[mass]", "kg", "17 t"),
    "speed": ("[length] / [time]", "m/s", "350 km/h"),
    "flexural_rigidity": ("[mass] * [length] ** 3 / [time] ** 2", "N*m^2", "2.4e7 kN*m^2"),
    "mass_per_length": ("[mass] / [length]", "kg/m", "15 t/m"),
    "force": ("[mass] * [length] / [time] ** 2", "N", "170 kN"),
    "stiffness": ("[mass] / [time] ** 2", "N/m", "1.5e5 kN/m"),
    "damping_coefficient": ("[mass] / [time]", "N*s/m", "20 kN*s/m"),
    "acceleration": ("[length] / [time] ** 2", "m/s^2", "3.5 m/s^2"),
}


def to_si(value: Any, kind: str) -> float:
    """Convert a number (already SI) or a quantity string to a float in the SI unit of ``kind``.

    Raises ValueError with a message suitable for the one-line input error.
    """
    dim, si, example = DIMENSIONS[kind]
    if isinstance(value, bool):
        raise ValueError(f"expected a number or a {kind.replace('_', ' ')} such as '{example}'")
    if isinstance(value, (int, float)):
        try:
            return float(value)
        except OverflowError:  # an integer literal beyond the float range
            raise ValueError("the integer is beyond the range of a float (about 1.8e308)") from None
    if not isinstance(value, str):
        raise ValueError(
            f"expected a number or a {kind.replace('_', ' ')} such as '{example}',"
            f" got {type(value).__name__}"
        )
    text = value.strip()
    try:
        return float(text)
    except ValueError:
        pass
    if not _QUANTITY.fullmatch(text):
        raise ValueError(f"'{value}' is not a number or a quantity with a unit (e.g. '{example}')")
    ureg = _registry()
    try:
        q = ureg.Quantity(text)
    except Exception:
        raise ValueError(
            f"'{value}' is not a number or a quantity with a unit (e.g. '{example}')"
        ) from None
    if not hasattr(q, "to") or isinstance(q.magnitude, complex):
        raise ValueError(f"'{value}' is not a number or a quantity with a unit (e.g. '{example}')")
    if q.dimensionless:
        raise ValueError(f"'{value}' has no unit; give {si} or a unit such as '{example}'")
    want = ureg.get_dimensionality(dim)
    if q.dimensionality != want:
        raise ValueError(
            f"'{value}' is a {q.dimensionality} quantity, expected a {kind.replace('_', ' ')}"
            f" {want} (e.g. '{example}')"
        )
    mag = float(q.to(si).magnitude)
    if not math.isfinite(mag):
        raise ValueError(f"'{value}' is not a finite number")
    return mag

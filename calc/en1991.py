"""EN 1991-2 / EN 1990 Annex A2 values used by the design checks, one function per rule.

Units: span L in m, damping in fractions of critical (the code's tables give %; the functions
here return fractions, e.g. 0.01 for 1 %), speeds in m/s, accelerations in m/s^2.
Source: EN 1991-2:2003 §6.4.6 (Table 6.6, Eq. 6.13) and EN 1990:2002/A1 A2.4.4.2.1, as summarised
in bridge-check REFERENCES ("EN 1991-2 / EN 1990 Annex A2").
"""

from __future__ import annotations

import math

from calc.equations import equation

DECK_TYPES = ("steel_composite", "prestressed_concrete", "reinforced_concrete")
"""Deck types of Table 6.6 (reinforced_concrete covers filler beam and reinforced concrete)."""

ACCELERATION_LIMITS = {"ballasted": 3.5, "direct_fastened": 5.0}
"""Peak deck acceleration limits [m/s^2], EN 1990 A2.4.4.2.1(4)P recommended values."""

MIN_SPEED = 40.0
"""Lower end of the checked speed range [m/s], EN 1991-2 §6.4.6.2."""
DESIGN_SPEED_FACTOR = 1.2
"""Maximum design speed / maximum line speed, EN 1991-2 §6.4.6.2(1)."""
ACCELERATION_FREQUENCY = 30.0
"""Modes are included up to the greater of this [Hz], 1.5 f_1 and the third mode."""

_TABLE_6_6 = {  # deck type -> (zeta at L >= 20 m [%], slope per m below 20 m [%/m])
    "steel_composite": (0.5, 0.125),
    "prestressed_concrete": (1.0, 0.07),
    "reinforced_concrete": (1.5, 0.07),
}


@equation(
    r"\zeta", r"\zeta_{20} + s\,(20 - L)\ \text{for}\ L < 20\,\text{m}", "EN 1991-2 Table 6.6"
)
def zeta_table_6_6(deck_type: str, span: float) -> float:
    """Lower-bound damping ratio [-] of EN 1991-2 Table 6.6 for a deck type and span L [m]."""
    if deck_type not in _TABLE_6_6:
        raise ValueError(f"deck_type '{deck_type}' is not one of {', '.join(DECK_TYPES)}")
    if not (math.isfinite(span) and span > 0):
        raise ValueError(f"span must be positive, got {span!r}")
    z20, slope = _TABLE_6_6[deck_type]
    pct = z20 + slope * (20.0 - span) if span < 20.0 else z20
    return pct / 100.0


@equation(
    r"\Delta\zeta",
    r"\frac{0.0187L - 0.00064L^2}{1 - 0.0441L - 0.0044L^2 + 0.000255L^3}\ [\%]",
    "EN 1991-2 Eq. (6.13)",
)
def delta_zeta(span: float) -> float:
    """Additional damping [-] for L < 30 m when axles are modelled as forces, EN 1991-2 Eq. 6.13.

    span L [m]. Zero for L >= 30 m and clamped at >= 0. Returns a fraction (the code gives %).
    """
    if not (math.isfinite(span) and span > 0):
        raise ValueError(f"span must be positive, got {span!r}")
    if span >= 30.0:
        return 0.0
    L = span
    pct = (0.0187 * L - 0.00064 * L**2) / (1 - 0.0441 * L - 0.0044 * L**2 + 0.000255 * L**3)
    return max(pct, 0.0) / 100.0


@equation(r"v_{max}", r"1.2\,V_{line}", "EN 1991-2 §6.4.6.2")
def design_speed(max_line_speed: float, factor: float = DESIGN_SPEED_FACTOR) -> float:
    """Maximum design speed [m/s] checked: factor x maximum line speed [m/s]."""
    return factor * max_line_speed


def modes_for_acceleration(f_1: float, n_min: int = 3) -> int:
    """Modes to include for deck accelerations: up to max(30 Hz, 1.5 f_1) and at least three.

    Simply supported span: f_n = n^2 f_1. f_1 [Hz]. EN 1990 A2.4.4.2.1 (wording unverified).
    """
    f_target = max(ACCELERATION_FREQUENCY, 1.5 * f_1)
    return max(n_min, math.ceil(math.sqrt(f_target / f_1) - 1e-12))

"""EN 1991-2 / EN 1990 Annex A2 values used by the design checks, one function per rule.

Units: span L in m, damping in fractions of critical (the code's tables give %; the functions
here return fractions, e.g. 0.01 for 1 %), speeds in m/s, accelerations in m/s^2.
Source: EN 1991-2:2003 §6.4.6 (Table 6.6, Eq. 6.13) and EN 1990:2002/A1 A2.4.4.2.1, as summarised
in bridge-check REFERENCES ("EN 1991-2 / EN 1990 Annex A2").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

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


# --- EN 1991-2 §6.4: dynamic factor, irregularities, frequency band, decision chart -------------
# Source of the formulas below: EN 1991-2:2003 §6.4.3-6.4.6 and Annex C, as summarised in
# bridge-check REFERENCES ("EN 1991-2 §6.4: when a dynamic analysis is needed"), whose wording is
# marked there as to be verified against the standard. Units: lengths in m, frequencies in Hz,
# speeds in m/s. The Φ functions accept floats or numpy arrays (returning the same kind).

KMH = 1.0 / 3.6
"""One km/h in m/s."""
V_DECISION = 200.0 * KMH
"""Line-speed threshold of Fig. 6.9 [m/s] (200 km/h)."""
TRACK_MAINTENANCE = ("careful", "standard")
"""Track maintenance levels of 6.4.5.2: careful -> Φ2, standard -> Φ3."""
FIG_6_10_SPAN_RANGE = (4.0, 100.0)
"""Spans [m] covered by the frequency band of Fig. 6.10."""


def _lengths(name: str, value, minimum: float = 0.0) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if not (np.all(np.isfinite(arr)) and np.all(arr > minimum)):
        raise ValueError(f"{name} must be finite and > {minimum:g}, got {value!r}")
    return arr


def _as_input(value, arr: np.ndarray):
    return float(arr) if np.ndim(value) == 0 else arr


def determinant_length(span: float, member: str = "simply_supported_main_girder") -> float:
    """Determinant length L_Φ [m] of EN 1991-2 6.4.5.3 (Table 6.2) for the member given.

    Only the case this tool analyses is implemented: a simply supported main girder, for which
    L_Φ = span [m]. Other rows of Table 6.2 (continuous girders, deck plates, cross girders ...)
    are not available here and raise ValueError rather than being guessed.
    """
    if member != "simply_supported_main_girder":
        raise ValueError(
            f"member '{member}': only 'simply_supported_main_girder' (L_Φ = span) is implemented"
        )
    return float(_lengths("span", span))


@equation(
    r"\Phi_2",
    r"\frac{1.44}{\sqrt{L_\Phi} - 0.2} + 0.82,\ 1.00 \le \Phi_2 \le 1.67",
    "EN 1991-2 6.4.5.2",
)
def phi_2(L_phi):
    """Dynamic factor Φ2 [-] for carefully maintained track, EN 1991-2 6.4.5.2.

    L_phi: determinant length L_Φ [m] (> 0.04 m, where the formula is defined); clamped to
    1.00 <= Φ2 <= 1.67. Floats or arrays.
    """
    L = _lengths("L_phi", L_phi, 0.04)
    return _as_input(L_phi, np.clip(1.44 / (np.sqrt(L) - 0.2) + 0.82, 1.0, 1.67))


@equation(
    r"\Phi_3",
    r"\frac{2.16}{\sqrt{L_\Phi} - 0.2} + 0.73,\ 1.00 \le \Phi_3 \le 2.00",
    "EN 1991-2 6.4.5.2",
)
def phi_3(L_phi):
    """Dynamic factor Φ3 [-] for track with standard maintenance, EN 1991-2 6.4.5.2.

    L_phi: determinant length L_Φ [m] (> 0.04 m); clamped to 1.00 <= Φ3 <= 2.00. Floats or arrays.
    """
    L = _lengths("L_phi", L_phi, 0.04)
    return _as_input(L_phi, np.clip(2.16 / (np.sqrt(L) - 0.2) + 0.73, 1.0, 2.0))


def phi_dynamic(L_phi, track_maintenance: str):
    """Dynamic factor Φ [-] of EN 1991-2 6.4.5.2: 'careful' -> Φ2, 'standard' -> Φ3. L_phi [m]."""
    if track_maintenance == "careful":
        return phi_2(L_phi)
    if track_maintenance == "standard":
        return phi_3(L_phi)
    raise ValueError(
        f"track_maintenance '{track_maintenance}' is not one of {', '.join(TRACK_MAINTENANCE)}"
    )


@equation(
    r"\varphi''",
    r"\frac{a}{100}\left[56 e^{-(L_\Phi/10)^2} + 50\left(\frac{L_\Phi n_0}{80} - 1\right)"
    r"e^{-(L_\Phi/20)^2}\right] \ge 0",
    "EN 1991-2 Annex C",
)
def phi_dd(L_phi, n0, v):
    """Track-irregularity term φ'' [-] of EN 1991-2 Annex C (wording unverified).

    L_phi: determinant length [m]; n0: first bending frequency [Hz] (> 0); v: speed [m/s]
    (>= 0). a = v/22 for v <= 22 m/s, else 1. Clamped at >= 0. Floats or arrays (broadcast).
    """
    L = _lengths("L_phi", L_phi)
    n = _lengths("n0", n0)
    vv = np.asarray(v, dtype=float)
    if not (np.all(np.isfinite(vv)) and np.all(vv >= 0)):
        raise ValueError(f"v must be finite and >= 0, got {v!r}")
    a = np.minimum(vv / 22.0, 1.0)
    val = (
        a
        / 100.0
        * (
            56.0 * np.exp(-((L / 10.0) ** 2))
            + 50.0 * (L * n / 80.0 - 1.0) * np.exp(-((L / 20.0) ** 2))
        )
    )
    out = np.maximum(val, 0.0)
    return float(out) if out.ndim == 0 else out


@equation(
    r"\varphi'_{dyn}", r"\max\left|\frac{y_{dyn}}{y_{stat}}\right| - 1", "EN 1991-2 6.4.6.5(3)"
)
def phi_dyn_prime(y_dyn_max, y_stat) -> float:
    """Dynamic enhancement φ'dyn [-] = max|y_dyn / y_stat| - 1, EN 1991-2 6.4.6.5(3).

    y_dyn_max: the dynamic response (a peak value, or a time history whose largest magnitude is
    taken) of a deflection or moment; y_stat: the static maximum of the same effect for the same
    train, same unit (non-zero). A quasi-static response gives 0; the result may be < 0 if the
    dynamic peak is below the static one (it is returned as computed, not clamped).
    """
    y = np.asarray(y_dyn_max, dtype=float)
    if y.size == 0 or not np.all(np.isfinite(y)):
        raise ValueError("y_dyn_max must be one or more finite numbers")
    if not (math.isfinite(y_stat) and y_stat != 0):
        raise ValueError(f"y_stat must be a non-zero finite number, got {y_stat!r}")
    return float(np.max(np.abs(y)) / abs(y_stat) - 1.0)


@dataclass(frozen=True)
class DesignCombination:
    """The two candidate design effects of EN 1991-2 6.4.6.5(3) and which one governs."""

    train_value: float
    """(1 + φ'dyn + φ''/2) x static effect of the real train or HSLM [unit of the effect]."""
    lm71_value: float
    """Φ x alpha x static effect of LM71 (alpha = 1) [unit of the effect]."""
    governs: str
    """'train' or 'LM71' (LM71 on a tie)."""

    @property
    def value(self) -> float:
        """The governing design effect."""
        return max(self.train_value, self.lm71_value)


def design_combination(
    phi_dyn_prime_value: float,
    phi_dd_value: float,
    train_effect: float,
    phi: float,
    lm71_effect: float,
    alpha: float = 1.0,
) -> DesignCombination:
    """The more unfavourable of (1 + φ'dyn + φ''/2)·(train effect) and Φ·(LM71 effect)·α.

    EN 1991-2 6.4.6.5(3) (wording unverified). Effects are magnitudes of the same quantity
    (e.g. N m or m) and >= 0; lm71_effect is LM71 with alpha = 1 (alpha is applied here).
    """
    for name, v in (
        ("phi_dyn_prime", phi_dyn_prime_value),
        ("phi_dd", phi_dd_value),
        ("train_effect", train_effect),
        ("phi", phi),
        ("lm71_effect", lm71_effect),
        ("alpha", alpha),
    ):
        if not math.isfinite(v):
            raise ValueError(f"{name} must be finite, got {v!r}")
    for name, v in (("train_effect", train_effect), ("lm71_effect", lm71_effect)):
        if v < 0:
            raise ValueError(f"{name} must be >= 0 (a magnitude), got {v!r}")
    if phi_dd_value < 0:
        raise ValueError(f"phi_dd must be >= 0, got {phi_dd_value!r}")
    if phi < 1.0 or alpha <= 0:
        raise ValueError(f"phi must be >= 1 and alpha > 0, got phi={phi!r}, alpha={alpha!r}")
    t = (1.0 + phi_dyn_prime_value + 0.5 * phi_dd_value) * train_effect
    m = phi * lm71_effect * alpha
    return DesignCombination(t, m, "train" if t > m else "LM71")


def _fig_6_10_covers(span: float) -> bool:
    if not (isinstance(span, (int, float)) and math.isfinite(span) and span > 0):
        raise ValueError(f"span must be a positive finite number, got {span!r}")
    lo, hi = FIG_6_10_SPAN_RANGE
    return lo <= span <= hi


@equation(r"n_{0,upper}", r"94.76\,L^{-0.748}", "EN 1991-2 Fig. 6.10")
def n0_upper(L: float) -> float | None:
    """Upper limit of the first bending frequency [Hz], EN 1991-2 Fig. 6.10.

    L: span [m]. Returns None when 4 <= L <= 100 m does not hold (the figure does not cover
    the span); raises ValueError for a non-positive or non-finite L.
    """
    if not _fig_6_10_covers(L):
        return None
    return 94.76 * L**-0.748


@equation(
    r"n_{0,lower}",
    r"80/L\ (4 \le L \le 20);\ 23.58\,L^{-0.592}\ (20 < L \le 100)",
    "EN 1991-2 Fig. 6.10",
)
def n0_lower(L: float) -> float | None:
    """Lower limit of the first bending frequency [Hz], EN 1991-2 Fig. 6.10.

    L: span [m]. 80/L for 4 <= L <= 20 m, 23.58 L^-0.592 for 20 < L <= 100 m; None outside
    4-100 m (not covered by the figure); ValueError for a non-positive or non-finite L.
    """
    if not _fig_6_10_covers(L):
        return None
    return 80.0 / L if L <= 20.0 else 23.58 * L**-0.592


@equation(
    r"n_0", r"17.75/\sqrt{\delta_0}\ (\delta_0\ \text{in mm})", "EN 1991-2 §6.4 (clause unverified)"
)
def n0_from_deflection(delta_0: float) -> float:
    """First bending frequency [Hz] of a simply supported span from its deflection delta_0 [m]
    under permanent actions: n0 = 17.75/sqrt(delta_0 [mm]); simply supported bending only.
    EN 1991-2 §6.4 beside Fig. 6.10 (clause and wording unverified).
    """
    if not (math.isfinite(delta_0) and delta_0 > 0):
        raise ValueError(f"delta_0 must be a positive finite number, got {delta_0!r}")
    return 17.75 / math.sqrt(delta_0 * 1000.0)


BAND_INSIDE, BAND_ABOVE, BAND_BELOW, BAND_NOT_COVERED = ("inside", "above", "below", "not covered")
UNIT_SLIP_FACTOR = 3.0
"""A frequency this many times outside the band is reported as a likely unit slip in EI or ρA."""


@dataclass(frozen=True)
class FrequencyBand:
    """Where a first bending frequency n0 lies relative to the band of EN 1991-2 Fig. 6.10."""

    status: str
    """'inside', 'above', 'below' or 'not covered' (span outside 4-100 m)."""
    n0: float
    """The frequency classified [Hz]."""
    lower: float | None
    """Lower limit [Hz] (None when not covered)."""
    upper: float | None
    """Upper limit [Hz] (None when not covered)."""
    factor: float | None
    """How far outside: n0/upper above, lower/n0 below, 1.0 inside, None when not covered."""
    likely_unit_slip: bool
    """True when factor >= the slip factor (default 3): check the units of EI and ρA."""
    message: str
    """One sentence for the note."""


def frequency_band(L: float, n0: float, slip_factor: float = UNIT_SLIP_FACTOR) -> FrequencyBand:
    """Classify n0 [Hz] of a span L [m] against the frequency band of EN 1991-2 Fig. 6.10.

    The limits are inclusive (n0 equal to a limit is inside). slip_factor [-] (> 1): a frequency
    at least this many times above the upper or below the lower limit is flagged as a likely
    unit slip in EI or ρA (a factor 1000 in EI or ρA moves n0 by about 31.6).
    """
    if not (math.isfinite(n0) and n0 > 0):
        raise ValueError(f"n0 must be a positive finite frequency in Hz, got {n0!r}")
    if not (math.isfinite(slip_factor) and slip_factor > 1):
        raise ValueError(f"slip_factor must be > 1, got {slip_factor!r}")
    lo, hi = n0_lower(L), n0_upper(L)
    if lo is None or hi is None:
        return FrequencyBand(
            BAND_NOT_COVERED,
            n0,
            None,
            None,
            None,
            False,
            f"Fig. 6.10 covers spans of 4-100 m; L = {L:g} m is not covered.",
        )
    if n0 > hi:
        status, factor = BAND_ABOVE, n0 / hi
    elif n0 < lo:
        status, factor = BAND_BELOW, lo / n0
    else:
        status, factor = BAND_INSIDE, 1.0
    slip = factor >= slip_factor
    msg = f"n0 = {n0:.3g} Hz is {status} the band {lo:.3g}-{hi:.3g} Hz of Fig. 6.10"
    if status != BAND_INSIDE:
        msg += f" (by a factor {factor:.2f})"
    if slip:
        msg += "; so far outside is likely a unit slip in EI or ρA"
    return FrequencyBand(status, n0, lo, hi, factor, slip, msg + ".")


DYNAMIC_REQUIRED = "dynamic analysis required"
DYNAMIC_NOT_REQUIRED = "not required, use Φ"
UNDETERMINED_ANNEX_F = (
    "undetermined: needs Annex F tables (v/n0)lim, not available here — the tool does not guess"
)
UNDETERMINED_SPAN = "undetermined: Fig. 6.10 does not cover the span (4-100 m)"


@dataclass(frozen=True)
class DecisionStep:
    """One question of the EN 1991-2 Fig. 6.9 chart with the answer given for this bridge."""

    question: str
    answer: str
    reference: str


@dataclass(frozen=True)
class DecisionPath:
    """The path taken through Fig. 6.9 and its outcome (one of the module's outcome strings)."""

    steps: tuple[DecisionStep, ...]
    outcome: str

    @property
    def required(self) -> bool | None:
        """True if a dynamic analysis is required, False if not, None if undetermined."""
        return {DYNAMIC_REQUIRED: True, DYNAMIC_NOT_REQUIRED: False}.get(self.outcome)


def dynamic_analysis_decision(
    V: float, L: float, n0: float, annex_f_simple_structure: bool = False
) -> DecisionPath:
    """Whether EN 1991-2 Fig. 6.9 asks for a dynamic analysis, with the path through the chart.

    V: maximum line speed at the site [m/s]; L: span [m]; n0: first bending frequency [Hz];
    annex_f_simple_structure: the user states the structure falls under the simple-structure
    route of Annex F (then, for V > 200 km/h, the outcome is undetermined because the
    (v/n0)lim tables of Annex F are not available here and are not guessed).

    Structure only, as summarised in bridge-check REFERENCES; the chart's wording is unverified
    and its other questions (e.g. continuity, torsion) are not modelled here:
    V <= 200 km/h and n0 inside the Fig. 6.10 band -> not required (use Φ); n0 outside -> required;
    V > 200 km/h -> required unless the Annex F route applies.
    """
    if not (math.isfinite(V) and V > 0):
        raise ValueError(f"V must be a positive finite speed in m/s, got {V!r}")
    ref = "EN 1991-2 Fig. 6.9 (wording unverified)"
    kmh = V / KMH
    steps = []
    if V > V_DECISION:
        steps.append(
            DecisionStep(
                "Is the maximum line speed V <= 200 km/h?", f"no (V = {kmh:.0f} km/h)", ref
            )
        )
        if annex_f_simple_structure:
            steps.append(
                DecisionStep(
                    "Does the simple-structure route of Annex F apply (v/n0 <= (v/n0)lim)?",
                    "cannot be evaluated: the Annex F tables are not available here",
                    "EN 1991-2 Annex F",
                )
            )
            return DecisionPath(tuple(steps), UNDETERMINED_ANNEX_F)
        steps.append(
            DecisionStep(
                "Does the simple-structure route of Annex F apply?",
                "not claimed (not evaluated: the Annex F tables are not available here)",
                "EN 1991-2 Annex F",
            )
        )
        return DecisionPath(tuple(steps), DYNAMIC_REQUIRED)
    steps.append(
        DecisionStep("Is the maximum line speed V <= 200 km/h?", f"yes (V = {kmh:.0f} km/h)", ref)
    )
    band = frequency_band(L, n0)
    q = "Is n0 within the limits of Fig. 6.10?"
    ref_b = "EN 1991-2 Fig. 6.10"
    if band.status == BAND_NOT_COVERED:
        steps.append(DecisionStep(q, band.message, ref_b))
        return DecisionPath(tuple(steps), UNDETERMINED_SPAN)
    steps.append(
        DecisionStep(q, ("yes: " if band.status == BAND_INSIDE else "no: ") + band.message, ref_b)
    )
    return DecisionPath(
        tuple(steps), DYNAMIC_NOT_REQUIRED if band.status == BAND_INSIDE else DYNAMIC_REQUIRED
    )


@equation(r"\delta_{lim}", r"L/600", "EN 1990 A2.4.4.2")
def deflection_limit(L: float) -> float:
    """Limit [m] on the vertical deflection under LM71 x Φ x alpha: L/600, L the span [m].

    EN 1990 A2.4.4.2 (wording unverified).
    """
    if not (math.isfinite(L) and L > 0):
        raise ValueError(f"span must be a positive finite number, got {L!r}")
    return L / 600.0


HSLM_A_MIN_SPAN = 7.0
"""Span [m] from which EN 1991-2 Table 6.4 asks for HSLM-A on simply supported spans."""
STRUCTURES = ("simply_supported", "continuous", "complex")


def required_train_set(L: float, structure: str = "simply_supported") -> str:
    """Which high-speed load model EN 1991-2 Table 6.4 asks for (wording unverified).

    L: span [m]; structure: 'simply_supported', 'continuous' or 'complex'. Simply supported:
    'HSLM-A' for L >= 7 m (all ten trains, or the critical one of Annex E), 'HSLM-B' below.
    Continuous or complex structures: 'HSLM-A' (all ten trains).
    """
    if not (math.isfinite(L) and L > 0):
        raise ValueError(f"span must be a positive finite number, got {L!r}")
    if structure not in STRUCTURES:
        raise ValueError(f"structure '{structure}' is not one of {', '.join(STRUCTURES)}")
    if structure == "simply_supported" and L < HSLM_A_MIN_SPAN:
        return "HSLM-B"
    return "HSLM-A"

"""Input and result models of bridge-check (Pydantic v2, frozen).

Units: every number is SI (m, kg, s, N) once it is inside a model. In the YAML input a number is
read as SI, and a string may carry a unit (``"25 m"``, ``"17 t"``, ``"350 km/h"``), converted here
at the boundary. Deflections are positive downward; DAF is positive.

The section and field names of ``BridgeInput`` are a public contract that other tools rely on.
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    WithJsonSchema,
    field_validator,
)

from calc._version import __version__
from calc.units import DIMENSIONS, to_si

MAX_AXLES = 1000
"""Cap on train.n_axles: longer trains than any in service (a 400 m train has ~100 axles)."""
MAX_HARMONIC = 10


def _quantity(kind: str, *, allow_zero: bool = False) -> Any:
    """An SI float field that also accepts a quantity string of the given kind."""
    dim, si, example = DIMENSIONS[kind]

    def before(v: Any) -> float:
        return to_si(v, kind)

    def after(v: float) -> float:
        if not math.isfinite(v):
            raise ValueError(f"must be finite, got {v}")
        if allow_zero:
            if v < 0:
                raise ValueError(f"must be >= 0 {si}, got {v:g}")
        elif v <= 0:
            raise ValueError(f"must be > 0 {si}, got {v:g}")
        return v

    schema = {
        "anyOf": [
            {"type": "number", "exclusiveMinimum": 0} if not allow_zero
            else {"type": "number", "minimum": 0},
            {"type": "string", "description": f"quantity with a unit, e.g. '{example}'"},
        ]
    }
    return Annotated[float, BeforeValidator(before), AfterValidator(after), WithJsonSchema(schema)]


Length = _quantity("length")
Mass = _quantity("mass")
Speed = _quantity("speed")
FlexuralRigidity = _quantity("flexural_rigidity")
MassPerLength = _quantity("mass_per_length")


def _strict_number(v: Any) -> Any:
    if isinstance(v, bool):
        raise ValueError("expected a number, got a boolean")
    return v


def _finite(v: float) -> float:
    if not math.isfinite(v):
        raise ValueError(f"must be finite, got {v}")
    return v


Ratio = Annotated[float, BeforeValidator(_strict_number), AfterValidator(_finite)]


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Bridge(_Section):
    """The span: a simply supported Euler-Bernoulli beam."""

    span: Length = Field(description="Span l between bearings [m].")
    EI: FlexuralRigidity = Field(description="Bending stiffness EI of the deck [N m^2].")
    mass_per_length: MassPerLength = Field(
        description="Mass per unit length rho A of the deck, including ballast and track [kg/m]."
    )
    damping_ratio: Ratio = Field(
        default=0.0,
        ge=0.0,
        lt=1.0,
        description="Modal damping ratio zeta, same for all modes [-] (0 as in the paper).",
    )
    support: str = Field(
        default="simply_supported",
        description="Support conditions; only 'simply_supported' is implemented.",
    )

    @field_validator("support")
    @classmethod
    def _support(cls, v: str) -> str:
        if v != "simply_supported":
            raise ValueError(f"support '{v}' is not supported; only 'simply_supported' is")
        return v


class Train(_Section):
    """A train of N identical masses at equal spacing, at constant speed."""

    n_axles: int = Field(ge=1, le=MAX_AXLES, strict=True, description="Number of masses N [-].")
    spacing: Length = Field(description="Spacing l_m between consecutive masses [m].")
    axle_mass: Mass = Field(description="Mass M of each moving mass (one axle) [kg].")
    name: str | None = Field(default=None, max_length=200, description="Train name (free text).")


class Line(_Section):
    """The line the bridge carries."""

    max_speed: Speed | None = Field(default=None, description="Maximum line speed [m/s].")


class Analysis(_Section):
    """Settings of the calculation."""

    n_modes: int = Field(
        default=3, ge=1, le=50, strict=True, description="Number of modes in the coupled ODE."
    )
    harmonics: list[Annotated[int, Field(ge=1, le=MAX_HARMONIC, strict=True)]] = Field(
        default_factory=lambda: [1, 2, 3],
        min_length=1,
        max_length=MAX_HARMONIC,
        description="Harmonics j of the resonance speeds to report (1 = primary).",
    )
    confirm: bool = Field(
        default=True, strict=True, description="Confirm Eq. (26) with a moving-mass speed sweep."
    )

    @field_validator("harmonics")
    @classmethod
    def _unique_sorted(cls, v: list[int]) -> list[int]:
        if len(set(v)) != len(v):
            raise ValueError("harmonics must not repeat")
        return sorted(v)


_Text = Annotated[str, Field(max_length=200)]


class Report(_Section):
    """Title block of the engineering note (free text, never markup)."""

    title: _Text | None = None
    project: _Text | None = None
    structure_id: _Text | None = None
    prepared_by: _Text | None = None
    checked_by: _Text | None = None
    revision: _Text | None = None
    date: _Text | None = None


class BridgeInput(_Section):
    """The whole input file."""

    bridge: Bridge
    train: Train
    line: Line = Field(default_factory=Line)
    analysis: Analysis = Field(default_factory=Analysis)
    report: Report = Field(default_factory=Report)


# ---------------------------------------------------------------------------------------------
# Results


class _Result(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Advisory(_Result):
    """A warning: the input is outside the range where the closed form was validated, etc."""

    code: str = Field(description="Stable identifier, e.g. 'beta_range'.")
    message: str = Field(description="What and why, one sentence.")


class WorkingStep(_Result):
    """One closed-form step shown in the note: symbol = expression = numbers = result."""

    symbol: str = Field(description="Plain-text symbol, e.g. 'alpha'.")
    latex_symbol: str
    latex_expr: str
    latex_subst: str = Field(description="The expression with the numbers substituted (LaTeX).")
    value: float
    unit: str
    ref: str = Field(description="Source equation, e.g. '[AK2016] Eq. (25)'.")
    note: str = ""


class Harmonic(_Result):
    """Resonance speeds of harmonic j."""

    j: int
    v_p: float = Field(description="Moving-force resonance speed, Eq. (23) [m/s].")
    v_p_kmh: float
    v_res: float = Field(description="Moving-mass resonance speed, Eq. (26) [m/s].")
    v_res_kmh: float
    v_res_mean: float = Field(description="Resonance speed with alpha-bar [m/s].")
    v_res_mean_kmh: float
    cancellation: float = Field(description="|cos(pi j l/l_m)| [-]; 0 = suppressed.")
    amplitude: float = Field(description="Relative free-vibration amplitude per load [-].")
    cancelled: bool = Field(description="True when cancellation < CANCELLED_BELOW.")


class Spectrum(_Result):
    """DAF against speed for moving forces and moving masses."""

    speeds: list[float] = Field(description="Speeds [m/s].")
    daf_force: list[float]
    daf_mass: list[float]


class History(_Result):
    """Midspan normalised deflection W_N(t) at one speed."""

    label: str
    speed: float = Field(description="[m/s]")
    t: list[float] = Field(description="Time [s].")
    w_n: list[float] = Field(description="W(l/2, t)/W_stat [-], positive down.")
    daf: float


class SolverSettings(_Result):
    n_modes: int
    steps_per_period: int
    damping: float
    v_min: float = Field(description="Lower end of the search range [m/s].")
    v_max: float = Field(description="Upper end of the search range [m/s].")
    n_speeds: int = Field(description="Speeds in the plotted spectrum.")
    rtol: float = Field(description="Relative tolerance of the peak speed.")


class Convergence(_Result):
    daf_change_dt_pct: float = Field(description="Peak DAF change when the time step is halved.")
    alpha_change_dt_pct: float
    daf_change_modes_pct: float = Field(description="Peak DAF change with two more modes.")
    alpha_change_modes_pct: float
    converged: bool = Field(description="All four changes below CONVERGED_PCT.")


class Confirmation(_Result):
    """Numerical confirmation of Eq. (26) by a moving-mass speed sweep ([AK2016] Eq. 1-22)."""

    alpha_true: float = Field(description="v_true / v_p of the primary moving-mass resonance.")
    v_true: float = Field(description="Speed of the primary moving-mass DAF peak [m/s].")
    v_true_kmh: float
    daf_true: float
    daf_at_v_res: float
    daf_at_v_p: float
    err_eq26_pct: float = Field(description="(alpha_Eq26 - alpha_true)/alpha_true [%].")
    err_mean_pct: float = Field(description="(alpha_mean - alpha_true)/alpha_true [%].")
    spectrum: Spectrum
    histories: list[History]
    settings: SolverSettings
    convergence: Convergence


class Check(_Result):
    """A design check: value against limit, with its reference."""

    name: str
    value: float | None
    limit: float | None
    unit: str
    utilisation: float | None
    passed: bool
    reference: str
    note: str = ""


class CheckResult(_Result):
    """Everything check_bridge() found, JSON-serialisable."""

    version: str = Field(default=__version__, description="bridge-check version.")
    input: BridgeInput
    input_sha256: str = Field(description="SHA-256 of the input file (or of its canonical JSON).")
    omega_1: float = Field(description="Fundamental circular frequency of the beam [rad/s].")
    f_1: float = Field(description="Fundamental frequency of the beam [Hz].")
    beta: float = Field(description="Mass ratio M/(rho A l) [-].")
    k: int = Field(description="Masses on the span in the static position of max deflection.")
    k_positions: list[float] = Field(description="Positions of those masses from the left [m].")
    k_best_by_count: dict[int, float] = Field(
        description="Largest static midspan deflection with n masses on the span, in W_stat."
    )
    alpha: float = Field(description="Eq. (25) [-].")
    alpha_mean: float = Field(description="Mean-occupancy alpha-bar [-].")
    v_p: float = Field(description="Eq. (23), j = 1 [m/s].")
    v_res: float = Field(description="Eq. (26), j = 1 [m/s].")
    v_res_mean: float = Field(description="alpha-bar v_p, j = 1 [m/s].")
    harmonics: list[Harmonic]
    governing_harmonic: int = Field(description="Harmonic with the largest amplitude.")
    warnings: list[Advisory]
    working: list[WorkingStep]
    confirmation: Confirmation | None = None
    checks: list[Check] = Field(default_factory=list)
    passed: bool | None = None


__all__ = [
    "Advisory",
    "Analysis",
    "Bridge",
    "BridgeInput",
    "Check",
    "CheckResult",
    "Confirmation",
    "Convergence",
    "Harmonic",
    "History",
    "Line",
    "MAX_AXLES",
    "Report",
    "SolverSettings",
    "Spectrum",
    "Train",
    "WorkingStep",
]

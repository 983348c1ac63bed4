"""Stage 1 of check_bridge(): the case -- validated input, its hash, damping, speed range, the
solver's arguments and an estimate of the work, refused before anything runs when too large.

Units: SI (m, kg, s, N, m/s). Everything the later stages need from the train goes through
``SolverArgs`` (built in one function, :func:`solver_args`), so a general train (axle positions
and masses) only has to change that function and the work estimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from calc import en1991
from calc import equations as eq
from calc.inputs import InputError, canonical_sha256, read_input_file, validate_input
from calc.models import BridgeInput, DampingInfo

MAX_MODES = 50
"""The solver's cap on the number of modes (solver._setup)."""
STEPS_PER_PERIOD = 24
"""RK4 steps per period of the highest mode: solver.DEFAULT_STEPS_PER_PERIOD (a test keeps the two
equal; repeated here so that the case stage does not import the solver)."""
RANGE_POINTS_PER_PEAK = 8
"""Grid density of the range sweep: points per relative width 1/(N + l/l_m) of a train peak."""
MIN_RANGE_POINTS = 60
MAX_RANGE_POINTS = 1200
SPECTRUM_POINTS = 141
"""Speeds of the confirmation's plotted DAF spectrum (0.64 % of v_p apart)."""
SPECTRUM_RANGE = (0.3, 1.2)
"""v/v_p of the plotted spectrum."""
SEARCH_LOW, SEARCH_HIGH = 0.8, 1.05
"""The primary peak is searched in [SEARCH_LOW min(alpha, alpha_mean) v_p, SEARCH_HIGH v_p]."""

STEP_COST = (1.0, 0.1, 0.05)
"""Wall time of one RK4 step of the solver [microseconds] ~ c0 + c1 n + c2 m^2 (n modes, m masses
on the span), fitted to single passages on the 2-core development machine (n = 3-40, m = 2-251:
0.5-7 us per step for m = 2, 150-180 us for m = 51, 2900 us for m = 251; within a factor 2)."""
MAX_WORK = 3.0e8
"""Cap on the estimated work of one check [microseconds of one core]: 5 minutes. The default
example needs about 1 % of it, the same with 12 modes about 30 %."""
SECONDS_PER_UNIT = 1e-6
"""Work units are microseconds."""
MAX_HISTORY_BYTES = 2 * 1024**3
"""Cap on the memory of one time history kept by a passage (t, w, w_n, acceleration, and the
contact force and body displacement of every mass at every step, 8-byte floats) [bytes]."""
_FIND_RESONANCE_EVALS = 2 * 12
"""Full-accuracy evaluations of one peak search: up to 2 candidates x about 10-12 Brent steps."""


@dataclass(frozen=True)
class SolverArgs:
    """The beam and train keywords of the solver's functions (SI).

    Today a train of ``n_axles`` equal masses at equal ``spacing``; the next version of the solver
    boundary takes axle positions and masses, and only this record and :func:`solver_args` change.
    """

    EI: float
    rhoA: float
    span: float
    n_axles: int
    spacing: float
    axle_mass: float

    def kwargs(self) -> dict[str, float | int]:
        """The keywords as a dict, for ``solver.simulate(**args.kwargs(), ...)``."""
        return dict(
            EI=self.EI,
            rhoA=self.rhoA,
            span=self.span,
            n_axles=self.n_axles,
            spacing=self.spacing,
            axle_mass=self.axle_mass,
        )

    @property
    def train_length(self) -> float:
        """Distance from the first to the last mass [m]."""
        return (self.n_axles - 1) * self.spacing

    @property
    def masses_on_span(self) -> int:
        """Largest number of masses on the span at once [-]."""
        return min(self.n_axles, math.floor(self.span / self.spacing) + 1)


@dataclass(frozen=True)
class WorkEstimate:
    """What the sweeps of one check will cost, from first principles (see :func:`estimate_work`)."""

    passages: int
    """Passages of the train over the span, all stages."""
    steps: float
    """RK4 steps, all passages."""
    work: float
    """Estimated wall time of one core, all passages [microseconds] (see STEP_COST)."""
    history_bytes: float
    """Memory of the largest time history kept by one passage [bytes]."""
    by_stage: dict[str, float]
    """Work of each stage, in the units of ``work``."""


@dataclass(frozen=True)
class Case:
    """The validated input and everything derived from it before any equation of the paper."""

    input: BridgeInput
    sha256: str
    source: str
    damping: DampingInfo
    speed_range: tuple[float, float] | None
    solver: SolverArgs
    confirm: bool
    workers: int | None
    range_modes: int
    """Modes of the range sweep: enough for the acceleration check, at most MAX_MODES."""
    range_modes_wanted: int
    """Modes the acceleration rule asks for (may exceed MAX_MODES for a very low f_1)."""
    range_points: int
    """Speeds of the range-sweep grid (before the refined peak is added)."""
    estimate: WorkEstimate | None
    """Estimated work of the sweeps (None when nothing is run)."""

    def solver_options(self) -> dict[str, Any]:
        """Keywords common to every solver call: ``workers=`` only when given."""
        return {} if self.workers is None else {"workers": self.workers}


def resolve_damping(inp: BridgeInput) -> DampingInfo:
    """Damping for the moving-mass and the moving-force runs, with where it comes from."""
    b = inp.bridge
    if b.damping_ratio == "en1991-2":
        assert b.deck_type is not None
        z = en1991.zeta_table_6_6(b.deck_type, b.span)
        dz = en1991.delta_zeta(b.span)
        return DampingInfo(
            zeta_mass=z,
            zeta_force=z + dz,
            delta_zeta=dz,
            source=(
                f"EN 1991-2 Table 6.6 lower bound for {b.deck_type.replace('_', ' ')},"
                f" L = {b.span:g} m: {100 * z:.3f} %; the additional damping of Eq. (6.13),"
                f" {100 * dz:.3f} %, is added only to the moving-force runs (axles as forces),"
                " not to the moving-mass runs"
            ),
        )
    z = float(b.damping_ratio)
    return DampingInfo(
        zeta_mass=z,
        zeta_force=z,
        delta_zeta=0.0,
        source=f"input bridge.damping_ratio = {z:g} (all runs)",
    )


def speed_range(inp: BridgeInput) -> tuple[float, float] | None:
    """The checked speed range [m/s], or None without line.max_speed."""
    ln = inp.line
    if ln.max_speed is None:
        return None
    return ln.min_speed, en1991.design_speed(ln.max_speed, ln.design_speed_factor)


def acceleration_limit(inp: BridgeInput) -> tuple[float, str]:
    """Peak deck acceleration limit [m/s^2] and its reference."""
    b = inp.bridge
    if b.acceleration_limit is not None:
        return b.acceleration_limit, "input bridge.acceleration_limit"
    return (
        en1991.ACCELERATION_LIMITS[b.track],
        f"EN 1990 A2.4.4.2.1(4)P, {b.track.replace('_', ' ')} track",
    )


def solver_args(inp: BridgeInput) -> SolverArgs:
    """The one place that turns the input's train into the solver's train arguments."""
    b, tr = inp.bridge, inp.train
    return SolverArgs(
        EI=b.EI,
        rhoA=b.mass_per_length,
        span=b.span,
        n_axles=tr.n_axles,
        spacing=tr.spacing,
        axle_mass=tr.axle_mass,
    )


def range_grid_points(args: SolverArgs, v_lo: float, v_hi: float) -> int:
    """Speeds of the range sweep: RANGE_POINTS_PER_PEAK per relative peak width 1/(N + l/l_m)."""
    width = 1.0 / (args.n_axles + args.span / args.spacing)
    n = RANGE_POINTS_PER_PEAK * math.log(v_hi / v_lo) / width
    return int(min(MAX_RANGE_POINTS, max(MIN_RANGE_POINTS, n)))


def _steps(args: SolverArgs, n_modes: int, spp: int, speed: float) -> float:
    """RK4 steps of one passage at ``speed``: forced time / step, step = T_n / spp."""
    omega_top = eq.omega_n(n_modes, args.span, args.EI, args.rhoA)
    h = 2.0 * math.pi / omega_top / spp
    return (args.train_length + args.span) / speed / h + 2 * args.n_axles + 2


def _grid_steps(args: SolverArgs, n_modes: int, spp: int, lo: float, hi: float, n: int) -> float:
    """Sum of the steps over a geometric grid of n speeds in [lo, hi] (sum of 1/v in closed form)."""
    if n <= 1:
        return _steps(args, n_modes, spp, lo)
    r = (hi / lo) ** (1.0 / (n - 1))
    inv_sum = (1.0 - r**-n) / (1.0 - 1.0 / r) / lo  # sum_i 1/(lo r^i)
    per_inv_v = (_steps(args, n_modes, spp, 1.0) - 2 * args.n_axles - 2)  # steps at v = 1 m/s
    return per_inv_v * inv_sum + n * (2 * args.n_axles + 2)


def _search_steps(args: SolverArgs, n_modes: int, spp: int, lo: float, hi: float) -> tuple[int, float]:
    """Passages and steps of one solver.find_resonance over [lo, hi] (coarse grid + Brent)."""
    dlog = min(0.03, 0.5 / (args.n_axles + args.span / args.spacing))
    n_grid = max(9, math.ceil(math.log(hi / lo) / dlog) + 1)
    coarse = _grid_steps(args, n_modes, max(8, spp // 2), lo, hi, n_grid)
    fine = _FIND_RESONANCE_EVALS * _steps(args, n_modes, spp, math.sqrt(lo * hi))
    return n_grid + _FIND_RESONANCE_EVALS, coarse + fine


def estimate_work(
    inp: BridgeInput,
    args: SolverArgs,
    v_p: float,
    alpha_low: float,
    rng: tuple[float, float] | None,
    range_modes: int,
    range_points: int,
    confirm: bool,
) -> WorkEstimate | None:
    """Work of every passage the confirmation and the range sweep will run.

    A passage at speed v takes ((N-1) l_m + l)/v of forced time in RK4 steps of T_n/spp (T_n the
    period of the highest mode); each step costs STEP_COST (n modes, m masses on the span). Summed over the speeds of every stage. v_p: Eq. (23) j = 1 [m/s];
    alpha_low: min(alpha, alpha_mean) [-]. None when no solver run is asked for.
    """
    if not confirm:
        return None
    n, spp = inp.analysis.n_modes, STEPS_PER_PERIOD
    m = max(1, args.masses_on_span)
    stages: dict[str, float] = {}
    passages = 0
    lo, hi = SEARCH_LOW * alpha_low * v_p, SEARCH_HIGH * v_p

    def add(stage: str, p: int, steps: float, modes: int) -> None:
        nonlocal passages
        passages += p
        c0, c1, c2 = STEP_COST
        stages[stage] = stages.get(stage, 0.0) + steps * (c0 + c1 * modes + c2 * m * m)

    total_steps = 0.0
    for modes, s in ((n, spp), (n, 2 * spp), (min(n + 2, MAX_MODES), spp)):
        p, st = _search_steps(args, modes, s, lo, hi)
        add("confirmation", p, st, modes)
        total_steps += st
    st = 2 * _grid_steps(
        args, n, spp, SPECTRUM_RANGE[0] * v_p, SPECTRUM_RANGE[1] * v_p, SPECTRUM_POINTS
    )
    add("confirmation", 2 * SPECTRUM_POINTS, st, n)
    total_steps += st
    hist_steps = _steps(args, n, spp, alpha_low * v_p)
    add("confirmation", 3, 3 * hist_steps, n)
    total_steps += 3 * hist_steps
    if rng is not None:
        st = _grid_steps(args, range_modes, spp, rng[0], rng[1], range_points)
        p, st2 = _search_steps(args, range_modes, spp, rng[0], rng[1] * 1.0001)
        add("range sweep", range_points + 1, st + st2 / max(1, p) * _FIND_RESONANCE_EVALS, range_modes)
        total_steps += st
    history = 8.0 * hist_steps * (4 + 2 * args.n_axles)
    return WorkEstimate(
        passages=passages,
        steps=total_steps,
        work=sum(stages.values()),
        history_bytes=history,
        by_stage=stages,
    )


def refuse_if_too_large(case: Case) -> None:
    """Raise InputError (one line, naming the inputs to change) above MAX_WORK or MAX_HISTORY_BYTES."""
    est = case.estimate
    if est is None:
        return
    tr, an = case.input.train, case.input.analysis
    if est.work > MAX_WORK:
        worst = max(est.by_stage, key=lambda s: est.by_stage[s])
        raise InputError(
            f"{case.source}: the sweeps would take about {est.work * SECONDS_PER_UNIT / 60:.3g} min"
            f" ({est.passages} passages, {est.steps:.2g} RK4 steps, most in the {worst}), above"
            f" the cap of {MAX_WORK * SECONDS_PER_UNIT / 60:.0f} min: reduce analysis.n_modes"
            f" (= {an.n_modes}) or train.n_axles (= {tr.n_axles}), raise train.spacing"
            f" (= {tr.spacing:g} m) or line.min_speed, or set analysis.confirm: false"
        )
    if est.history_bytes > MAX_HISTORY_BYTES:
        raise InputError(
            f"{case.source}: one time history would need {est.history_bytes / 1024**3:.3g} GiB"
            f" (above the cap {MAX_HISTORY_BYTES / 1024**3:g} GiB): reduce train.n_axles"
            f" (= {tr.n_axles}) or analysis.n_modes (= {an.n_modes}), or set analysis.confirm: false"
        )


def _as_input(inp: BridgeInput | dict[str, Any] | str | Path) -> tuple[BridgeInput, str, str]:
    if isinstance(inp, BridgeInput):
        return inp, canonical_sha256(inp), "<input>"
    if isinstance(inp, dict):
        model = validate_input(inp)
        return model, canonical_sha256(model), "<input>"
    if isinstance(inp, (str, Path)):
        data, sha = read_input_file(inp)
        return validate_input(data, str(inp)), sha, str(inp)
    raise TypeError(
        f"check_bridge() takes a BridgeInput, a dict or a path, not {type(inp).__name__}"
    )


def build_case(
    inp: BridgeInput | dict[str, Any] | str | Path,
    *,
    confirm: bool | None = None,
    workers: int | None = None,
) -> Case:
    """Stage 1: validate, hash, resolve damping and the speed range, build the solver arguments,
    estimate the work and refuse a run the machine cannot finish (InputError)."""
    model, sha, source = _as_input(inp)
    args = solver_args(model)
    rng = speed_range(model)
    do_confirm = model.analysis.confirm if confirm is None else confirm
    try:
        w1 = eq.omega_n(1, args.span, args.EI, args.rhoA)
        f1 = eq.f_n(w1)
        be = eq.beta(args.axle_mass, args.rhoA, args.span)
        vp = eq.v_p(args.spacing, w1)
    except (ValueError, OverflowError) as exc:
        raise InputError(f"{source}: {exc}") from None
    wanted = max(model.analysis.n_modes, en1991.modes_for_acceleration(f1))
    modes = min(wanted, MAX_MODES)
    points = range_grid_points(args, *rng) if rng is not None else 0
    # the lowest alpha the search range uses: every mass on the span (a lower bound of both)
    a_low = 1.0 / math.sqrt(1.0 + be * max(args.masses_on_span, args.span / args.spacing))
    est = estimate_work(model, args, vp, a_low, rng, modes, points, do_confirm)
    case = Case(
        input=model,
        sha256=sha,
        source=source,
        damping=resolve_damping(model),
        speed_range=rng,
        solver=args,
        confirm=do_confirm,
        workers=workers,
        range_modes=modes,
        range_modes_wanted=wanted,
        range_points=points,
        estimate=est,
    )
    refuse_if_too_large(case)
    return case

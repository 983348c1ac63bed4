"""Simply supported Euler-Bernoulli beam crossed by a train of moving forces / masses / oscillators.

Model: Afghani Khoraskani, Mofid, Eftekhar Azam & Ebrahimzadeh Hassanabadi, Scientia Iranica A
23(6) 2016 ("the paper"), Eq. (1)-(22); moving oscillator after Yang, Tan & Bergman (2000).

UNIT / SIGN CONTRACT (holds for every public function and result of this package)
-------------------------------------------------------------------------------
* SI units throughout: m, kg, s, N (EI in N m^2, rhoA in kg/m, speeds in m/s, accelerations
  m/s^2, forces N, stiffness N/m, damping N s/m).
* Deflection, velocity and acceleration are positive DOWNWARD (the paper's W is positive
  upward; we report -W).  A train therefore gives positive w_mid, w_n and DAF.
* contact_force P_k(t) is the force mass k presses DOWN on the beam: M g when nothing moves
  (paper Eq. 1: P_k = M (g + eta d2W(X_k,t)/dt2) in the paper's upward sign).  It is NaN while the
  mass is off the span.  Wheel separation would be P_k < 0.
* Mass k = 0..N-1 is at X_k(t) = v t - k l_m, acts while 0 <= X_k <= l; first mass enters at
  t = 0; zero initial conditions.  Forced phase: 0 <= t <= ((N-1) l_m + l)/v.
* W_stat = M g l^3 / (48 EI) (exact static midspan deflection of one mass), w_n = w_mid / W_stat,
  DAF = max w_n over the forced phase (paper Sec. 4).

Numerics: mass-normalised modes w_i = sqrt(2/(rhoA l)) sin(i pi x/l), omega_i = (i pi/l)^2
sqrt(EI/rhoA) (paper Sec. 4).  Classical RK4 with a fixed number of steps per piece between the
sorted entry/exit event times (the coefficient matrices of Eq. 9 are continuous but have kinks
there), step <= T_top / steps_per_period, T_top = period of the highest mode included (or of the
suspension, if faster).  The DAF maximum between nodes is refined with the cubic Hermite
interpolant through (w_mid, dw_mid/dt), so sampling does not limit its accuracy.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace

import numba
import numpy as np

from . import _kernel as _k

__all__ = [
    "DEFAULT_STEPS_PER_PERIOD",
    "MAX_STEPS",
    "GRAVITY",
    "SimulationResult",
    "SweepResult",
    "ResonanceResult",
    "simulate",
    "sweep",
    "daf_spectrum",
    "find_resonance",
]

#: Default RK4 steps per period of the highest mode included.  Chosen so that the DAF is converged
#: to < 1e-4 relative: measured <= 6e-5 against steps_per_period=256 over Table 1 cases and
#: moving-force trains, 3 and 5 modes, v/v_p in 0.5..1.1 (the error is 4th order: the RK4 phase
#: error of the highest mode); see tests/test_solver_convergence.py.
DEFAULT_STEPS_PER_PERIOD = 24
#: Cap on the number of RK4 steps of one passage (forced phase + tail); above it ValueError.
MAX_STEPS = 5_000_000
#: Standard gravity, m/s^2 (DAF, w_n are independent of it; contact forces scale with it).
GRAVITY = 9.80665

#: Brent's absolute speed tolerance in find_resonance, as a fraction of rtol * v.
_XATOL_FRACTION = 0.5

_MODELS = {"force": _k.MODEL_FORCE, "mass": _k.MODEL_MASS, "oscillator": _k.MODEL_OSC}


@dataclass(frozen=True)
class SimulationResult:
    """Time history of one passage (SI units, deflection/acceleration positive downward).

    t             (nt,)   time, s (non-uniform only at event times; forced phase then tail)
    w_mid         (nt,)   midspan deflection W(l/2, t), m
    w_n           (nt,)   w_mid / W_stat, -
    acc_mid       (nt,)   midspan acceleration, m/s^2
    contact_force (N, nt) force mass k presses on the beam, N; NaN while mass k is off the span
    body_disp     (N, nt) body displacement (oscillator model; for mass/force: zeros on span),
                          m, positive down from its static position on a rigid track; NaN off span
    daf           max w_n over the forced phase (Hermite-refined)
    acc_max       max |acc_mid| over the forced phase (at nodes), m/s^2
    contact_min   min contact force of any mass on the span (at nodes), N
    t_forced_end  ((N-1) l_m + l)/v, s
    w_stat        M g l^3/(48 EI), m
    """

    t: np.ndarray
    w_mid: np.ndarray
    w_n: np.ndarray
    acc_mid: np.ndarray
    contact_force: np.ndarray
    body_disp: np.ndarray
    daf: float
    acc_max: float
    contact_min: float
    t_forced_end: float
    w_stat: float
    speed: float
    model: str
    n_modes: int
    steps_per_period: int


@dataclass(frozen=True)
class SweepResult:
    """Per-speed scalar results (arrays of the shape of ``speeds``).

    daf (-), acc_max (max |midspan acceleration| over the forced phase, m/s^2), contact_min
    (minimum contact force of any mass while on the span, N).
    """

    speeds: np.ndarray
    daf: np.ndarray
    acc_max: np.ndarray
    contact_min: np.ndarray
    w_stat: float
    model: str
    n_modes: int
    steps_per_period: int


@dataclass(frozen=True)
class ResonanceResult:
    """Speed of maximum DAF in [v_min, v_max] (m/s), its DAF, and the speeds evaluated.

    grid_speeds/grid_daf: refinement evaluations (full accuracy), sorted by speed;
    coarse_speeds/coarse_daf: the coarse grid (half steps_per_period).
    """

    speed: float
    daf: float
    grid_speeds: np.ndarray
    grid_daf: np.ndarray
    coarse_speeds: np.ndarray
    coarse_daf: np.ndarray
    n_evaluations: int


# --------------------------------------------------------------------------- validation


def _pos(name, value):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a positive number, got {value!r}") from None
    if not math.isfinite(x) or x <= 0.0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return x


def _nonneg(name, value):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a non-negative number, got {value!r}") from None
    if not math.isfinite(x) or x < 0.0:
        raise ValueError(f"{name} must be a non-negative finite number, got {value!r}")
    return x


def _int_range(name, value, lo, hi=None):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise ValueError(f"{name} must be an integer, got {value!r}")
    value = int(value)
    if value < lo or (hi is not None and value > hi):
        rng = f">= {lo}" if hi is None else f"in {lo}..{hi}"
        raise ValueError(f"{name} must be {rng}, got {value}")
    return value


@dataclass(frozen=True)
class _Setup:
    model: str
    code: int
    n: int
    N: int
    span: float
    rhoA: float
    EI: float
    omega: np.ndarray
    zeta: float
    mass: float
    spacing: float
    ks: float
    cs: float
    spp: int
    omega_top: float
    g: float

    @property
    def w_stat(self):
        return self.mass * self.g * self.span**3 / (48.0 * self.EI)

    def h_target(self):
        return 2.0 * math.pi / self.omega_top / self.spp

    def check_steps(self, speed, tail_time=0.0):
        t_end = ((self.N - 1) * self.spacing + self.span) / speed + tail_time
        est = t_end / self.h_target() + 2 * self.N + 2
        if est > MAX_STEPS:
            raise ValueError(
                f"speed={speed:g} m/s would need about {est:.3g} RK4 steps (> MAX_STEPS="
                f"{MAX_STEPS}); reduce n_modes, steps_per_period or tail_periods, or raise speed"
            )


def _setup(EI, rhoA, span, n_axles, spacing, axle_mass, model, n_modes, damping,
           steps_per_period, suspension_stiffness, suspension_damping, gravity):
    EI = _pos("EI", EI)
    rhoA = _pos("rhoA", rhoA)
    span = _pos("span", span)
    N = _int_range("n_axles", n_axles, 1)
    spacing = _pos("spacing", spacing) if N > 1 else (
        _pos("spacing", spacing) if spacing is not None else 1.0)
    mass = _pos("axle_mass", axle_mass)
    if model not in _MODELS:
        raise ValueError(f"model must be one of {sorted(_MODELS)}, got {model!r}")
    n = _int_range("n_modes", n_modes, 1, 50)
    zeta = _nonneg("damping", damping)
    if zeta >= 1.0:
        raise ValueError(f"damping (modal damping ratio) must be < 1, got {damping!r}")
    spp = _int_range("steps_per_period", steps_per_period, 4)
    g = _pos("gravity", gravity)
    ks = 0.0
    cs = 0.0
    omega = (np.arange(1, n + 1) * math.pi / span) ** 2 * math.sqrt(EI / rhoA)
    omega_top = float(omega[-1])
    if model == "oscillator":
        if suspension_stiffness is None:
            raise ValueError("suspension_stiffness is required for model='oscillator'")
        ks = _pos("suspension_stiffness", suspension_stiffness)
        cs = _nonneg("suspension_damping", suspension_damping)
        beta = mass / (rhoA * span)
        # bound of the fastest wheel-spring frequency (body on spring over the modal beam)
        om_s = math.sqrt(ks / mass * (1.0 + 2.0 * n * beta))
        # damper: keep h c_s (1/M + 2n/(rhoA l)) well inside the RK4 stability region
        om_c = cs / mass * (1.0 + 2.0 * n * beta)
        omega_top = max(omega_top, om_s, om_c)
    else:
        if suspension_stiffness is not None:
            _pos("suspension_stiffness", suspension_stiffness)
        _nonneg("suspension_damping", suspension_damping)
    return _Setup(model, _MODELS[model], n, N, span, rhoA, EI, omega, zeta, mass, spacing,
                  ks, cs, spp, omega_top, g)


def _speeds_array(speeds):
    try:
        arr = np.asarray(speeds, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("speeds must be an array of positive numbers") from None
    if arr.size == 0:
        raise ValueError("speeds must not be empty")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ValueError("speeds must all be positive and finite (m/s)")
    return arr


# --------------------------------------------------------------------------- public API


def simulate(*, EI, rhoA, span, n_axles, spacing, axle_mass, speed, model="mass", n_modes=3,
             damping=0.0, steps_per_period=DEFAULT_STEPS_PER_PERIOD, tail_periods=0.0,
             suspension_stiffness=None, suspension_damping=0.0, gravity=GRAVITY):
    """Time history of one passage of N equal axles (paper Eq. 1-22; oscillator: Yang et al. 2000).

    EI [N m^2], rhoA [kg/m], span l [m], n_axles N [-], spacing l_m [m], axle_mass M [kg],
    speed v [m/s]; model "mass" (Eq. 9-18, eta = 1), "force" (eta = 0) or "oscillator"
    (sprung body M on suspension_stiffness K_s [N/m] and suspension_damping c_s [N s/m] over a
    massless wheel in permanent contact); n_modes n in 1..50 (paper: 3); damping = modal damping
    ratio zeta [-] of every beam mode (adds 2 zeta omega_i to the modal damping); steps_per_period
    = RK4 steps per period of the highest mode (default DEFAULT_STEPS_PER_PERIOD);
    tail_periods = free vibration appended after the last exit, in periods T_1 of the bare beam
    (not part of DAF); gravity [m/s^2].

    Returns SimulationResult (positive DOWN; see the module contract).  DAF = max W(l/2,t)/W_stat
    over the forced phase, W_stat = M g l^3/(48 EI) (paper Sec. 4).
    """
    s = _setup(EI, rhoA, span, n_axles, spacing, axle_mass, model, n_modes, damping,
               steps_per_period, suspension_stiffness, suspension_damping, gravity)
    v = _pos("speed", speed)
    tail = _nonneg("tail_periods", tail_periods) * 2.0 * math.pi / float(s.omega[0])
    s.check_steps(v, tail)
    h = s.h_target()
    _, _, ns, _, _, _ = _k.pieces(s.N, s.spacing, s.span, v, h, tail)
    nt = int(ns.sum()) + 1
    t = np.empty(nt)
    w = np.empty(nt)
    a = np.empty(nt)
    p = np.full((s.N, nt), np.nan)
    z = np.full((s.N, nt), np.nan)
    wmax, amax, cmin, _ = _k.run(s.code, s.n, s.N, s.span, s.rhoA, s.omega, s.zeta, s.mass, s.g,
                                 v, s.spacing, s.ks, s.cs, h, tail, True, t, w, a, p, z)
    ws = s.w_stat
    for arr in (t, w, a, p, z):
        arr.setflags(write=False)
    wn = w / ws
    wn.setflags(write=False)
    return SimulationResult(
        t=t, w_mid=w, w_n=wn, acc_mid=a, contact_force=p, body_disp=z, daf=float(wmax / ws),
        acc_max=float(amax), contact_min=float(cmin),
        t_forced_end=((s.N - 1) * s.spacing + s.span) / v, w_stat=ws, speed=v, model=s.model,
        n_modes=s.n, steps_per_period=s.spp,
    )


def _n_threads():
    try:
        return max(1, min(int(numba.config.NUMBA_NUM_THREADS), len(os.sched_getaffinity(0))))
    except AttributeError:  # no sched_getaffinity (macOS, Windows)
        return max(1, min(int(numba.config.NUMBA_NUM_THREADS), os.cpu_count() or 1))


_POOL = None


def _pool():
    global _POOL
    if _POOL is None:
        _POOL = ThreadPoolExecutor(max_workers=_n_threads(), thread_name_prefix="solver")
    return _POOL


def _run_speeds(s, flat):
    """(w_max, acc_max, contact_min) for the 1-D speeds ``flat``: the GIL-free kernel, one call
    per speed, on interleaved subsets of the speeds, one per thread (in this thread if one)."""
    h = s.h_target()
    nv = flat.size
    wmax = np.empty(nv)
    amax = np.empty(nv)
    cmin = np.empty(nv)
    nth = min(_n_threads(), nv)
    d1 = np.empty(1)
    d2 = np.empty((1, 1))

    def part(j):
        for i in range(j, nv, nth):
            wmax[i], amax[i], cmin[i], _ = _k.run(
                s.code, s.n, s.N, s.span, s.rhoA, s.omega, s.zeta, s.mass, s.g, float(flat[i]),
                s.spacing, s.ks, s.cs, h, 0.0, False, d1, d1, d1, d2, d2)

    if nth == 1:
        part(0)
    else:
        for f in [_pool().submit(part, j) for j in range(nth)]:
            f.result()
    return wmax, amax, cmin


def _sweep_setup(s, speeds):
    arr = _speeds_array(speeds)
    s.check_steps(float(arr.min()))
    flat = np.ascontiguousarray(arr.ravel())
    wmax, amax, cmin = _run_speeds(s, flat)
    return arr, wmax.reshape(arr.shape), amax.reshape(arr.shape), cmin.reshape(arr.shape)


def sweep(*, EI, rhoA, span, n_axles, spacing, axle_mass, speeds, model="mass", n_modes=3,
          damping=0.0, steps_per_period=DEFAULT_STEPS_PER_PERIOD, suspension_stiffness=None,
          suspension_damping=0.0, gravity=GRAVITY):
    """DAF, peak midspan acceleration and minimum contact force for many speeds (batched).

    Same physical arguments and units as :func:`simulate` (paper Eq. 1-22); ``speeds`` [m/s] is an
    array of any shape.  Speeds run in parallel (GIL-free kernel, one thread per core).  Returns
    SweepResult with arrays of the shape of ``speeds``: daf [-] (Sec. 4 definition), acc_max [m/s^2] (max |acc_mid| over the
    forced phase, at RK4 nodes), contact_min [N] (min over masses on the span and nodes).
    """
    s = _setup(EI, rhoA, span, n_axles, spacing, axle_mass, model, n_modes, damping,
               steps_per_period, suspension_stiffness, suspension_damping, gravity)
    arr, wmax, amax, cmin = _sweep_setup(s, speeds)
    return SweepResult(speeds=arr.copy(), daf=wmax / s.w_stat, acc_max=amax, contact_min=cmin,
                       w_stat=s.w_stat, model=s.model, n_modes=s.n, steps_per_period=s.spp)


def daf_spectrum(*, EI, rhoA, span, n_axles, spacing, axle_mass, speeds, model="mass", n_modes=3,
                 damping=0.0, steps_per_period=DEFAULT_STEPS_PER_PERIOD, suspension_stiffness=None,
                 suspension_damping=0.0, gravity=GRAVITY):
    """DAF = max_t W(l/2,t)/W_stat over the forced phase for each speed (paper Sec. 4, Fig. 2-3).

    Units and arguments as :func:`sweep`; returns an ndarray of the shape of ``speeds``.
    """
    return sweep(EI=EI, rhoA=rhoA, span=span, n_axles=n_axles, spacing=spacing,
                 axle_mass=axle_mass, speeds=speeds, model=model, n_modes=n_modes,
                 damping=damping, steps_per_period=steps_per_period,
                 suspension_stiffness=suspension_stiffness,
                 suspension_damping=suspension_damping, gravity=gravity).daf


def _brent_min(f, a, b, xatol, maxiter=200):
    """Minimise f on [a, b] by Brent's method (golden section with parabolic steps).

    Brent, "Algorithms for Minimization without Derivatives" (1973), ch. 5. Written here rather
    than imported: scipy.optimize costs ~0.25 s of import time on every CLI run.
    """
    golden = 0.5 * (3.0 - math.sqrt(5.0))
    sqrt_eps = math.sqrt(2.2e-16)
    x = w = v = a + golden * (b - a)
    fx = fw = fv = f(x)
    d = e = 0.0
    for _ in range(maxiter):
        m = 0.5 * (a + b)
        tol = sqrt_eps * abs(x) + xatol / 3.0
        t2 = 2.0 * tol
        if abs(x - m) <= t2 - 0.5 * (b - a):
            break
        parabolic = False
        if abs(e) > tol:
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            e_prev, e = e, d
            if abs(p) < abs(0.5 * q * e_prev) and q * (a - x) < p < q * (b - x):
                d = p / q
                u = x + d
                if (u - a) < t2 or (b - u) < t2:
                    d = tol if x < m else -tol
                parabolic = True
        if not parabolic:
            e = (b - x) if x < m else (a - x)
            d = golden * e
        u = x + (d if abs(d) >= tol else (tol if d > 0 else -tol))
        fu = f(u)
        if fu <= fx:
            if u < x:
                b = x
            else:
                a = x
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v == x or v == w:
                v, fv = u, fu
    return x


def find_resonance(*, EI, rhoA, span, n_axles, spacing, axle_mass, v_min, v_max, model="mass",
                   n_modes=3, damping=0.0, rtol=1e-3, steps_per_period=DEFAULT_STEPS_PER_PERIOD,
                   n_grid=None, n_candidates=2, candidate_ratio=0.8, suspension_stiffness=None,
                   suspension_damping=0.0, gravity=GRAVITY):
    """Speed of maximum DAF in [v_min, v_max] (m/s) to relative tolerance ``rtol`` in speed.

    Paper Sec. 3-4 (resonance read off the DAF spectrum, Table 1).  Algorithm: a geometric coarse
    grid of ``n_grid`` speeds (default: step in ln v of min(0.03, 0.5/(N + l/l_m)), about a third
    of the width ~1.5/(N + l/l_m) of a train resonance peak, at least 9 points); the
    ``n_candidates`` best local maxima of the grid whose DAF is >= ``candidate_ratio`` times the
    best are each refined by Brent's bounded maximisation (``_brent_min``, absolute
    tolerance rtol*v/2) inside their bracket [v_(i-1), v_(i+1)]; about
    10 evaluations per candidate, candidates concurrently (one thread each).  The coarse grid runs
    at half the steps_per_period (min 8; it only ranks the grid points, DAF error < 1e-3); every
    refined DAF and the returned one use the full steps_per_period.  The refined candidate with
    the highest DAF wins, so a narrow peak missed by the coarse sampling cannot lock the search
    onto a lower local peak.  The coarse grid runs batched (parallel).

    Returns ResonanceResult(speed [m/s], daf [-], grid_speeds, grid_daf (every evaluation),
    coarse_speeds, coarse_daf, n_evaluations).
    """
    s = _setup(EI, rhoA, span, n_axles, spacing, axle_mass, model, n_modes, damping,
               steps_per_period, suspension_stiffness, suspension_damping, gravity)
    v_min = _pos("v_min", v_min)
    v_max = _pos("v_max", v_max)
    if not v_max > v_min:
        raise ValueError(f"v_max must be > v_min, got v_min={v_min!r}, v_max={v_max!r}")
    rtol = _pos("rtol", rtol)
    if rtol >= 0.5:
        raise ValueError(f"rtol must be < 0.5, got {rtol!r}")
    n_candidates = _int_range("n_candidates", n_candidates, 1)
    if n_grid is None:
        dlog = min(0.03, 0.5 / (s.N + s.span / s.spacing))
        n_grid = max(9, int(math.ceil(math.log(v_max / v_min) / dlog)) + 1)
    n_grid = _int_range("n_grid", n_grid, 3)
    s.check_steps(v_min)

    s_coarse = replace(s, spp=max(8, s.spp // 2))

    # coarse grid at half the time steps: it only has to rank the grid points
    vc = np.geomspace(v_min, v_max, n_grid)
    dc = _run_speeds(s_coarse, vc)[0] / s.w_stat
    # local maxima of the coarse grid (ends included), best first
    idx = [i for i in range(n_grid)
           if (i == 0 or dc[i] >= dc[i - 1]) and (i == n_grid - 1 or dc[i] >= dc[i + 1])]
    idx.sort(key=lambda i: -dc[i])
    idx = [i for i in idx[:n_candidates] if dc[i] >= candidate_ratio * dc[idx[0]]]
    brackets = [(vc[max(i - 1, 0)], vc[min(i + 1, n_grid - 1)]) for i in idx]

    def refine(bracket):
        """Brent's bounded maximisation of the full-accuracy DAF on one bracket."""
        lo, hi = bracket
        h = s.h_target()
        d1 = np.empty(1)
        d2 = np.empty((1, 1))
        seen = []

        def neg_daf(v):
            wm = _k.run(s.code, s.n, s.N, s.span, s.rhoA, s.omega, s.zeta, s.mass, s.g, float(v),
                        s.spacing, s.ks, s.cs, h, 0.0, False, d1, d1, d1, d2, d2)[0]
            seen.append((float(v), float(wm / s.w_stat)))
            return -seen[-1][1]

        _brent_min(neg_daf, lo, hi, xatol=_XATOL_FRACTION * rtol * lo)
        return seen

    # one candidate per thread; each evaluation is a single GIL-free kernel call
    if len(brackets) > 1 and _n_threads() > 1:
        evaluations = list(_pool().map(refine, brackets))
    else:
        evaluations = [refine(br) for br in brackets]
    best_v, best_d = None, -np.inf
    for seen in evaluations:
        for v_, d_ in seen:
            if d_ > best_d:
                best_v, best_d = v_, d_
    allv = np.array([v_ for seen in evaluations for v_, _ in seen])
    alld = np.array([d_ for seen in evaluations for _, d_ in seen])
    V, first = np.unique(allv, return_index=True)
    D = alld[first]
    order = np.argsort(V)
    return ResonanceResult(speed=float(best_v), daf=float(best_d), grid_speeds=V[order],
                           grid_daf=D[order], coarse_speeds=vc, coarse_daf=dc,
                           n_evaluations=int(V.size + vc.size))

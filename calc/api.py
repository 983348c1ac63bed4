"""check_bridge(): the closed form of [AK2016], its working, warnings and numerical confirmation.

Units: SI inside (m, kg, s, N, rad/s, Hz, m/s); km/h appears only in fields named ``*_kmh``.
The solver (numba, scipy) is imported only when a confirmation is asked for.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from calc import equations as eq
from calc.checks import resolve_damping, run_checks, solver_args, speed_range
from calc.inputs import InputError, canonical_sha256, read_input_file, validate_input
from calc.models import (
    Advisory,
    BridgeInput,
    CheckResult,
    Confirmation,
    Convergence,
    DampingInfo,
    Harmonic,
    History,
    OscillatorComparison,
    SolverSettings,
    Spectrum,
    WorkingStep,
)
from calc.static import static_max

CANCELLED_BELOW = 0.1
"""A harmonic whose cancellation factor |cos(pi j l/l_m)| is below this is 'suppressed'."""
NEAR_TIE = 0.01
"""Another train position within this fraction of the maximum static deflection is a near-tie."""
CONVERGED_PCT = 0.5
"""Convergence indicator: changes of peak DAF and alpha_true below this [%] count as converged."""
BETA_RANGE = (0.02, 0.20)
SPACING_RANGE = (0.3, 0.6)
PAPER_N = 15
SPECTRUM_RANGE = (0.3, 1.2)  # v/v_p of the plotted spectrum
SPECTRUM_POINTS = 141  # 0.64 % of v_p apart: >= 8 points across a train peak of N = 15
HISTORY_POINTS = 800
RTOL = 1e-3
CONVERGENCE_BRACKET = 0.05
"""Relative half-width of the speed bracket in which the convergence runs re-locate the peak."""
OMEGA_AGREEMENT = 2.0
"""[AK2016] Fig. 7: moving mass and moving oscillator agree for Omega >= 2."""

Progress = Callable[[float, str], None]


def _num(x: float, sig: int = 4) -> str:
    """A number for LaTeX: 4 significant digits, powers of ten as \\times 10^{n}."""
    if x == 0:
        return "0"
    e = math.floor(math.log10(abs(x)))
    if -3 <= e < 5:
        s = f"{x:.{max(sig - 1 - e, 0)}f}"
        if "." in s:
            s = s.rstrip("0").rstrip(".")
        return s
    m = x / 10**e
    ms = f"{m:.{sig - 1}f}".rstrip("0").rstrip(".")
    return rf"{ms}\times 10^{{{e}}}"


def _step(
    fn: Any,
    symbol: str,
    subst: str,
    value: float,
    unit: str,
    note: str = "",
    latex_symbol: str | None = None,
) -> WorkingStep:
    f: eq.Formula = fn.latex
    return WorkingStep(
        symbol=symbol,
        latex_symbol=latex_symbol or f.symbol,
        latex_expr=f.expression,
        latex_subst=subst,
        value=value,
        unit=unit,
        ref=f.ref,
        note=note,
    )


def _closed_form(inp: BridgeInput) -> dict[str, Any]:
    b, tr = inp.bridge, inp.train
    l, EI, rhoA, lm, M, N = b.span, b.EI, b.mass_per_length, tr.spacing, tr.axle_mass, tr.n_axles
    w1 = eq.omega_n(1, l, EI, rhoA)
    f1 = eq.f_n(w1)
    be = eq.beta(M, rhoA, l)
    st = static_max(N, lm / l)
    k = st.k
    a = eq.alpha(k, be)
    am = eq.alpha_mean(be, l, lm)

    harmonics = []
    for j in inp.analysis.harmonics:
        vp = eq.v_p(lm, w1, j)
        vr = eq.v_res(a, vp)
        vm = eq.v_res(am, vp)
        c = eq.cancellation(j, l, lm)
        harmonics.append(
            Harmonic(
                j=j,
                v_p=vp,
                v_p_kmh=eq.ms_to_kmh(vp),
                v_res=vr,
                v_res_kmh=eq.ms_to_kmh(vr),
                v_res_mean=vm,
                v_res_mean_kmh=eq.ms_to_kmh(vm),
                cancellation=c,
                amplitude=eq.resonance_amplitude(j, l, lm),
                cancelled=eq.is_cancelled(j, l, lm, CANCELLED_BELOW),
            )
        )
    live = [h for h in harmonics if not h.cancelled] or harmonics
    governing = max(live, key=lambda h: h.amplitude).j
    vp1 = eq.v_p(lm, w1, 1)

    working = [
        _step(
            eq.omega_n,
            "omega_1",
            rf"\left(\frac{{\pi}}{{{_num(l)}}}\right)^2\sqrt{{\frac{{{_num(EI)}}}{{{_num(rhoA)}}}}}",
            w1,
            "rad/s",
            latex_symbol=r"\omega_1",
        ),
        _step(eq.f_n, "f_1", rf"\frac{{{_num(w1)}}}{{2\pi}}", f1, "Hz", latex_symbol="f_1"),
        _step(eq.beta, "beta", rf"\frac{{{_num(M)}}}{{{_num(rhoA)}\cdot {_num(l)}}}", be, "-"),
        WorkingStep(
            symbol="k",
            latex_symbol="k",
            latex_expr=r"\#\{x_i \in (0,l)\}\ \text{at}\ \max_{s} \sum_i \delta_{mid}(x_i)",
            latex_subst=(
                r"\#\{"
                + r",\ ".join(rf"{_num(u * l)}\,\text{{m}}" for u in sorted(st.positions))
                + r"\}"
            ),
            value=float(k),
            unit="-",
            ref="[AK2016] §3, Eq. (24)",
            note=(
                f"exact search of the static midspan influence line over all positions of the"
                f" N = {N} masses at l_m/l = {lm / l:.4g}; maximum deflection"
                f" {st.deflection:.4f} W_stat with {k} masses on the span at the positions shown"
            ),
        ),
        _step(eq.alpha, "alpha", rf"\left(1 + {k}\cdot {_num(be)}\right)^{{-1/2}}", a, "-"),
        _step(
            eq.alpha_mean,
            "alpha_mean",
            rf"\left(1 + {_num(be)}\cdot\frac{{{_num(l)}}}{{{_num(lm)}}}\right)^{{-1/2}}",
            am,
            "-",
        ),
    ]
    for h in harmonics:
        working.append(
            _step(
                eq.v_p,
                f"v_p,{h.j}",
                rf"\frac{{{_num(lm)}\cdot {_num(w1)}}}{{2\pi\cdot {h.j}}}",
                h.v_p,
                "m/s",
                note=f"{h.v_p_kmh:.1f} km/h",
                latex_symbol=rf"v_{{p,{h.j}}}",
            )
        )
        working.append(
            _step(
                eq.v_res,
                f"v_res,{h.j}",
                rf"{_num(a)}\cdot {_num(h.v_p)}",
                h.v_res,
                "m/s",
                note=f"{h.v_res_kmh:.1f} km/h",
                latex_symbol=rf"v_{{res,{h.j}}}",
            )
        )
        working.append(
            _step(
                eq.cancellation,
                f"c_{h.j}",
                rf"\left|\cos\left(\frac{{\pi\cdot {h.j}\cdot {_num(l)}}}{{{_num(lm)}}}\right)\right|",
                h.cancellation,
                "-",
                note="suppressed" if h.cancelled else "",
                latex_symbol=rf"c_{{{h.j}}}",
            )
        )
    return dict(
        omega_1=w1,
        f_1=f1,
        beta=be,
        k=k,
        static=st,
        alpha=a,
        alpha_mean=am,
        v_p=vp1,
        v_res=eq.v_res(a, vp1),
        v_res_mean=eq.v_res(am, vp1),
        harmonics=harmonics,
        governing_harmonic=governing,
        working=working,
    )


def _warnings(inp: BridgeInput, cf: dict[str, Any], damping: DampingInfo) -> list[Advisory]:
    b, tr = inp.bridge, inp.train
    out: list[Advisory] = []
    be, k, st = cf["beta"], cf["k"], cf["static"]
    ratio = tr.spacing / b.span
    if not BETA_RANGE[0] <= be <= BETA_RANGE[1]:
        out.append(
            Advisory(
                code="beta_range",
                message=(
                    f"beta = {be:.3g} is outside the range the paper studied ({BETA_RANGE[0]}-"
                    f"{BETA_RANGE[1]}); Eq. (26) is not validated there, rely on the sweep."
                ),
            )
        )
    if not SPACING_RANGE[0] <= ratio <= SPACING_RANGE[1]:
        out.append(
            Advisory(
                code="spacing_range",
                message=(
                    f"l_m/l = {ratio:.3g} is outside the range the paper studied ({SPACING_RANGE[0]}-"
                    f"{SPACING_RANGE[1]}); Eq. (26) is not validated there, rely on the sweep."
                ),
            )
        )
    if tr.n_axles == 1:
        out.append(
            Advisory(
                code="single_mass",
                message=(
                    "a single mass gives no periodic excitation: v_p,j and v_res,j are the speeds at"
                    " which a train of this spacing would resonate, not resonances of this load."
                ),
            )
        )
    fits = math.floor(b.span / tr.spacing) + 1
    if tr.n_axles < fits:
        out.append(
            Advisory(
                code="train_short",
                message=(
                    f"N = {tr.n_axles} masses never fill the span ({fits} fit at spacing"
                    f" {tr.spacing:g} m); k is limited by N and no steady state forms."
                ),
            )
        )
    elif tr.n_axles < PAPER_N:
        out.append(
            Advisory(
                code="few_masses",
                message=(
                    f"N = {tr.n_axles} is below the trains the paper studied (N = 15, 25); resonance"
                    " builds up over fewer cycles and the peak is broader."
                ),
            )
        )
    others = {n: f for n, f in st.best_by_count.items() if n != k}
    if others:
        n2, f2 = max(others.items(), key=lambda kv: kv[1])
        if f2 >= st.deflection * (1 - NEAR_TIE):
            out.append(
                Advisory(
                    code="k_near_tie",
                    message=(
                        f"k is a near-tie: {n2} masses give {f2:.4f} W_stat against {st.deflection:.4f}"
                        f" with k = {k} ({100 * (1 - f2 / st.deflection):.2f} % less); alpha with"
                        f" k = {n2} would be {eq.alpha(n2, be):.4f}."
                    ),
                )
            )
    if inp.analysis.n_modes < 3:
        out.append(
            Advisory(
                code="few_modes",
                message=(f"n_modes = {inp.analysis.n_modes}; the paper used 3 modes."),
            )
        )
    if damping.zeta_mass > 0:
        out.append(
            Advisory(
                code="damping",
                message=(
                    f"damping ratio {damping.zeta_mass:g} > 0: the paper validated Eq. (26) without"
                    " damping; damping lowers the peaks and shifts the resonance speed little."
                ),
            )
        )
    if inp.line.max_speed is None:
        out.append(
            Advisory(
                code="no_speed_range",
                message=(
                    "line.max_speed is not given: the speed-range design checks (resonance in range,"
                    " deck acceleration, wheel contact) were not run."
                ),
            )
        )
    h1 = next((h for h in cf["harmonics"] if h.j == 1), None)
    if h1 is not None and h1.cancelled:
        out.append(
            Advisory(
                code="primary_cancelled",
                message=(
                    f"the primary resonance is suppressed (|cos(pi l/l_m)| = {h1.cancellation:.3f},"
                    f" l/l_m = {b.span / tr.spacing:.3g}); harmonic j = {cf['governing_harmonic']}"
                    " governs, and the sweep's primary peak is weak."
                ),
            )
        )
    return out


def _thin(t: Any, w: Any, n: int) -> tuple[list[float], list[float]]:
    import numpy as np

    t = np.asarray(t)
    w = np.asarray(w)
    if len(t) > n:
        idx = np.unique(
            np.concatenate([np.linspace(0, len(t) - 1, n).astype(int), [int(np.argmax(w))]])
        )
        t, w = t[idx], w[idx]
    return t.tolist(), w.tolist()


def _confirm(
    inp: BridgeInput, cf: dict[str, Any], damping: DampingInfo, progress: Progress | None
) -> Confirmation:
    import numpy as np

    import solver

    tr = inp.train
    n_modes = inp.analysis.n_modes
    args = solver_args(inp)
    z_m, z_f = damping.zeta_mass, damping.zeta_force
    vp = cf["v_p"]
    steps = solver.DEFAULT_STEPS_PER_PERIOD
    lo = 0.8 * min(cf["alpha"], cf["alpha_mean"]) * vp
    hi = 1.05 * vp

    def tell(frac: float, what: str) -> None:
        if progress is not None:
            progress(frac, what)

    tell(0.0, "primary moving-mass peak")
    mass_peak = dict(args, model="mass", rtol=RTOL, damping=z_m)
    peak = solver.find_resonance(
        **mass_peak, v_min=lo, v_max=hi, n_modes=n_modes, steps_per_period=steps
    )
    tell(0.2, "convergence: half time step")
    # The convergence runs re-locate the same peak, searched within CONVERGENCE_BRACKET of it.
    v0 = float(peak.speed)
    near = dict(
        v_min=max(lo, v0 / (1 + CONVERGENCE_BRACKET)), v_max=min(hi, v0 * (1 + CONVERGENCE_BRACKET))
    )
    peak_dt = solver.find_resonance(
        **mass_peak, **near, n_modes=n_modes, steps_per_period=2 * steps
    )
    tell(0.4, "convergence: two more modes")
    peak_m = solver.find_resonance(
        **mass_peak, **near, n_modes=min(n_modes + 2, 50), steps_per_period=steps
    )
    tell(0.6, "DAF spectra")
    speeds = np.linspace(SPECTRUM_RANGE[0] * vp, SPECTRUM_RANGE[1] * vp, SPECTRUM_POINTS)
    d_force = solver.daf_spectrum(
        **args, speeds=speeds, model="force", n_modes=n_modes, steps_per_period=steps, damping=z_f
    )
    tell(0.75, "DAF spectra")
    d_mass = solver.daf_spectrum(
        **args, speeds=speeds, model="mass", n_modes=n_modes, steps_per_period=steps, damping=z_m
    )
    tell(0.9, "time histories")
    histories = []
    for label, v in (
        ("true resonance v_true", peak.speed),
        ("Eq. (26) v_res", cf["v_res"]),
        ("moving force v_p", vp),
    ):
        h = solver.simulate(
            **args,
            speed=float(v),
            model="mass",
            n_modes=n_modes,
            steps_per_period=steps,
            damping=z_m,
        )
        t, w = _thin(h.t, h.w_n, HISTORY_POINTS)
        histories.append(History(label=label, speed=float(v), t=t, w_n=w, daf=float(h.daf)))
    osc = None
    if tr.suspension_stiffness is not None:
        tell(0.95, "moving oscillators")
        oargs = dict(
            args,
            suspension_stiffness=tr.suspension_stiffness,
            suspension_damping=tr.suspension_damping,
        )
        o_peak = solver.find_resonance(
            **oargs,
            v_min=0.6 * lo,
            v_max=hi,
            model="oscillator",
            n_modes=n_modes,
            rtol=RTOL,
            steps_per_period=steps,
            damping=z_m,
        )
        o_spec = solver.daf_spectrum(
            **oargs,
            speeds=speeds,
            model="oscillator",
            n_modes=n_modes,
            steps_per_period=steps,
            damping=z_m,
        )
        osc = OscillatorComparison(
            omega_ratio=eq.omega_ratio(tr.suspension_stiffness, tr.axle_mass, cf["omega_1"]),
            v_true=float(o_peak.speed),
            alpha_true=float(o_peak.speed) / vp,
            daf_true=float(o_peak.daf),
            speed_diff_pct=100.0 * (float(o_peak.speed) - float(peak.speed)) / float(peak.speed),
            daf_diff_pct=100.0 * (float(o_peak.daf) - float(peak.daf)) / float(peak.daf),
            daf_spectrum=np.asarray(o_spec).tolist(),
        )
    tell(1.0, "done")

    a_true = float(peak.speed) / vp
    edge = 2.0 * RTOL
    peak_inside = lo * (1 + edge) < float(peak.speed) < hi * (1 - edge)

    def pct(x: float, ref: float) -> float:
        return 100.0 * (x - ref) / ref

    conv = dict(
        daf_change_dt_pct=abs(pct(float(peak_dt.daf), float(peak.daf))),
        alpha_change_dt_pct=abs(pct(float(peak_dt.speed), float(peak.speed))),
        daf_change_modes_pct=abs(pct(float(peak_m.daf), float(peak.daf))),
        alpha_change_modes_pct=abs(pct(float(peak_m.speed), float(peak.speed))),
    )
    return Confirmation(
        alpha_true=a_true,
        v_true=float(peak.speed),
        peak_inside=peak_inside,
        v_true_kmh=eq.ms_to_kmh(float(peak.speed)),
        daf_true=float(peak.daf),
        daf_at_v_res=histories[1].daf,
        daf_at_v_p=histories[2].daf,
        err_eq26_pct=pct(cf["alpha"], a_true),
        err_mean_pct=pct(cf["alpha_mean"], a_true),
        spectrum=Spectrum(
            speeds=speeds.tolist(),
            daf_force=np.asarray(d_force).tolist(),
            daf_mass=np.asarray(d_mass).tolist(),
        ),
        histories=histories,
        settings=SolverSettings(
            n_modes=n_modes,
            steps_per_period=steps,
            damping=z_m,
            v_min=lo,
            v_max=hi,
            n_speeds=SPECTRUM_POINTS,
            rtol=RTOL,
        ),
        oscillator=osc,
        convergence=Convergence(**conv, converged=all(v < CONVERGED_PCT for v in conv.values())),
    )


def _as_input(inp: BridgeInput | dict[str, Any] | str | Path) -> tuple[BridgeInput, str]:
    if isinstance(inp, BridgeInput):
        return inp, canonical_sha256(inp)
    if isinstance(inp, dict):
        model = validate_input(inp)
        return model, canonical_sha256(model)
    if isinstance(inp, (str, Path)):
        data, sha = read_input_file(inp)
        return validate_input(data, str(inp)), sha
    raise TypeError(
        f"check_bridge() takes a BridgeInput, a dict or a path, not {type(inp).__name__}"
    )


def check_bridge(
    inp: BridgeInput | dict[str, Any] | str | Path,
    *,
    confirm: bool | None = None,
    progress: Progress | None = None,
) -> CheckResult:
    """Run the design check of one bridge and train.

    inp: a validated BridgeInput, a mapping in the YAML layout, or the path of a YAML file.
    confirm: run the moving-mass sweep (None: take ``analysis.confirm`` from the input).
    progress: optional callback ``progress(fraction, what)`` for the sweep.
    Raises calc.InputError (a ValueError) with a one-line message on bad input.
    """
    model, sha = _as_input(inp)
    source = str(inp) if isinstance(inp, (str, Path)) else "<input>"
    cf = _closed_form(model)
    damping = resolve_damping(model)
    warnings = _warnings(model, cf, damping)
    do_confirm = model.analysis.confirm if confirm is None else confirm
    try:
        confirmation = _confirm(model, cf, damping, progress) if do_confirm else None
    except ValueError as exc:  # the solver refuses (e.g. a run above its step cap)
        raise InputError(f"{source}: the numerical confirmation cannot run: {exc}") from None
    if confirmation is not None and not confirmation.peak_inside:
        c = confirmation
        warnings.append(
            Advisory(
                code="no_primary_peak",
                message=(
                    f"the moving-mass DAF has no peak inside the searched range"
                    f" {c.settings.v_min:.3g}-{c.settings.v_max:.3g} m/s: its maximum sits at the end,"
                    f" v = {c.v_true:.3g} m/s, so alpha_true = {c.alpha_true:.4f} is not a resonance"
                    " (a single mass, or a cancelled primary resonance); Eq. (26) is not confirmed."
                ),
            )
        )
    omega_s = None
    if model.train.suspension_stiffness is not None:
        omega_s = eq.omega_ratio(
            model.train.suspension_stiffness, model.train.axle_mass, cf["omega_1"]
        )
        if omega_s < OMEGA_AGREEMENT:
            o = confirmation.oscillator if confirmation is not None else None
            diff = (
                f"; for this bridge the oscillator's primary resonance is"
                f" {o.speed_diff_pct:+.2f} % in speed and {o.daf_diff_pct:+.1f} % in DAF from"
                " the moving-mass one"
                if o is not None
                else "; run the confirmation to compute the difference for this bridge"
            )
            warnings.append(
                Advisory(
                    code="suspension_soft",
                    message=(
                        f"Omega = sqrt(K_s/M)/omega_1 = {omega_s:.2f} < {OMEGA_AGREEMENT:g}: outside the"
                        " range where the paper found the moving-mass resonance speed close to the moving"
                        f" oscillator's (Fig. 7){diff}."
                    ),
                )
            )
    if do_confirm and progress is not None:
        progress(1.0, "design checks over the speed range")
    try:
        checks, range_sweep = run_checks(
            model, {**cf, "warnings": warnings}, confirmation, damping, sweep=do_confirm
        )
    except ValueError as exc:
        raise InputError(f"{source}: the speed-range sweep cannot run: {exc}") from None
    st = cf.pop("static")
    verifications = [c for c in checks if not c.informative]
    return CheckResult(
        input=model,
        input_sha256=sha,
        k_positions=[u * model.bridge.span for u in st.positions],
        k_best_by_count=st.best_by_count,
        warnings=warnings,
        damping=damping,
        suspension_omega=omega_s,
        speed_range=speed_range(model),
        confirmation=confirmation,
        range_sweep=range_sweep,
        checks=checks,
        passed=all(c.passed for c in verifications) if verifications else None,
        **cf,
    )

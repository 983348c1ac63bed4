"""Stage 2 of check_bridge(): the closed form of [AK2016] as a typed, frozen record.

Units: SI (m, kg, s, rad/s, Hz, m/s); km/h only in fields named ``*_kmh``. The working steps are
built from each equation's own LaTeX and substitution template (:mod:`calc.formulas`).

``analysis.harmonics`` chooses the rows of the harmonic table (``harmonics``); the primary
resonance j = 1 is always computed and checked (``checked``), and the governing harmonic is the
one of largest amplitude among the non-cancelled checked harmonics -- the only meaning of
"governing" in bridge-check.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from calc import equations as eq
from calc import signature as sig
from calc.case import Case, spectrum_peaks, wavelength_band
from calc.formulas import latex_number, working_step
from calc.models import Harmonic, ResonanceWavelength, TrainSummary, WorkingStep
from calc.static import StaticMax, static_max, static_max_axles

CANCELLED_BELOW = 0.1
"""A harmonic whose cancellation factor |cos(pi j l/l_m)| is below this is 'suppressed'."""

K_FORMULA = eq.Formula(
    symbol="k",
    expression=r"\#\{x_i \in (0,l)\}\ \text{at}\ \max_{s} \sum_i \delta_{mid}(x_i)",
    ref="[AK2016] §3, Eq. (24)",
    subst=r"\#\{${positions}\}",
)
"""Eq. (24)'s k: the masses on the span in the static position of largest midspan deflection."""

MASS_ON_SPAN_FORMULA = eq.Formula(
    symbol=r"\sum_{on} M_i",
    expression=r"\sum M_i\ \text{on the span at}\ \max_{s} \sum_i P_i\,\delta_{mid}(x_i)",
    ref="[AK2016] §3, Eq. (24), generalised",
    subst=r"${masses}",
)
"""The generalised k: axle mass on the span in the static position of largest deflection."""

WAVELENGTH_FORMULA = eq.Formula(
    symbol=r"\lambda_1",
    # \Bigl| \Bigr|: ziamath stretches \left| \right| around a \sum to ~2000 px
    expression=r"\text{longest strong peak of}\ \Bigl|\sum_i P_i e^{i 2\pi x_i/\lambda}\Bigr|",
    ref="EN 1991-2 Annex E (train signature); [YYH1997]",
)
"""The dominant resonance wavelength of a train that is not the paper's."""

MAX_ROWS = 12
"""At most this many resonance wavelengths are reported."""
HARMONIC_MATCH = 0.01
"""A wavelength within this relative distance of lambda_1 / j is labelled harmonic j."""


@dataclass(frozen=True)
class ClosedForm:
    """Everything the closed form gives (SI); the same names as the fields of CheckResult."""

    omega_1: float
    f_1: float
    beta: float
    k: int
    static: StaticMax
    alpha: float
    alpha_mean: float
    v_p: float
    v_res: float
    v_res_mean: float
    harmonics: tuple[Harmonic, ...]
    """Rows of the harmonic table: the harmonics the input asks for."""
    checked: tuple[Harmonic, ...]
    """The harmonics the checks use: the requested ones and always j = 1."""
    governing_harmonic: int
    working: tuple[WorkingStep, ...]
    uniform: bool = True
    """True for the paper's train (equal masses at equal spacing): the paper's closed form."""
    wavelength_1: float = math.nan
    """lambda_1 [m]: l_m of the paper's train, else the dominant peak of the train spectrum."""
    mass_on_span: float = math.nan
    """Axle mass on the span at the static maximum [kg] (k M for the paper's train)."""
    m_bar: float = math.nan
    """Mean train mass per length [kg/m] (M / l_m for the paper's train)."""
    rows: tuple[ResonanceWavelength, ...] = ()
    """Resonances of the train on the span, longest wavelength first."""

    def harmonic(self, j: int) -> Harmonic | None:
        """The checked harmonic j, or None."""
        return next((h for h in self.checked if h.j == j), None)

    @property
    def primary(self) -> Harmonic:
        """Harmonic j = 1 (always computed)."""
        h = self.harmonic(1)
        assert h is not None
        return h


def _harmonic(j: int, l: float, lm: float, w1: float, a: float, am: float) -> Harmonic:
    vp = eq.v_p(lm, w1, j)
    vr = eq.v_res(a, vp)
    vm = eq.v_res(am, vp)
    return Harmonic(
        j=j,
        v_p=vp,
        v_p_kmh=eq.ms_to_kmh(vp),
        v_res=vr,
        v_res_kmh=eq.ms_to_kmh(vr),
        v_res_mean=vm,
        v_res_mean_kmh=eq.ms_to_kmh(vm),
        cancellation=eq.cancellation(j, l, lm),
        amplitude=eq.resonance_amplitude(j, l, lm),
        cancelled=eq.is_cancelled(j, l, lm, CANCELLED_BELOW),
    )


def governing(harmonics: tuple[Harmonic, ...]) -> int:
    """The harmonic of largest amplitude among the non-cancelled ones (all, if all cancel)."""
    live = [h for h in harmonics if not h.cancelled] or list(harmonics)
    return max(live, key=lambda h: h.amplitude).j


def closed_form(case: Case) -> ClosedForm:
    """Stage 2: Eq. (23)-(26), the static k, alpha-bar, the harmonics and their working.

    The paper's train gets the paper's closed form; any other train the generalised one
    (:func:`closed_form_general`)."""
    s = case.solver
    if not s.uniform:
        return closed_form_general(case)
    l, EI, rhoA, lm, M, N = s.span, s.EI, s.rhoA, s.spacing, s.axle_mass, s.n_axles
    w1 = eq.omega_n(1, l, EI, rhoA)
    f1 = eq.f_n(w1)
    be = eq.beta(M, rhoA, l)
    st = static_max(N, lm / l)
    k = st.k
    a = eq.alpha(k, be)
    am = eq.alpha_mean(be, l, lm)
    wanted = case.input.analysis.harmonics
    checked = tuple(_harmonic(j, l, lm, w1, a, am) for j in sorted({1, *wanted}))
    rows = tuple(h for h in checked if h.j in wanted)
    vp1 = eq.v_p(lm, w1, 1)

    positions = r",\ ".join(
        rf"{latex_number(u * l, trim=True)}\,\text{{m}}" for u in sorted(st.positions)
    )
    working = [
        working_step(eq.omega_n, w1, symbol="omega_1", unit="rad/s", latex_symbol=r"\omega_1",
                     n="", span=l, EI=EI, rhoA=rhoA),
        working_step(eq.f_n, f1, symbol="f_1", unit="Hz", latex_symbol="f_1", omega=w1),
        working_step(eq.beta, be, symbol="beta", unit="-", axle_mass=M, rhoA=rhoA, span=l),
        working_step(
            K_FORMULA,
            float(k),
            symbol="k",
            unit="-",
            positions=positions,
            note=(
                f"exact search of the static midspan influence line over all positions of the"
                f" N = {N} masses at l_m/l = {lm / l:.4g}; maximum deflection"
                f" {st.deflection:.4f} W_stat with {k} masses on the span at the positions shown"
            ),
        ),
        working_step(eq.alpha, a, symbol="alpha", unit="-", k=k, beta=be),
        working_step(eq.alpha_mean, am, symbol="alpha_mean", unit="-", beta=be, span=l,
                     spacing=lm),
    ]
    for h in rows:
        working += [
            working_step(eq.v_p, h.v_p, symbol=f"v_p,{h.j}", unit="m/s",
                         note=f"{h.v_p_kmh:.1f} km/h", latex_symbol=rf"v_{{p,{h.j}}}",
                         spacing=lm, omega_1=w1, j=h.j),
            working_step(eq.v_res, h.v_res, symbol=f"v_res,{h.j}", unit="m/s",
                         note=f"{h.v_res_kmh:.1f} km/h", latex_symbol=rf"v_{{res,{h.j}}}",
                         alpha=a, v_p=h.v_p),
            working_step(eq.cancellation, h.cancellation, symbol=f"c_{h.j}", unit="-",
                         note="suppressed" if h.cancelled else "",
                         latex_symbol=rf"c_{{{h.j}}}", j=h.j, span=l, spacing=lm),
        ]
    return ClosedForm(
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
        harmonics=rows,
        checked=checked,
        governing_harmonic=governing(checked),
        working=tuple(working),
        uniform=True,
        wavelength_1=lm,
        mass_on_span=k * M,
        m_bar=M / lm,
        rows=_uniform_rows(case, f1, a, am, checked),
    )


def _row(
    case: Case,
    lam: float,
    relative: float,
    j: int | None,
    f1: float,
    a: float,
    am: float,
    suppressed: bool,
) -> ResonanceWavelength:
    """One resonance wavelength with its speed, DER factor, both corrections and DER/LIR."""
    s = case.solver
    tr = case.train_axles()
    v = f1 * lam
    z = case.damping.zeta_force
    return ResonanceWavelength(
        wavelength=lam,
        relative=relative,
        harmonic=j,
        v=v,
        v_kmh=eq.ms_to_kmh(v),
        der_factor=float(sig.A_DER(s.span / lam)),
        cancellation=float(sig.cancellation_DER(s.span, lam)),
        suppressed=bool(suppressed),
        v_res_k=a * v,
        v_res_mean=am * v,
        a_der=float(sig.a_max_DER(tr.positions, tr.loads, s.span, s.rhoA, f1, z, v)),
        a_lir=float(sig.a_max_LIR(tr.positions, tr.loads, s.span, s.rhoA, f1, z, v)),
    )


def _j_max(case: Case, f1: float, lam1: float) -> int:
    """Highest harmonic j of lambda_1 to list: the requested ones, and down to the lowest speed."""
    j = max(case.input.analysis.harmonics)
    if case.speed_range is not None:
        j = max(j, math.floor(f1 * lam1 / case.speed_range[0]))
    return max(1, min(j, MAX_ROWS))


def _uniform_rows(
    case: Case, f1: float, a: float, am: float, checked: tuple[Harmonic, ...]
) -> tuple[ResonanceWavelength, ...]:
    """The paper's train: its spectrum peaks are exactly lambda = l_m / j, all of strength 1."""
    s = case.solver
    by_j = {h.j: h for h in checked}
    rows = []
    for j in range(1, _j_max(case, f1, s.spacing) + 1):
        h = by_j.get(j)
        cancelled = (
            h.cancelled
            if h is not None
            else eq.is_cancelled(j, s.span, s.spacing, CANCELLED_BELOW)
        )
        rows.append(_row(case, s.spacing / j, 1.0, j, f1, a, am, cancelled))
    return tuple(rows)


def _general_rows(case: Case, f1: float, a: float, am: float) -> tuple[ResonanceWavelength, ...]:
    """Peaks of the train spectrum (side lobes dropped) that resonate in the checked range (or
    down to lambda_1 / max harmonic without a range), strongest MAX_ROWS, longest first."""
    s = case.solver
    tr = case.train_axles()
    lam1 = s.spacing
    if tr.n_axles < 2:
        return (_row(case, lam1, 1.0, 1, f1, a, am, False),)
    band_lo, band_hi = wavelength_band(tr)
    lo = lam1 / max(case.input.analysis.harmonics)
    if case.speed_range is not None:
        lo = min(lo, case.speed_range[0] / f1)
    lo = max(0.95 * lo, band_lo)
    peaks = spectrum_peaks(tr, lo, max(band_hi, 1.05 * lam1))
    if case.speed_range is not None:
        v_lo, v_hi = case.speed_range
        peaks = [p for p in peaks if 0.8 * v_lo <= f1 * p.wavelength <= 1.2 * v_hi
                 or abs(p.wavelength / lam1 - 1) < HARMONIC_MATCH]
    # lambda_1 itself (as found by the case stage) replaces the peak it is, so that its row's
    # speed is v_p exactly
    peaks = [p for p in peaks if abs(p.wavelength / lam1 - 1) >= HARMONIC_MATCH]
    s1 = float(sig.S_train(tr.positions, tr.loads, lam1))
    top = sorted(peaks, key=lambda p: -p.relative)[: MAX_ROWS - 1]
    top.append(sig.ResonancePeak(lam1, s1, s1 / tr.total_load))
    rows = []
    for p in sorted(top, key=lambda p: -p.wavelength):
        ratio = lam1 / p.wavelength
        j = round(ratio)
        jj = j if j >= 1 and abs(ratio / j - 1) < HARMONIC_MATCH else None
        rows.append(_row(case, p.wavelength, p.relative, jj, f1, a, am,
                         bool(sig.is_suppressed(s.span, p.wavelength))))
    return tuple(rows)


def _general_harmonic(
    j: int, l: float, lam1: float, f1: float, a: float, am: float, positions, loads
) -> Harmonic:
    """Harmonic j of a general train: v_p,j = f_1 lambda_1 / j; cancellation by the DER factor."""
    vp = eq.v_p_wavelength(f1, lam1, j)
    vr, vm = eq.v_res(a, vp), eq.v_res(am, vp)
    lam = lam1 / j
    rel = float(sig.S_train(positions, loads, lam)) / float(np.sum(loads))
    return Harmonic(
        j=j,
        v_p=vp,
        v_p_kmh=eq.ms_to_kmh(vp),
        v_res=vr,
        v_res_kmh=eq.ms_to_kmh(vr),
        v_res_mean=vm,
        v_res_mean_kmh=eq.ms_to_kmh(vm),
        cancellation=eq.cancellation_wavelength(j, l, lam1),
        amplitude=float(sig.A_DER(l / lam)) * rel,
        cancelled=bool(sig.is_suppressed(l, lam)),
    )


def closed_form_general(case: Case) -> ClosedForm:
    """Stage 2 for any train (axle list): v_p = f_1 lambda_1 / j, alpha_k from the axle mass on
    the span in the static position of maximum midspan deflection (exact influence-line search),
    alpha-bar from the mean train mass per length, cancellation by the DER factor."""
    s = case.solver
    tr = case.train_axles()
    l, EI, rhoA, lam1 = s.span, s.EI, s.rhoA, s.spacing
    w1 = eq.omega_n(1, l, EI, rhoA)
    f1 = eq.f_n(w1)
    st = static_max_axles(tr.positions, tr.loads, l, masses=tr.masses)
    k = st.k
    mass_on = st.mass_on_span
    be = (mass_on / k) / (rhoA * l)
    a = eq.alpha_k(mass_on, rhoA, l)
    if tr.n_axles >= 2:
        L_train = sig.train_length(tr.positions)
        mb = eq.m_bar(tr.total_mass, L_train)
        am = eq.alpha_bar(mb, rhoA)
    else:  # one axle: no stream of mass; its mass stays on the span while it crosses
        L_train, mb, am = l, tr.total_mass / l, a
    p_max = float(tr.loads.max())
    defl = st.deflection_EI / (p_max * l**3 / 48.0)
    static = StaticMax(
        k=k,
        lead_position=st.lead_position / l,
        positions=tuple(x / l for x in st.x_on_span),
        deflection=defl,
        best_by_count={k: defl},
    )
    wanted = case.input.analysis.harmonics
    checked = tuple(
        _general_harmonic(j, l, lam1, f1, a, am, tr.positions, tr.loads)
        for j in sorted({1, *wanted})
    )
    rows = tuple(h for h in checked if h.j in wanted)
    vp1 = eq.v_p_wavelength(f1, lam1, 1)
    masses = r"+".join(
        latex_number(float(tr.masses[i]), trim=True) for i in st.on_span[:6]
    ) + (r"+\dots" if k > 6 else "")
    working = [
        working_step(eq.omega_n, w1, symbol="omega_1", unit="rad/s", latex_symbol=r"\omega_1",
                     n="", span=l, EI=EI, rhoA=rhoA),
        working_step(eq.f_n, f1, symbol="f_1", unit="Hz", latex_symbol="f_1", omega=w1),
        working_step(
            WAVELENGTH_FORMULA, lam1, symbol="lambda_1", unit="m",
            note=(
                f"{tr.name}: the longest peak of the train spectrum with S/sum P >="
                " 0.4 (side lobes dropped); it replaces l_m of Eq. (23)"
            ),
        ),
        working_step(
            MASS_ON_SPAN_FORMULA, mass_on, symbol="m_on", unit="kg", masses=masses,
            note=(
                f"exact search of the static midspan influence line over all positions of the"
                f" {tr.n_axles} axles: {k} axles on the span, lead axle at"
                f" {st.lead_position:.3f} m; it replaces k M of Eq. (25)"
            ),
        ),
        working_step(eq.alpha_k, a, symbol="alpha", unit="-", mass_on_span=mass_on, rhoA=rhoA,
                     span=l),
        working_step(eq.m_bar, mb, symbol="m_bar", unit="kg/m", total_mass=tr.total_mass,
                     length=L_train),
        working_step(eq.alpha_bar, am, symbol="alpha_mean", unit="-", m_bar=mb, rhoA=rhoA),
    ]
    for h in rows:
        working += [
            working_step(eq.v_p_wavelength, h.v_p, symbol=f"v_p,{h.j}", unit="m/s",
                         note=f"{h.v_p_kmh:.1f} km/h", latex_symbol=rf"v_{{p,{h.j}}}",
                         f_1=f1, wavelength=lam1, j=h.j),
            working_step(eq.v_res, h.v_res, symbol=f"v_res,{h.j}", unit="m/s",
                         note=f"{h.v_res_kmh:.1f} km/h", latex_symbol=rf"v_{{res,{h.j}}}",
                         alpha=a, v_p=h.v_p),
            working_step(eq.cancellation_wavelength, h.cancellation, symbol=f"c_{h.j}",
                         unit="-", note="suppressed" if h.cancelled else "",
                         latex_symbol=rf"c_{{{h.j}}}", j=h.j, span=l, wavelength=lam1),
        ]
    return ClosedForm(
        omega_1=w1,
        f_1=f1,
        beta=be,
        k=k,
        static=static,
        alpha=a,
        alpha_mean=am,
        v_p=vp1,
        v_res=eq.v_res(a, vp1),
        v_res_mean=eq.v_res(am, vp1),
        harmonics=rows,
        checked=checked,
        governing_harmonic=governing(checked),
        working=tuple(working),
        uniform=False,
        wavelength_1=lam1,
        mass_on_span=mass_on,
        m_bar=mb,
        rows=_general_rows(case, f1, a, am),
    )


def train_summary(case: Case) -> TrainSummary:
    """The train the check ran, for the result and the note."""
    tr = case.train_axles()
    return TrainSummary(
        name=tr.name,
        source=tr.source,
        form=case.input.train.form,
        uniform=case.solver.uniform,
        n_axles=tr.n_axles,
        length=tr.length,
        total_load=tr.total_load,
        max_load=float(tr.loads.max()),
        positions=tr.positions.tolist(),
        loads=tr.loads.tolist(),
        file_sha256=case.train_file_sha256,
    )

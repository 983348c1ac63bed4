"""Stage 2 of check_bridge(): the closed form of [AK2016] as a typed, frozen record.

Units: SI (m, kg, s, rad/s, Hz, m/s); km/h only in fields named ``*_kmh``. The working steps are
built from each equation's own LaTeX and substitution template (:mod:`calc.formulas`).

``analysis.harmonics`` chooses the rows of the harmonic table (``harmonics``); the primary
resonance j = 1 is always computed and checked (``checked``), and the governing harmonic is the
one of largest amplitude among the non-cancelled checked harmonics -- the only meaning of
"governing" in bridge-check.
"""

from __future__ import annotations

from dataclasses import dataclass

from calc import equations as eq
from calc.case import Case
from calc.formulas import latex_number, working_step
from calc.models import Harmonic, WorkingStep
from calc.static import StaticMax, static_max

CANCELLED_BELOW = 0.1
"""A harmonic whose cancellation factor |cos(pi j l/l_m)| is below this is 'suppressed'."""

K_FORMULA = eq.Formula(
    symbol="k",
    expression=r"\#\{x_i \in (0,l)\}\ \text{at}\ \max_{s} \sum_i \delta_{mid}(x_i)",
    ref="[AK2016] §3, Eq. (24)",
    subst=r"\#\{${positions}\}",
)
"""Eq. (24)'s k: the masses on the span in the static position of largest midspan deflection."""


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
    """Stage 2: Eq. (23)-(26), the static k, alpha-bar, the harmonics and their working."""
    s = case.solver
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
    )

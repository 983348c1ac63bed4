"""Static midspan effects of a simply supported span: Load Model 71 and any axle list.

Unit and sign contract (stated once): SI throughout -- span L and positions in m, loads in N,
line loads in N/m, EI in N m^2, moments in N m, deflections in m. Loads act downward and are
positive; a sagging moment and a downward deflection are positive.

Train position: the coordinate s [m, from the left support] of the train's reference point. An
axle listed at position p (distance behind the reference point, e.g. from the leading axle) is at
x = s - p on the span; only axles with 0 < x < L load it. For LM71 the position returned is the
shift of the axle group's centre from midspan (0 = centred), which by symmetry is reported >= 0.

Influence lines at midspan of a simply supported span (any strength-of-materials text), with
u = min(x, L - x):

    moment      eta_M(x) = u / 2
    deflection  eta_w(x) = u (3 L^2 - 4 u^2) / (48 EI)

Maxima are exact, not sampled. The moment of point loads is piecewise linear in s with concave
kinks only where an axle crosses midspan, so its maximum has an axle at midspan (every such
position is evaluated). Everything else (LM71 moment: piecewise quadratic; deflection of point
loads: piecewise cubic; LM71 deflection: piecewise quartic) is maximised piece by piece between
the positions where a load or a load edge crosses a support or midspan: on each piece the effect
is a polynomial, reconstructed exactly from samples, whose stationary points are solved. The
deflection of point loads uses :func:`calc.static.static_max_axles`, the same exact search.

Load Model 71: EN 1991-2:2003 §6.3.2 and Fig. 6.1 -- four 250 kN axles at 1.6 m, 80 kN/m on
both sides without length limit, all multiplied by the classification factor alpha (6.3.2(3)).
The 80 kN/m stops 0.8 m beyond the outer axles, so the axle group occupies 6.4 m (the 0.8 m
clearance is taken from the 6.4 m group length of the project brief; verify against Fig. 6.1).
On a simply supported span every midspan influence ordinate is >= 0, so the most unfavourable
UDL covers all of the span outside the group.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

LM71_AXLE_LOAD = 250e3
"""Q_vk, characteristic axle load of LM71 [N], EN 1991-2 §6.3.2 Fig. 6.1."""
LM71_AXLE_SPACING = 1.6
"""Axle spacing of LM71 [m], EN 1991-2 Fig. 6.1."""
LM71_UDL = 80e3
"""q_vk, characteristic distributed load of LM71 [N/m], EN 1991-2 Fig. 6.1."""
LM71_GROUP_LENGTH = 6.4
"""Length of the LM71 axle group with no UDL [m]: 0.8 + 3 x 1.6 + 0.8 (see module docstring)."""
LM71_AXLE_OFFSETS = (-2.4, -0.8, 0.8, 2.4)
"""Axle positions of LM71 relative to the centre of the axle group [m]."""


class MidspanEffects(NamedTuple):
    """Maximum static midspan effects and where the load stands when each occurs."""

    moment: float
    """Maximum midspan bending moment [N m]."""
    moment_position: float
    """Train position [m] giving it (see the module docstring for its meaning)."""
    deflection: float
    """Maximum midspan deflection [m] (positive downward)."""
    deflection_position: float
    """Train position [m] giving it."""


def _check_span_EI(span: float, EI: float) -> None:
    for name, v in (("span", span), ("EI", EI)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a positive finite number, got {v!r}")


def _eta_M(x: np.ndarray, span: float) -> np.ndarray:
    """Midspan moment influence line [m] for a unit load at x [m]."""
    u = np.minimum(x, span - x)
    return np.where((x > 0.0) & (x < span), 0.5 * u, 0.0)


def _eta_w(x: np.ndarray, span: float, EI: float) -> np.ndarray:
    """Midspan deflection influence line [m/N] for a unit load at x [m]."""
    u = np.minimum(x, span - x)
    return np.where((x > 0.0) & (x < span), u * (3.0 * span**2 - 4.0 * u**2) / (48.0 * EI), 0.0)


def _int_eta_M(x: np.ndarray, span: float) -> np.ndarray:
    """Integral of eta_M from 0 to x [m^2]; x is clipped to [0, L]."""
    x = np.clip(x, 0.0, span)
    left = 0.25 * x**2
    r = span - x
    right = span**2 / 8.0 - 0.25 * r**2  # total L^2/8 minus the mirror-image left part
    return np.where(x <= 0.5 * span, left, right)


def _int_eta_w(x: np.ndarray, span: float, EI: float) -> np.ndarray:
    """Integral of eta_w from 0 to x [m^2/N]; x is clipped to [0, L]."""
    x = np.clip(x, 0.0, span)

    def half(a: np.ndarray) -> np.ndarray:
        return (1.5 * span**2 * a**2 - a**4) / (48.0 * EI)

    total = 5.0 * span**4 / (384.0 * EI)
    return np.where(x <= 0.5 * span, half(x), total - half(span - x))


@functools.cache
def _fit_matrix(degree: int) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev nodes t in (-1, 1) and the least-squares fit matrix of a degree-``degree``
    polynomial through them (coefficients = values @ matrix.T): the same for every piece."""
    n_samp = 2 * degree + 1
    t = np.cos(np.pi * (np.arange(n_samp) + 0.5) / n_samp)
    return t, np.linalg.pinv(np.polynomial.polynomial.polyvander(t, degree))


def _maximise(
    effect: Callable[[np.ndarray], np.ndarray], breaks: np.ndarray, degree: int
) -> tuple[float, float]:
    """Exact maximum of a piecewise polynomial effect(s) of at most `degree` between `breaks`.

    Returns (maximum, s at the maximum). Ties are resolved to the smallest s.
    """
    breaks = np.unique(breaks)
    cands = [breaks]
    t, fit = _fit_matrix(degree)
    width = breaks[-1] - breaks[0]
    npoly = np.polynomial.polynomial
    a, b = breaks[:-1], breaks[1:]
    keep = b - a > 1e-12 * max(width, 1.0)
    mids, halves = 0.5 * (a + b)[keep], 0.5 * (b - a)[keep]
    # every piece sampled in one call; exact fit: the effect is this polynomial on each piece
    values = effect((mids[:, None] + halves[:, None] * t[None, :]).ravel()).reshape(mids.size, -1)
    for mid, half, coef in zip(mids, halves, values @ fit.T, strict=True):
        der = npoly.polyder(coef)
        scale = np.max(np.abs(der))
        if scale == 0.0:
            continue
        # Drop leading coefficients that are rounding noise (they cancel between axles on the two
        # halves); kept, they put a spurious huge root in the companion matrix and spoil the rest.
        while der.size > 1 and abs(der[-1]) <= 1e-12 * scale:
            der = der[:-1]
        if der.size < 2:
            continue
        # Real parts of all roots (extra candidates cost nothing: each is evaluated exactly),
        # polished by Newton steps on the derivative.
        r = npoly.polyroots(der).real
        r = r[np.abs(r) <= 1.0 + 1e-6]
        der2 = npoly.polyder(der)
        with np.errstate(divide="ignore", invalid="ignore"):
            for _ in range(3):
                step = npoly.polyval(r, der) / npoly.polyval(r, der2)
                r = np.where(np.isfinite(step), r - step, r)
        r = r[np.abs(r) < 1.0]
        cands.append(mid + half * r)
    s_all = np.concatenate(cands)
    order = np.argsort(s_all, kind="stable")
    s_all = s_all[order]
    e_all = effect(s_all)
    i = int(np.argmax(e_all))
    return float(e_all[i]), float(s_all[i])


def static_midspan_effects(positions, loads, span: float, EI: float) -> MidspanEffects:
    """Maximum static midspan moment and deflection of an axle list over all train positions.

    positions: axle positions [m] behind the reference point (e.g. from the leading axle); loads:
    axle loads [N] (> 0), same length; span: L [m]; EI [N m^2]. The train passes the whole span.
    Returns MidspanEffects (moment [N m], its train position s [m], deflection [m], its s [m]);
    s is the coordinate of the reference point, axle i standing at x = s - positions[i].
    Exact (see the module docstring); simply supported span, midspan section.
    """
    _check_span_EI(span, EI)
    p = np.asarray(positions, dtype=float).ravel()
    P = np.asarray(loads, dtype=float).ravel()
    if p.size == 0:
        raise ValueError("positions must list at least one axle")
    if P.shape != p.shape:
        raise ValueError(f"loads must have one value per axle ({p.size}), got {P.size}")
    if not np.all(np.isfinite(p)):
        raise ValueError("positions must be finite numbers")
    if not (np.all(np.isfinite(P)) and np.all(P > 0)):
        raise ValueError("loads must be positive finite numbers (N, downward)")

    def moment(s: np.ndarray) -> np.ndarray:
        return _eta_M(s[:, None] - p[None, :], span) @ P

    s_m = 0.5 * span + p  # each axle in turn at midspan
    m_all = moment(s_m)
    i = int(np.argmax(m_all))
    # The deflection search is calc.static.static_max_axles (one exact piecewise-cubic search
    # serves both): it takes the axles sorted from the leading one, and its lead position s'
    # (leading axle at s' from the left support) is s - p_min here.
    from calc.static import static_max_axles

    order = np.argsort(p, kind="stable")
    st = static_max_axles(p[order], P[order], span)
    w_max = st.deflection_EI / EI
    s_w = st.lead_position + float(p[order][0])
    return MidspanEffects(float(m_all[i]), float(s_m[i]), float(w_max), float(s_w))


def _lm71_effect(shift: np.ndarray, span: float, eta, int_eta) -> np.ndarray:
    """Midspan effect of LM71 (alpha = 1) with the axle group centred at L/2 + shift."""
    c = 0.5 * span + np.asarray(shift, dtype=float)
    axles = sum(LM71_AXLE_LOAD * eta(c + a) for a in LM71_AXLE_OFFSETS)
    h = 0.5 * LM71_GROUP_LENGTH
    udl = LM71_UDL * (int_eta(c - h) + int_eta(np.full_like(c, span)) - int_eta(c + h))
    return axles + udl


def _lm71_breaks(span: float) -> np.ndarray:
    """Group shifts where an axle or a UDL edge crosses a support or midspan (plus the ends)."""
    h = 0.5 * LM71_GROUP_LENGTH
    edges = np.array([*LM71_AXLE_OFFSETS, -h, h])
    targets = np.array([-0.5 * span, 0.0, 0.5 * span])
    b = (targets[None, :] - edges[:, None]).ravel()
    hi = 0.5 * span + h  # beyond this the group is off the span: only the UDL remains
    return np.concatenate([[0.0, hi], b[(b > 0.0) & (b < hi)]])


def lm71_midspan_effects(span: float, EI: float, alpha: float = 1.0) -> MidspanEffects:
    """Maximum midspan moment and deflection of LM71 x alpha on a simply supported span.

    span: L [m]; EI [N m^2]; alpha: classification factor [-] (EN 1991-2 6.3.2(3); recommended
    1.0). Returns MidspanEffects with the moment [N m], deflection [m] and, as positions, the
    shift [m] of the axle group's centre from midspan that gives each (>= 0; by symmetry -shift
    gives the same). Spans shorter than the group are handled: only the axles on the span count
    and the UDL loads whatever part of the span lies outside the group.

    Note: the moment maximum is not in general the centred group -- for L >= 8 m it has an axle
    at midspan (shift 0.8 m) and exceeds the centred value by q_vk 0.8^2 / 2 = 25.6 kN m x alpha.
    For the deflection the centred group governs for the spans tested (L >= 6 m).
    """
    _check_span_EI(span, EI)
    if not (isinstance(alpha, (int, float)) and math.isfinite(alpha) and alpha > 0):
        raise ValueError(f"alpha must be a positive finite number, got {alpha!r}")
    breaks = _lm71_breaks(span)
    m, s_m = _maximise(
        lambda s: _lm71_effect(s, span, lambda x: _eta_M(x, span), lambda x: _int_eta_M(x, span)),
        breaks,
        2,
    )
    w, s_w = _maximise(
        lambda s: _lm71_effect(
            s, span, lambda x: _eta_w(x, span, EI), lambda x: _int_eta_w(x, span, EI)
        ),
        breaks,
        4,
    )
    return MidspanEffects(alpha * m, s_m, alpha * w, s_w)


def lm71_midspan_moment(span: float, alpha: float = 1.0) -> float:
    """Maximum midspan bending moment [N m] of LM71 x alpha on a simply supported span L [m].

    EN 1991-2 §6.3.2, load placed for the most unfavourable effect (see lm71_midspan_effects).
    """
    return lm71_midspan_effects(span, 1.0, alpha).moment


def lm71_midspan_deflection(span: float, EI: float, alpha: float = 1.0) -> float:
    """Maximum midspan deflection [m] of LM71 x alpha on a simply supported span L [m], EI [N m^2].

    EN 1991-2 §6.3.2, load placed for the most unfavourable effect (see lm71_midspan_effects).
    """
    return lm71_midspan_effects(span, EI, alpha).deflection


def lm71_centred_moment(span: float, alpha: float = 1.0) -> float:
    """Midspan moment [N m] of LM71 x alpha with the axle group centred at midspan, L [m].

    For L >= 6.4 m this is alpha [q L^2/8 - 3.2 q (L/2 - 1.6) + 2 Q (L/2 - 1.6)]: the UDL over the
    whole span less the 6.4 m under the group, plus the four axles (ordinates (L/2 - 0.8)/2 and
    (L/2 - 2.4)/2, two of each). Kept for comparison with the true maximum.
    """
    _check_span_EI(span, 1.0)
    return alpha * float(
        _lm71_effect(
            np.array([0.0]), span, lambda x: _eta_M(x, span), lambda x: _int_eta_M(x, span)
        )[0]
    )

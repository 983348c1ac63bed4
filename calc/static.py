"""Static train position of maximum midspan deflection, and k ([AK2016] §3, before Eq. 24).

k is "the maximum number of objects that can be simultaneously placed on the beam and will cause
the maximum static deflection". It is found here exactly from the midspan deflection influence line
of a simply supported span,

    delta(a) = P a (3 l^2 - 4 a^2) / (48 EI)   for 0 <= a <= l/2, symmetric about midspan,

by searching every train position. With positions normalised by l (u = a/l, d = l_m/l) the
midspan deflection of the train, in units of P l^3/(48 EI), is a cubic polynomial of the lead-axle
position s on every interval where no axle crosses a support or midspan. Its maximum on each
interval is at an end or at a root of the derivative, so the search is exact (no grid).
Positions in this module are in units of the span l unless a name says otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

_EDGE = 1e-9  # an axle closer than this (in units of l) to a support carries no load


@dataclass(frozen=True)
class StaticMax:
    """Result of the static search (positions in units of the span l)."""

    k: int
    """Number of axles on the span in the position of maximum midspan deflection."""
    lead_position: float
    """Position of the lead axle, u = x/l, in that position."""
    positions: tuple[float, ...]
    """Positions u = x/l of the axles on the span in that position."""
    deflection: float
    """Maximum midspan deflection in units of M g l^3/(48 EI) (1.0 = one axle at midspan)."""
    best_by_count: dict[int, float]
    """For each number of axles on the span, the largest midspan deflection it can give."""


def _g(u: float) -> float:
    """Midspan deflection influence line, in units of P l^3/(48 EI), for a load at u = a/l."""
    if u <= 0.0 or u >= 1.0:
        return 0.0
    if u > 0.5:
        u = 1.0 - u
    return u * (3.0 - 4.0 * u * u)


def _on_span(s: float, n_axles: int, d: float) -> list[float]:
    out = []
    for i in range(n_axles):
        u = s - i * d
        if _EDGE < u < 1.0 - _EDGE:
            out.append(u)
    return out


def _cubic_max(s_a: float, s_b: float, n_axles: int, d: float) -> list[float]:
    """Candidate positions (ends and stationary points) of the cubic on [s_a, s_b]."""
    mid = 0.5 * (s_a + s_b)
    A3 = A2 = A1 = 0.0
    for i in range(n_axles):
        c = i * d
        u = mid - c
        if not (0.0 < u < 1.0):
            continue
        # u(s) = p s + q on this interval, g = 3 u - 4 u^3 (left half) or with u -> 1 - u.
        p, q = (1.0, -c) if u <= 0.5 else (-1.0, 1.0 + c)
        A3 += -4.0 * p**3
        A2 += -12.0 * p * p * q
        A1 += 3.0 * p - 12.0 * p * q * q
    cands = [s_a, s_b]
    a, b, c0 = 3.0 * A3, 2.0 * A2, A1
    if abs(a) > 1e-14:
        disc = b * b - 4.0 * a * c0
        if disc >= 0.0:
            r = math.sqrt(disc)
            cands += [(-b + r) / (2.0 * a), (-b - r) / (2.0 * a)]
    elif abs(b) > 1e-14:
        cands.append(-c0 / b)
    return [s for s in cands if s_a <= s <= s_b]


def static_max(n_axles: int, spacing_ratio: float) -> StaticMax:
    """Exact search of the train position that maximises the static midspan deflection.

    n_axles: N (>= 1); spacing_ratio: l_m / l (> 0). Ties (equal maxima within 1e-9 relative)
    are resolved towards the larger number of axles on the span, as the paper's definition of k
    ("the maximum number of objects ... that will cause the maximum static deflection") asks.
    """
    if not (isinstance(n_axles, int) and n_axles >= 1):
        raise ValueError(f"n_axles must be an integer >= 1, got {n_axles!r}")
    d = spacing_ratio
    if not (math.isfinite(d) and d > 0):
        raise ValueError(f"spacing ratio l_m/l must be positive and finite, got {d!r}")
    breaks = sorted({i * d + e for i in range(n_axles) for e in (0.0, 0.5, 1.0)})
    best_by_count: dict[int, float] = {}
    best: tuple[float, int, float] | None = None  # (deflection, k, s)
    for s_a, s_b in zip(breaks[:-1], breaks[1:], strict=True):
        if s_b - s_a <= 0.0:
            continue
        for s in _cubic_max(s_a, s_b, n_axles, d):
            us = _on_span(s, n_axles, d)
            f = sum(_g(u) for u in us)
            k = len(us)
            if f > best_by_count.get(k, -1.0):
                best_by_count[k] = f
            if (
                best is None
                or f > best[0] * (1 + 1e-9)
                or (f >= best[0] * (1 - 1e-9) and k > best[1])
            ):
                best = (f, k, s)
    assert best is not None
    f, k, s = best
    return StaticMax(
        k=k,
        lead_position=s,
        positions=tuple(_on_span(s, n_axles, d)),
        deflection=f,
        best_by_count=dict(sorted(best_by_count.items())),
    )


@dataclass(frozen=True)
class StaticMaxAxles:
    """Static position of maximum midspan deflection of any axle list (SI, metres and newtons).

    The train runs from the support at x = 0 towards x = l; axle i (``positions[i]`` metres behind
    the leading axle) is at x = lead_position - positions[i].
    """

    lead_position: float
    """Position x of the leading axle from the entry support [m] in that position."""
    deflection_EI: float
    """Maximum midspan deflection times EI [N m^3] (divide by EI [N m^2] for metres, down)."""
    on_span: tuple[int, ...]
    """Indices of the axles on the span in that position (0 = leading axle)."""
    x_on_span: tuple[float, ...]
    """Positions x [m] from the entry support of those axles."""
    load_on_span: float
    """Sum of the loads of those axles [N]."""
    mass_on_span: float
    """Sum of the masses of those axles [kg] (the k-form mass of the generalised Eq. 25)."""

    @property
    def k(self) -> int:
        """Number of axles on the span in that position [-]."""
        return len(self.on_span)


def static_max_axles(positions, loads, span: float, masses=None) -> StaticMaxAxles:
    """Exact train position of maximum static midspan deflection for ANY axle list.

    positions: axle positions behind the leading axle [m] (sorted, leading axle first); loads:
    axle loads [N] (> 0); span: l [m]; masses: axle masses [kg] (default loads / G). The midspan
    influence line P a (3 l^2 - 4 a^2)/48 (a <= l/2, symmetric) makes the deflection a cubic of
    the lead position s between the breakpoints s = x_i, x_i + l/2, x_i + l; each cubic is
    maximised exactly (ends and stationary points), as in :func:`static_max`. Ties within 1e-9
    relative go to the position with more axles on the span (the paper's definition of k).
    For equal loads at equal spacing it reproduces :func:`static_max`.
    """
    import numpy as np

    from calc.equations import G

    x = np.asarray(positions, dtype=float)
    P = np.asarray(loads, dtype=float)
    if x.ndim != 1 or x.size == 0 or P.shape != x.shape:
        raise ValueError("positions and loads must be non-empty 1-D lists of the same length")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(P)) and np.all(P > 0)):
        raise ValueError("positions must be finite and loads finite and > 0")
    if np.any(np.diff(x) < 0):
        raise ValueError("positions must increase from the leading axle")
    if not (isinstance(span, (int, float)) and math.isfinite(span) and span > 0):
        raise ValueError(f"span must be a positive finite number, got {span!r}")
    M = P / G if masses is None else np.asarray(masses, dtype=float)
    if M.shape != x.shape:
        raise ValueError("masses must have one value per axle")
    # Normalised: u = a / l, loads / max load; deflection unit = P_max l^3 / 48.
    c = (x - x[0]) / span
    w = P / P.max()
    breaks = np.unique(np.concatenate([c, c + 0.5, c + 1.0]))
    s_a, s_b = breaks[:-1], breaks[1:]
    keep = s_b - s_a > 0.0
    s_a, s_b = s_a[keep], s_b[keep]
    # On each interval, with t = s - s_a: a_i = p t + q, p = +1 (left half) or -1 (right half,
    # using l - a), q = its value at t = 0. g = 3 a - 4 a^3 -> coefficients of t^3, t^2, t.
    u_mid = 0.5 * (s_a + s_b)[:, None] - c[None, :]
    on = (u_mid > 0.0) & (u_mid < 1.0)
    left = u_mid <= 0.5
    u_a = s_a[:, None] - c[None, :]
    p = np.where(left, 1.0, -1.0)
    q = np.where(left, u_a, 1.0 - u_a)
    ww = np.where(on, w[None, :], 0.0)
    A3 = (ww * (-4.0 * p**3)).sum(axis=1)
    A2 = (ww * (-12.0 * p * p * q)).sum(axis=1)
    A1 = (ww * (3.0 * p - 12.0 * p * q * q)).sum(axis=1)
    # Roots of 3 A3 t^2 + 2 A2 t + A1 = 0 inside [0, s_b - s_a].
    a, b, c0 = 3.0 * A3, 2.0 * A2, A1
    width = s_b - s_a
    cands = [s_a, s_b]
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = b * b - 4.0 * a * c0
        r = np.sqrt(np.where(disc >= 0.0, disc, np.nan))
        quad = np.abs(a) > 1e-14
        for sign in (1.0, -1.0):
            t = np.where(quad, (-b + sign * r) / (2.0 * a), -c0 / b)
            ok = np.isfinite(t) & (t > 0.0) & (t < width)
            cands.append(s_a[ok] + t[ok])
    s_all = np.unique(np.concatenate(cands))
    U = s_all[:, None] - c[None, :]
    onspan = (U > _EDGE) & (U < 1.0 - _EDGE)
    Um = np.minimum(U, 1.0 - U)
    f = np.where(onspan, w[None, :] * Um * (3.0 - 4.0 * Um * Um), 0.0).sum(axis=1)
    counts = onspan.sum(axis=1)
    fmax = f.max()
    tied = np.flatnonzero(f >= fmax * (1.0 - 1e-9))
    best = tied[np.argmax(counts[tied])]  # most axles among the (near-)equal maxima
    idx = np.flatnonzero(onspan[best])
    s = float(s_all[best])
    return StaticMaxAxles(
        lead_position=s * span,
        deflection_EI=float(f[best]) * float(P.max()) * span**3 / 48.0,
        on_span=tuple(int(i) for i in idx),
        x_on_span=tuple(float(v) for v in (s - c[idx]) * span),
        load_on_span=float(P[idx].sum()),
        mass_on_span=float(M[idx].sum()),
    )

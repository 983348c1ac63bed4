"""High Speed Load Models of EN 1991-2 §6.4.6.1.1: HSLM-A1 ... A10 and HSLM-B.

Sources:
- [EN1991-2] EN 1991-2:2003 (Traffic loads on bridges), §6.4.6.1.1, Fig. 6.12 and Table 6.3
  (HSLM-A: number of intermediate coaches N, coach length D, bogie axle spacing d, point force P),
  Fig. 6.13 and 6.14 (HSLM-B). The numbers and the axle layout below are those collected in the
  project's engineering references (REFERENCES.md, "EN 1991-2 / EN 1990 Annex A2"); two public axle
  lists agree with that layout to 1e-14 m (the HSLM tables of the caldintav and
  SincBridgeDynamics.jl projects).
"""

from __future__ import annotations

import math

import numpy as np

from calc.trains._train import Train, TrainError, from_axles

__all__ = ["HSLM_A", "HSLM_A_SOURCE", "HSLM_B_LOAD", "hslm_a", "hslm_b"]

HSLM_A_SOURCE = "EN 1991-2:2003, §6.4.6.1.1, Fig. 6.12 and Table 6.3 (HSLM-A)"

HSLM_A: dict[int, tuple[int, float, float, float]] = {
    # i: (N intermediate coaches [-], D coach length [m], d bogie axle spacing [m], P axle force [kN])
    1: (18, 18.0, 2.0, 170.0),
    2: (17, 19.0, 3.5, 200.0),
    3: (16, 20.0, 2.0, 180.0),
    4: (15, 21.0, 3.0, 190.0),
    5: (14, 22.0, 2.0, 170.0),
    6: (13, 23.0, 2.0, 180.0),
    7: (13, 24.0, 2.0, 190.0),
    8: (12, 25.0, 2.5, 190.0),
    9: (11, 26.0, 2.0, 210.0),
    10: (11, 27.0, 2.0, 210.0),
}
"""HSLM-A universal trains, [EN1991-2] Table 6.3: i -> (N, D [m], d [m], P [kN])."""

# Fixed dimensions of the HSLM-A layout, [EN1991-2] Fig. 6.12 (metres from the leading axle).
_POWER_CAR = (0.0, 3.0, 14.0, 17.0)  # the four axles of a power car
_END_COACH_BOGIE = 20.525  # first axle of the end coach's own bogie
_SHARED_BOGIE_C0 = 18.7625  # shared bogie i is centred at C0 + i * D
_LENGTH_FIXED = 37.525  # first-to-last length = 37.525 + (N + 2) D

HSLM_B_LOAD = 170e3
"""Point force of HSLM-B [N], [EN1991-2] Fig. 6.13."""


def hslm_a(i: int) -> Train:
    """HSLM-A<i> (i = 1 ... 10) from its Table 6.3 row and the Fig. 6.12 layout, [EN1991-2].

    Every axle carries P. From the leading axle: a power car (0, 3, 14, 17 m); the leading end
    coach's own bogie (20.525, 20.525 + d); N + 1 shared bogies centred at 18.7625 + k D
    (k = 1 ... N + 1), axles at centre -/+ d/2; then the mirror image of the front at the rear,
    the last axle at L_t = 37.525 + (N + 2) D. 2N + 14 axles, total load (2N + 14) P.
    """
    if i not in HSLM_A:
        raise TrainError(f"HSLM-A number must be one of 1 ... 10, got {i!r}")
    N, D, d, P = HSLM_A[i]
    L_t = _LENGTH_FIXED + (N + 2) * D
    front = [*_POWER_CAR, _END_COACH_BOGIE, _END_COACH_BOGIE + d]
    centres = _SHARED_BOGIE_C0 + D * np.arange(1, N + 2)
    shared = np.column_stack([centres - d / 2, centres + d / 2]).ravel()
    rear = [L_t - x for x in reversed(front)]
    x = np.concatenate([front, shared, rear])
    return from_axles(
        x,
        loads=np.full(x.size, P * 1e3),
        name=f"HSLM-A{i}",
        source=f"{HSLM_A_SOURCE}: N = {N}, D = {D:g} m, d = {d:g} m, P = {P:g} kN",
    )


def hslm_b(n: int, d: float) -> Train:
    """HSLM-B: n point forces of 170 kN at uniform spacing d [m], [EN1991-2] Fig. 6.13.

    EN 1991-2 Fig. 6.14 gives n and d as functions of the span (spans below 7 m). Those curves
    are not available to this project, so n and d are inputs taken from the user, read off the
    figure; no default is invented here.
    """
    if not (isinstance(n, int) and not isinstance(n, bool) and n >= 1):
        raise TrainError(f"HSLM-B number of forces n must be an integer >= 1, got {n!r}")
    if not (isinstance(d, (int, float)) and math.isfinite(d) and d > 0):
        raise TrainError(f"HSLM-B spacing d must be a positive finite number [m], got {d!r}")
    return from_axles(
        np.arange(n) * float(d),
        loads=np.full(n, HSLM_B_LOAD),
        name=f"HSLM-B (N = {n}, d = {d:g} m)",
        source="EN 1991-2:2003, §6.4.6.1.1, Fig. 6.13 (HSLM-B); N and d given by the user"
        " (Fig. 6.14 not available here)",
    )

"""Axle lists for the solver tests, built from their published recipes (no solver code here)."""

from __future__ import annotations

import numpy as np

#: EN 1991-2 HSLM-A (REFERENCES.md): N intermediate coaches, coach length D [m], bogie axle
#: spacing d [m], axle force P [kN].
HSLM_A = {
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


def hslm_a(i):
    """(positions [m] from the leading axle, axle force [N]) of HSLM-A<i> (EN 1991-2 Fig. 6.12).

    Power car 0, 3, 14, 17 m; end coach bogie at 20.525 and 20.525 + d; N + 1 articulated bogies
    centred at 18.7625 + j D (j = 1..N+1), axles at centre -/+ d/2; rear end coach and power car
    mirrored about L_t = 37.525 + (N + 2) D.
    """
    n, coach, d, p_kn = HSLM_A[i]
    x = [0.0, 3.0, 14.0, 17.0, 20.525, 20.525 + d]
    for j in range(1, n + 2):
        c = 18.7625 + j * coach
        x += [c - d / 2.0, c + d / 2.0]
    lt = 37.525 + (n + 2) * coach
    x += [lt - 20.525 - d, lt - 20.525, lt - 17.0, lt - 14.0, lt - 3.0, lt]
    return np.array(x), p_kn * 1e3


def irregular_train():
    """A made-up train: 23 axles, uneven spacings 1.8..14.5 m, masses 8..21 t."""
    gaps = [
        2.5,
        11.0,
        2.5,
        6.3,
        1.8,
        14.5,
        2.5,
        9.0,
        3.1,
        7.7,
        2.2,
        12.4,
        2.5,
        4.4,
        8.8,
        2.0,
        10.1,
        2.5,
        5.5,
        3.3,
        13.0,
        2.5,
    ]
    x = np.concatenate(([0.0], np.cumsum(gaps)))
    m = (
        np.array(
            [
                21.0,
                21.0,
                12.0,
                12.0,
                8.0,
                16.5,
                16.5,
                9.2,
                9.2,
                18.0,
                18.0,
                11.0,
                11.0,
                14.0,
                14.0,
                8.5,
                19.0,
                19.0,
                10.0,
                10.0,
                17.2,
                17.2,
                13.3,
            ]
        )
        * 1e3
    )
    return x, m

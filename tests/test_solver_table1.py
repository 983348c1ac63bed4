"""Paper Table 1, 'alpha resulted from spectra': primary moving-mass resonance v_peak / v_p.

Expected numbers are the paper's (Afghani Khoraskani et al. 2016, Table 1), +/- 0.010.
v_p = l_m omega_1 / (2 pi) (paper Eq. 23, j = 1).
"""

from __future__ import annotations

import math

import pytest

from solver import find_resonance

L, EI, RHOA = 20.0, 1.0e10, 1.0e4
OMEGA1 = (math.pi / L) ** 2 * math.sqrt(EI / RHOA)

TABLE1 = [  # (N, l_m / l, beta, alpha from spectra)
    (15, 0.3, 0.10, 0.884),
    (15, 0.3, 0.15, 0.831),
    (15, 0.3, 0.20, 0.785),
    (15, 0.6, 0.10, 0.921),
    (15, 0.6, 0.15, 0.889),
    (15, 0.6, 0.20, 0.851),
    (25, 0.3, 0.10, 0.874),
    (25, 0.3, 0.15, 0.824),
    (25, 0.3, 0.20, 0.775),
]


@pytest.mark.parametrize(("n", "ratio", "beta", "alpha_paper"), TABLE1)
def test_table1_primary_resonance(n, ratio, beta, alpha_paper):
    lm = ratio * L
    vp = lm * OMEGA1 / (2.0 * math.pi)
    res = find_resonance(
        EI=EI,
        rhoA=RHOA,
        span=L,
        n_axles=n,
        spacing=lm,
        axle_mass=beta * RHOA * L,
        v_min=0.6 * vp,
        v_max=1.1 * vp,
        model="mass",
        n_modes=3,
        rtol=1e-3,
    )
    alpha = res.speed / vp
    print(
        f"N={n} l_m={ratio}l beta={beta:.2f}: alpha={alpha:.4f} paper={alpha_paper:.3f} "
        f"diff={alpha - alpha_paper:+.4f} DAF={res.daf:.4f}"
    )
    assert abs(alpha - alpha_paper) <= 0.010
    # a moving mass resonates below the moving-force speed v_p (paper Sec. 3)
    assert alpha < 1.0

"""One moving force vs Fryba's closed form (REFERENCES.md; Fryba 1999, undamped, 0 <= t <= l/v).

The closed form is implemented here independently of solver/: a modal series summed to many
terms and maximised on a fine time grid, refined with a bounded scalar maximiser.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from solver import simulate

L, EI, RHOA, P_MASS, G = 25.0, 2.0e10, 1.2e4, 1.0e4, 9.80665
OMEGA1 = (math.pi / L) ** 2 * math.sqrt(EI / RHOA)


def fryba_midspan(t, a, n_terms=401):
    """w(l/2, t) / (P l^3 / 48 EI) for one force P = M g at speed v = a omega_1 l / pi."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    P = P_MASS * G
    w0 = 2.0 * P * L**3 / (math.pi**4 * EI)
    v = a * OMEGA1 * L / math.pi
    Om = math.pi * v / L
    w = np.zeros_like(t)
    for j in range(1, n_terms + 1, 2):  # sin(j pi / 2) = 0 for even j
        om_j = j * j * OMEGA1
        sgn = 1.0 if (j // 2) % 2 == 0 else -1.0
        if j == 1 and abs(1.0 - a) < 1e-12:
            tau = OMEGA1 * t  # limit a -> 1 of [sin(a tau) - a sin(tau)]/(1 - a^2)
            term = 0.5 * (np.sin(tau) - tau * np.cos(tau))
        else:
            term = (np.sin(j * Om * t) - (a / j) * np.sin(om_j * t)) / (j * j * (j * j - a * a))
        w += sgn * term
    return w0 * w / (P * L**3 / (48.0 * EI))


def fryba_daf(a):
    v = a * OMEGA1 * L / math.pi
    T = L / v
    t = np.linspace(0.0, T, 20001)
    w = fryba_midspan(t, a)
    i = int(np.argmax(w))
    lo, hi = t[max(i - 1, 0)], t[min(i + 1, t.size - 1)]
    res = minimize_scalar(
        lambda s: -fryba_midspan(s, a)[0],
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-12 * T},
    )
    return max(w[i], -res.fun)


@pytest.mark.parametrize("a", [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
def test_single_moving_force_daf_matches_fryba(a):
    v = a * OMEGA1 * L / math.pi
    # 9 modes: odd modes 11, 13, ... contribute < 2e-4 of the static midspan deflection
    r = simulate(
        EI=EI,
        rhoA=RHOA,
        span=L,
        n_axles=1,
        spacing=1.0,
        axle_mass=P_MASS,
        speed=v,
        model="force",
        n_modes=9,
        gravity=G,
    )
    expected = fryba_daf(a)
    assert r.daf == pytest.approx(expected, rel=3e-3)
    # the history itself, at a few times inside the forced phase
    T = L / v
    for frac in (0.25, 0.5, 0.9):
        i = int(np.argmin(np.abs(r.t - frac * T)))
        assert r.w_n[i] == pytest.approx(fryba_midspan(r.t[i], a)[0], rel=5e-3, abs=2e-3)

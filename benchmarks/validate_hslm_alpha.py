"""Validation table: moving-mass resonance of the ten HSLM-A trains against the two mass corrections.

For each HSLM-A train (EN 1991-2 Table 6.3) on one span, check_bridge() finds the primary
moving-mass resonance v_true with its speed sweep (the solver's moving-mass model, [AK2016]
Eq. 1-22) and reports alpha_true = v_true / v_p, v_p = f_1 lambda_1. Beside it: alpha_k (the
paper's Eq. 25 generalised to the axle mass on the span at the static maximum) and alpha-bar
(mean train mass), with their errors against alpha_true. The README's validation table is this
script's output.

Run:  python benchmarks/validate_hslm_alpha.py [--span 20] [--f1 5] [--rhoA 15000]
"""

from __future__ import annotations

import argparse
import math
import time

from calc import check_bridge


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--span", type=float, default=20.0, help="span [m]")
    ap.add_argument("--f1", type=float, default=5.0, help="fundamental frequency [Hz]")
    ap.add_argument("--rhoA", type=float, default=15000.0, help="mass per length [kg/m]")
    ap.add_argument("--zeta", type=float, default=0.0, help="damping ratio [-]")
    a = ap.parse_args()
    EI = a.rhoA * (2.0 * a.f1 * a.span**2 / math.pi) ** 2  # f_1 = (pi/2l^2) sqrt(EI/rhoA)
    print(
        f"span {a.span:g} m, rhoA {a.rhoA:g} kg/m, f_1 {a.f1:g} Hz, zeta {a.zeta:g}, 3 modes;"
        " alpha_true from the moving-mass sweep (peak speed to rtol 1e-3)"
    )
    print(
        "| train | λ₁ [m] | v_p [km/h] | k | α_k | ᾱ | α_true (sweep) | err α_k [%] | err ᾱ [%] |"
        " sweep converged |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    t0 = time.perf_counter()
    for i in range(1, 11):
        res = check_bridge(
            {
                "bridge": {
                    "span": a.span,
                    "EI": EI,
                    "mass_per_length": a.rhoA,
                    "damping_ratio": a.zeta,
                },
                "train": {"name": f"HSLM-A{i}"},
                "analysis": {"n_modes": 3, "confirm": True},
            }
        )
        c = res.confirmation
        assert c is not None
        print(
            f"| HSLM-A{i} | {res.wavelength_1:.3f} | {res.v_p * 3.6:.1f} | {res.k} |"
            f" {res.alpha:.4f} | {res.alpha_mean:.4f} | {c.alpha_true:.4f} |"
            f" {c.err_eq26_pct:+.2f} | {c.err_mean_pct:+.2f} |"
            f" {'yes' if c.convergence.converged else 'no'} |",
            flush=True,
        )
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()

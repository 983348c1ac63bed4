"""Design verdicts over the checked speed range (EN 1991-2 §6.4 practice).

Units: SI (m/s, m/s^2, N); km/h only in notes. Each check is a typed ``Check`` record:
name, value, limit, unit, utilisation, passed, reference, note. ``informative`` checks report
facts the engineer must see (a resonance inside the range, the peak DAF, the applicability of
Eq. 26) and do not decide ``CheckResult.passed``; the verifications do (deck acceleration, wheel
contact).

The speed range runs from ``line.min_speed`` (EN 1991-2: 40 m/s) to ``design_speed_factor`` x
``line.max_speed`` (1.2 x); without ``line.max_speed`` no range checks are made.
"""

from __future__ import annotations

import math
from typing import Any

from calc import en1991
from calc.equations import G, ms_to_kmh
from calc.models import BridgeInput, Check, DampingInfo, RangeSweep, SweepPeak

PEAK_PROMINENCE = 0.05
"""A local DAF maximum counts as a resonance peak when it stands this much above its valleys."""
RANGE_POINTS_PER_PEAK = 8
"""Grid density of the range sweep: points per relative width 1/(N + l/l_m) of a train peak."""
MAX_RANGE_POINTS = 1200


def resolve_damping(inp: BridgeInput) -> DampingInfo:
    """Damping for the moving-mass and the moving-force runs, with where it comes from."""
    b = inp.bridge
    if b.damping_ratio == "en1991-2":
        assert b.deck_type is not None
        z = en1991.zeta_table_6_6(b.deck_type, b.span)
        dz = en1991.delta_zeta(b.span)
        return DampingInfo(
            zeta_mass=z,
            zeta_force=z + dz,
            delta_zeta=dz,
            source=(
                f"EN 1991-2 Table 6.6 lower bound for {b.deck_type.replace('_', ' ')},"
                f" L = {b.span:g} m: {100 * z:.3f} %; the additional damping of Eq. (6.13),"
                f" {100 * dz:.3f} %, is added only to the moving-force runs (axles as forces),"
                " not to the moving-mass runs"
            ),
        )
    z = float(b.damping_ratio)
    return DampingInfo(
        zeta_mass=z,
        zeta_force=z,
        delta_zeta=0.0,
        source=f"input bridge.damping_ratio = {z:g} (all runs)",
    )


def speed_range(inp: BridgeInput) -> tuple[float, float] | None:
    """The checked speed range [m/s], or None without line.max_speed."""
    ln = inp.line
    if ln.max_speed is None:
        return None
    return ln.min_speed, en1991.design_speed(ln.max_speed, ln.design_speed_factor)


def acceleration_limit(inp: BridgeInput) -> tuple[float, str]:
    """Peak deck acceleration limit [m/s^2] and its reference."""
    b = inp.bridge
    if b.acceleration_limit is not None:
        return b.acceleration_limit, "input bridge.acceleration_limit"
    return (
        en1991.ACCELERATION_LIMITS[b.track],
        f"EN 1990 A2.4.4.2.1(4)P, {b.track.replace('_', ' ')} track",
    )


def _peaks(daf: Any) -> list[int]:
    """Indices of local DAF maxima that stand PEAK_PROMINENCE (relative) above the higher of
    their two neighbouring valleys; a maximum at an end of the range needs it above its one valley.
    """
    n = len(daf)
    idx = []
    for i in range(n):
        left = daf[i - 1] if i > 0 else -math.inf
        right = daf[i + 1] if i < n - 1 else -math.inf
        if daf[i] >= left and daf[i] > right:
            j = i
            while j > 0 and daf[j - 1] <= daf[j]:
                j -= 1
            lo_l = daf[j]
            j = i
            while j < n - 1 and daf[j + 1] <= daf[j]:
                j += 1
            lo_r = daf[j]
            edge = i in (0, n - 1)
            if daf[i] - max(lo_l, lo_r) >= PEAK_PROMINENCE * daf[i] or (
                edge and daf[i] - min(lo_l, lo_r) >= PEAK_PROMINENCE * daf[i]
            ):
                idx.append(i)
    return idx


def _nearest_harmonic(v: float, v_res_by_j: dict[int, float]) -> tuple[int, float]:
    j, vr = min(v_res_by_j.items(), key=lambda kv: abs(math.log(v / kv[1])))
    return j, v / vr


APPLICABILITY_CODES = frozenset(
    {
        "beta_range",
        "spacing_range",
        "train_short",
        "few_masses",
        "primary_cancelled",
        "suspension_soft",
        "no_primary_peak",
    }
)
"""Warning codes that put an input outside the range where the paper validated Eq. (26)."""


def _applicability(cf: dict[str, Any]) -> Check:
    """Check 6: is the input inside the range the paper studied (and Omega >= 2)?"""
    outside = sorted({w.code for w in cf.get("warnings", [])} & APPLICABILITY_CODES)
    return Check(
        name="Applicability of Eq. (26)",
        value=None,
        limit=None,
        unit="-",
        utilisation=None,
        passed=not outside,
        informative=True,
        reference="[AK2016] §4, Table 1",
        note=(
            "inside the range the paper studied"
            if not outside
            else "outside the paper's range: " + ", ".join(outside) + " (see warnings)"
        ),
    )


def solver_args(inp: BridgeInput) -> dict[str, float | int]:
    """The beam and train keyword arguments of the solver's functions (SI)."""
    b, tr = inp.bridge, inp.train
    return dict(
        EI=b.EI,
        rhoA=b.mass_per_length,
        span=b.span,
        n_axles=tr.n_axles,
        spacing=tr.spacing,
        axle_mass=tr.axle_mass,
    )


def run_checks(
    inp: BridgeInput,
    cf: dict[str, Any],
    confirmation: Any,
    damping: DampingInfo,
    *,
    sweep: bool = True,
) -> tuple[list[Check], RangeSweep | None]:
    """All design checks; returns the check records and the range sweep (for the note's plots).

    With ``sweep=False`` only the closed-form checks are made (resonance in range from Eq. 26,
    applicability); the verifications need the moving-mass sweep over the range.
    """
    import numpy as np

    rng = speed_range(inp)
    b, tr = inp.bridge, inp.train
    checks: list[Check] = []
    harmonics = cf["harmonics"]
    vres = {h.j: h.v_res for h in harmonics}
    live = [h for h in harmonics if not h.cancelled]
    gov_cf = cf["governing_harmonic"]
    if rng is None:
        return checks, None
    v_lo, v_hi = rng
    peaks: list[SweepPeak] = []
    if sweep:
        import solver

        # -- the range sweep: moving masses, enough modes for accelerations -------------------------
        n_acc = max(inp.analysis.n_modes, en1991.modes_for_acceleration(cf["f_1"]))
        n_acc = min(n_acc, 50)
        width = 1.0 / (tr.n_axles + b.span / tr.spacing)  # relative width of a train resonance
        n_pts = int(
            min(MAX_RANGE_POINTS, max(60, RANGE_POINTS_PER_PEAK * math.log(v_hi / v_lo) / width))
        )
        speeds = np.geomspace(v_lo, v_hi, n_pts)
        args = dict(solver_args(inp), damping=damping.zeta_mass)
        sw = solver.sweep(**args, speeds=speeds, model="mass", n_modes=n_acc)
        daf = np.asarray(sw.daf)
        acc = np.asarray(sw.acc_max)
        cmin = np.asarray(sw.contact_min)

        peaks = []
        for i in _peaks(daf):
            j, ratio = _nearest_harmonic(float(speeds[i]), vres)
            peaks.append(
                SweepPeak(
                    speed=float(speeds[i]),
                    daf=float(daf[i]),
                    harmonic=j,
                    ratio_to_eq26=ratio,
                    acc_max=float(acc[i]),
                )
            )
        # refine the governing peak's speed and DAF (the grid may straddle it)
        i_max = int(np.argmax(daf))
        v_grid_max = float(speeds[i_max])  # the grid's maximum (a peak, or an end of the range)
        dv = speeds[min(i_max + 1, n_pts - 1)] - speeds[max(i_max - 1, 0)]
        ref = solver.find_resonance(
            **args,
            v_min=max(v_lo, float(speeds[i_max]) - dv),
            v_max=min(v_hi, float(speeds[i_max]) + dv),
            model="mass",
            n_modes=n_acc,
            rtol=1e-3,
        )
        v_peak, daf_peak = float(ref.speed), float(ref.daf)
        if daf_peak < daf[i_max]:
            v_peak, daf_peak = float(speeds[i_max]), float(daf[i_max])
        else:  # add the refined peak to the sweep: acceleration and contact peak there too
            at = solver.sweep(**args, speeds=np.array([v_peak]), model="mass", n_modes=n_acc)
            k_ins = int(np.searchsorted(speeds, v_peak))
            speeds = np.insert(speeds, k_ins, v_peak)
            daf = np.insert(daf, k_ins, float(at.daf[0]))
            acc = np.insert(acc, k_ins, float(at.acc_max[0]))
            cmin = np.insert(cmin, k_ins, float(at.contact_min[0]))
            n_pts += 1

    # -- 1. resonance in range -----------------------------------------------------------------
    res_speeds: dict[int, tuple[float, str]] = {}
    for h in live:
        found = [p for p in peaks if p.harmonic == h.j and abs(math.log(p.ratio_to_eq26)) < 0.1]
        if h.j == 1 and confirmation is not None:
            res_speeds[h.j] = (confirmation.v_true, "sweep")
        elif found:
            res_speeds[h.j] = (max(found, key=lambda p: p.daf).speed, "range sweep")
        else:
            res_speeds[h.j] = (h.v_res, "Eq. (26)")
    inside = {j: v for j, (v, _) in res_speeds.items() if v_lo <= v <= v_hi}
    gov_in = (
        max(inside, key=lambda j: next(h.amplitude for h in live if h.j == j)) if inside else None
    )
    desc = ", ".join(
        f"j={j}: {ms_to_kmh(v):.1f} km/h ({src})" for j, (v, src) in sorted(res_speeds.items())
    )
    if gov_in is not None:
        v_g = inside[gov_in]
        note = (
            f"resonance inside the checked range {ms_to_kmh(v_lo):.0f}-{ms_to_kmh(v_hi):.0f}"
            f" km/h; governing j = {gov_in} at {ms_to_kmh(v_g):.1f} km/h; dynamic checks"
            f" below govern. Non-cancelled harmonics: {desc}"
        )
        value = v_g
    else:
        note = (
            f"no non-cancelled resonance inside {ms_to_kmh(v_lo):.0f}-{ms_to_kmh(v_hi):.0f}"
            f" km/h. Harmonics: {desc}"
        )
        value = max((v for v, _ in res_speeds.values()), default=None)
    checks.append(
        Check(
            name="Resonance in speed range",
            value=value,
            limit=v_hi,
            unit="m/s",
            utilisation=None if value is None else value / v_hi,
            passed=gov_in is None,
            informative=True,
            reference="EN 1991-2 §6.4.6.2; [AK2016] Eq. (26)",
            note=note,
        )
    )

    if not sweep:
        checks.append(_applicability(cf))
        return checks, None

    # -- 2. governing resonance ----------------------------------------------------------------
    j_sw, ratio_sw = _nearest_harmonic(v_peak, vres)
    primary_cancelled = any(h.j == 1 and h.cancelled for h in harmonics)
    is_peak = any(abs(p.speed - v_grid_max) < 1e-12 for p in peaks)
    parts = [
        f"highest DAF {daf_peak:.3f} at {ms_to_kmh(v_peak):.1f} km/h, nearest closed-form"
        f" harmonic j = {j_sw} (v/v_res,j = {ratio_sw:.3f})"
    ]
    if not is_peak:
        parts.append("the maximum sits at an end of the range, not at a resonance peak")
    if primary_cancelled:
        parts.append(
            f"the primary resonance is cancelled (l/l_m = {b.span / tr.spacing:.3g});"
            f" harmonic j = {gov_cf} governs instead"
        )
    parts.append(
        f"{len(peaks)} DAF peak(s) found in the range: "
        + ", ".join(
            f"{ms_to_kmh(p.speed):.1f} km/h (j={p.harmonic}, DAF {p.daf:.2f})" for p in peaks
        )
    )
    agrees = (j_sw == gov_cf) or not is_peak
    checks.append(
        Check(
            name="Governing resonance",
            value=v_peak,
            limit=None,
            unit="m/s",
            utilisation=None,
            passed=agrees,
            informative=True,
            reference="[AK2016] Fig. 2; [YYH1997] cancellation",
            note="; ".join(parts),
            governing_harmonic=j_sw,
        )
    )

    # -- 3. peak DAF ---------------------------------------------------------------------------
    checks.append(
        Check(
            name="Peak DAF in speed range",
            value=daf_peak,
            limit=None,
            unit="-",
            utilisation=None,
            passed=True,
            informative=True,
            reference="[AK2016] §4 (DAF = max W_N)",
            note=f"at {v_peak:.2f} m/s ({ms_to_kmh(v_peak):.1f} km/h), moving masses,"
            f" zeta = {100 * damping.zeta_mass:.3f} %",
        )
    )

    # -- 4. deck acceleration ------------------------------------------------------------------
    a_lim, a_ref = acceleration_limit(inp)
    i_acc = int(np.argmax(acc))
    a_max = float(acc[i_acc])
    f_top = n_acc**2 * cf["f_1"]
    checks.append(
        Check(
            name="Peak deck acceleration",
            value=a_max,
            limit=a_lim,
            unit="m/s^2",
            utilisation=a_max / a_lim,
            passed=a_max <= a_lim,
            reference=a_ref,
            note=(
                f"max |midspan acceleration| {a_max:.3f} m/s^2 at {ms_to_kmh(float(speeds[i_acc])):.1f}"
                f" km/h; {n_acc} modes (up to {f_top:.1f} Hz >= max(30 Hz, 1.5 f_1), at least 3);"
                f" {n_pts} speeds"
            ),
        )
    )

    # -- 5. wheel contact ----------------------------------------------------------------------
    weight = tr.axle_mass * G
    i_c = int(np.argmin(cmin))
    p_min = float(cmin[i_c])
    lost = np.nonzero(cmin < 0.0)[0]
    if lost.size:
        v_sep = float(speeds[lost[0]])
        note = (
            f"contact force becomes negative from {v_sep:.2f} m/s ({ms_to_kmh(v_sep):.1f} km/h):"
            " the masses would leave the deck and the permanent-contact assumption of the whole"
            " model breaks"
        )
    else:
        note = (
            f"minimum contact force {p_min / 1e3:.2f} kN = {p_min / weight:.3f} M g at"
            f" {ms_to_kmh(float(speeds[i_c])):.1f} km/h; permanent contact holds"
        )
    checks.append(
        Check(
            name="Wheel contact",
            value=p_min,
            limit=0.0,
            unit="N",
            utilisation=1.0 - p_min / weight,
            passed=not lost.size,
            reference="[AK2016] §2 (permanent contact assumed)",
            note=note,
        )
    )

    checks.append(_applicability(cf))

    return checks, RangeSweep(
        speeds=speeds.tolist(),
        daf=daf.tolist(),
        acc_max=acc.tolist(),
        contact_min=cmin.tolist(),
        n_modes=n_acc,
        v_min=v_lo,
        v_max=v_hi,
        peaks=peaks,
        acc_limit=a_lim,
    )

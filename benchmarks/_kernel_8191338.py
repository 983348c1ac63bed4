"""The solver kernel as it was at commit 8191338 (before the real-train work), for
benchmarks/bench_trains.py only: "today's kernel run on the same passages in the same run".

Changed from 8191338 only where the same passages demand it: the axles are at arbitrary sorted
positions x_k instead of k l_m (event times x_k / v; each axle's sin/cos(pi X_k / l) from the
angle addition with cos/sin(pi x_k / l) precomputed, which costs the same four products as the
old fixed rotation).  Everything else - fixed-step RK4 at h = T_top / 24 for both models, the
contact-force form, refactorisation, node outputs, one call per speed - is the old code.
Not part of the package; not imported by it.

The old module docstring follows.
Numba kernels: fixed-step RK4 over event pieces (private; see solver.core for the contract).

Sign convention inside the kernels is the public one: modal coordinates q_i are such that
W(x, t) = sum_i q_i(t) w_i(x) is the deflection positive DOWNWARD.  The paper (Eq. 1-22) uses
upward-positive W; flipping the sign turns Eq. (9) into

    M(t) q'' + C(t) q' + K(t) q = + sum_k xi_k M g w(X_k)

with M, C, K exactly those of Eq. (10)-(15).  The kernels never form C(t) and K(t): they use the
equivalent "contact force" form, which is algebraically identical (Woodbury identity):

    q'' = b0 + sum_k w(X_k) P_k,          b0 = -2 zeta omega q' - omega^2 q,
    P_k = M (g - eta * Wdd_k),            Wdd_k = w(X_k).q'' + 2 v w'(X_k).q' + v^2 w''(X_k).q

(Eq. 1 and Eq. 8 with constant v).  Eliminating q'' gives an m x m SPD system for the contact forces
of the m masses on the span:  (I + eta M G) P = M (g - eta (r + Phi^T b0)),  G_kl = w(X_k).w(X_l),
r_k = 2 v w'(X_k).q' + v^2 w''(X_k).q.  With eta = 0 (moving force) G drops out and P_k = M g.

Model codes: 0 = moving force (eta = 0), 1 = moving mass (eta = 1), 2 = moving oscillator.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

MODEL_FORCE = 0
MODEL_MASS = 1
MODEL_OSC = 2


@njit(cache=True)
def pieces(x, span, speed, h_target, tail_time):
    """Event pieces.  Returns (t_a, t_b, nsteps, klo, khi, n_forced_pieces).

    As at 8191338 with the entry times k l_m / v generalised to x_k / v (x sorted, x_0 = 0).
    """
    N = x.shape[0]
    t_end = (x[N - 1] + span) / speed
    eps = 1e-10 * t_end
    bp = np.empty(2 * N + 2)
    nb = 0
    i = 0
    j = 0
    while i < N or j < N:
        if j >= N or (i < N and x[i] / speed <= (x[j] + span) / speed):
            tb = x[i] / speed
            i += 1
        else:
            tb = (x[j] + span) / speed
            j += 1
        if nb == 0 or tb > bp[nb - 1] + eps:
            bp[nb] = tb
            nb += 1
    n_forced = nb - 1
    n_p = n_forced + (1 if tail_time > 0.0 else 0)
    t_a = np.empty(n_p)
    t_b = np.empty(n_p)
    ns = np.empty(n_p, dtype=np.int64)
    klo = np.empty(n_p, dtype=np.int64)
    khi = np.empty(n_p, dtype=np.int64)
    for p in range(n_forced):
        a = bp[p]
        b = bp[p + 1]
        t_a[p] = a
        t_b[p] = b
        ns[p] = max(1, int(math.ceil((b - a) / h_target - 1e-9)))
        hi = -1
        for k in range(N):
            if x[k] / speed < b - eps:
                hi = k
        lo = N
        for k in range(N - 1, -1, -1):
            if (x[k] + span) / speed > a + eps:
                lo = k
        klo[p] = lo
        khi[p] = hi
    if tail_time > 0.0:
        p = n_forced
        t_a[p] = t_end
        t_b[p] = t_end + tail_time
        ns[p] = max(1, int(math.ceil(tail_time / h_target - 1e-9)))
        klo[p] = N
        khi[p] = -1
    return t_a, t_b, ns, klo, khi, n_forced


@njit(
    cache=True, nogil=True, inline="always", error_model="numpy", boundscheck=False, fastmath=True
)
def _rhs(
    model,
    eta,
    sb,
    cb,
    klo,
    khi,
    n,
    q,
    qd,
    z,
    zd,
    qdd,
    zdd,
    P,
    amp,
    kk,
    omega2,
    damp,
    mass,
    g,
    speed,
    ks,
    cs,
    phi,
    G,
    rr,
    refactor,
):
    """Evaluate q'' (into qdd) and body accelerations (zdd), contact forces into P[k].

    (sb, cb) = sin/cos(pi v t / l); axle k's sin/cos(pi X_k / l), X_k = v t - x_k, follow by angle
    addition with cos/sin(pi x_k / l) = kk[n + k], kk[n + N + k] (at 8191338: a fixed rotation by
    pi l_m / l).  They ride in kk so that the call passes no more arrays than the old one (each
    array argument costs a reference-count pair per call).
    The contact matrix I + eta M G and its Cholesky factor (in G) depend on t only: with
    refactor=False the factor left in G by the previous call at the same time is reused.
    """
    m = khi - klo + 1
    N = P.shape[0]
    for i in range(n):
        qdd[i] = -damp[i] * qd[i] - omega2[i] * q[i]
    if m <= 0:
        return
    s1 = sb
    c1 = cb
    for a in range(m):
        k = klo + a
        s1 = sb * kk[n + k] - cb * kk[n + N + k]
        c1 = cb * kk[n + k] + sb * kk[n + N + k]
        s = s1
        c = c1
        u = 0.0  # W(X_k)
        ud = 0.0  # dW/dt at the contact point: sum w q' + v w' q
        r = 0.0  # convective part of d2W/dt2: 2 v w'.q' + v^2 w''.q   (Eq. 8)
        pb = 0.0  # w(X_k).b0
        for i in range(n):
            ph = amp * s
            dph = amp * kk[i] * c
            phi[a, i] = ph
            u += ph * q[i]
            ud += ph * qd[i] + speed * dph * q[i]
            r += 2.0 * speed * dph * qd[i] - speed * speed * kk[i] * kk[i] * ph * q[i]
            pb += ph * qdd[i]
            s, c = s * c1 + c * s1, c * c1 - s * s1
        if model == MODEL_OSC:
            f = ks * (z[k] - u) + cs * (zd[k] - ud)
            P[k] = mass * g + f
            zdd[k] = -f / mass
        else:
            rr[a] = mass * (g - eta * (r + pb))
    if model != MODEL_OSC:
        if eta != 0.0 and refactor:
            for a in range(m):
                for b in range(a + 1):
                    sacc = 0.0
                    for i in range(n):
                        sacc += phi[a, i] * phi[b, i]
                    G[a, b] = eta * mass * sacc
                G[a, a] += 1.0
            # Cholesky in place (lower), then solve
            for a in range(m):
                sacc = G[a, a]
                for e in range(a):
                    sacc -= G[a, e] * G[a, e]
                d = math.sqrt(sacc)
                G[a, a] = d
                for b in range(a + 1, m):
                    s2 = G[b, a]
                    for e in range(a):
                        s2 -= G[b, e] * G[a, e]
                    G[b, a] = s2 / d
        if eta != 0.0:
            for a in range(m):
                sacc = rr[a]
                for e in range(a):
                    sacc -= G[a, e] * rr[e]
                rr[a] = sacc / G[a, a]
            for a in range(m - 1, -1, -1):
                sacc = rr[a]
                for e in range(a + 1, m):
                    sacc -= G[e, a] * rr[e]
                rr[a] = sacc / G[a, a]
        for a in range(m):
            P[klo + a] = rr[a]
    for a in range(m):
        pk = P[klo + a]
        for i in range(n):
            qdd[i] += phi[a, i] * pk


@njit(cache=True, nogil=True, error_model="numpy", boundscheck=False)
def _hermite_max(w0, d0, w1, d1, h):
    """Max of the cubic Hermite interpolant on one step (values w, time derivatives d)."""
    # p(s) = w0 h00 + h d0 h10 + w1 h01 + h d1 h11, s in [0, 1]
    m0 = h * d0
    m1 = h * d1
    # p'(s) = A s^2 + B s + C
    A = 6.0 * w0 + 3.0 * m0 - 6.0 * w1 + 3.0 * m1
    B = -6.0 * w0 - 4.0 * m0 + 6.0 * w1 - 2.0 * m1
    C = m0
    best = max(w0, w1)
    r0 = -1.0
    r1 = -1.0
    if abs(A) < 1e-300:
        if abs(B) > 1e-300:
            r0 = -C / B
    else:
        disc = B * B - 4.0 * A * C
        if disc >= 0.0:
            sq = math.sqrt(disc)
            r0 = (-B + sq) / (2.0 * A)
            r1 = (-B - sq) / (2.0 * A)
    for s in (r0, r1):
        if 0.0 < s < 1.0:
            s2 = s * s
            s3 = s2 * s
            val = (
                w0 * (2 * s3 - 3 * s2 + 1)
                + m0 * (s3 - 2 * s2 + s)
                + w1 * (-2 * s3 + 3 * s2)
                + m1 * (s3 - s2)
            )
            if val > best:
                best = val
    return best


@njit(cache=True, nogil=True, error_model="numpy", boundscheck=False, fastmath=True)
def run(
    model,
    n,
    x,
    span,
    rhoA,
    omega,
    zeta,
    mass,
    g,
    speed,
    ks,
    cs,
    h_target,
    tail_time,
    store,
    t_out,
    w_out,
    a_out,
    p_out,
    z_out,
):
    """Integrate one passage.  Returns (w_max, acc_max, contact_min, w_max_nodes).

    w_max is the maximum midspan deflection over the forced phase (Hermite-refined between
    nodes), acc_max the max |midspan acceleration| at nodes, contact_min the minimum contact force
    of any mass on the span at nodes.  If store, fills the per-node history arrays (their length
    must equal the node count; p_out/z_out pre-filled with NaN by the caller).
    Releases the GIL: solver.core runs speeds on several threads, one call per speed.
    """
    N = x.shape[0]
    eta = 1.0 if model == MODEL_MASS else 0.0
    t_a, t_b, ns, klo_a, khi_a, n_forced = pieces(x, span, speed, h_target, tail_time)
    n_p = t_a.shape[0]
    mmax = 1
    for p in range(n_p):
        mmax = max(mmax, khi_a[p] - klo_a[p] + 1)
    amp = math.sqrt(2.0 / (rhoA * span))
    kk = np.empty(n + 2 * N)
    omega2 = np.empty(n)
    damp = np.empty(n)
    wmid = np.empty(n)
    for i in range(n):
        kk[i] = (i + 1) * math.pi / span
        omega2[i] = omega[i] * omega[i]
        damp[i] = 2.0 * zeta * omega[i]
        rem = (i + 1) % 4
        wmid[i] = amp * (1.0 if rem == 1 else (-1.0 if rem == 3 else 0.0))
    phi = np.empty((mmax, n))
    for k in range(N):  # cos/sin(pi x_k / l) ride in kk's tail: no extra array argument
        kk[n + k] = math.cos(math.pi * x[k] / span)
        kk[n + N + k] = math.sin(math.pi * x[k] / span)
    G = np.empty((mmax, mmax))
    rr = np.empty(mmax)
    P = np.zeros(N)
    q = np.zeros(n)
    qd = np.zeros(n)
    z = np.zeros(N)
    zd = np.zeros(N)
    tq = np.empty(n)
    tv = np.empty(n)
    tz = np.zeros(N)
    tzd = np.zeros(N)
    sq = np.empty(n)
    sv = np.empty(n)
    sz = np.zeros(N)
    szd = np.zeros(N)
    qdd = np.empty(n)
    zdd = np.zeros(N)

    w_max = 0.0
    w_max_nodes = 0.0
    acc_max = 0.0
    c_min = np.inf
    w_prev = 0.0
    d_prev = 0.0
    h_prev = 0.0
    node = 0
    for p in range(n_p):
        klo = klo_a[p]
        khi = khi_a[p]
        kzh = khi if model == MODEL_OSC else klo - 1  # body states only for oscillators
        forced = p < n_forced
        nst = ns[p]
        h = (t_b[p] - t_a[p]) / nst
        ch = math.cos(0.5 * kk[0] * speed * h)
        sh = math.sin(0.5 * kk[0] * speed * h)
        for st in range(nst + 1):
            t = t_a[p] + st * h
            # stage 1 (also the node's outputs)
            th = kk[0] * speed * t
            sb = math.sin(th)
            cb = math.cos(th)
            _rhs(
                model,
                eta,
                sb,
                cb,
                klo,
                khi,
                n,
                q,
                qd,
                z,
                zd,
                qdd,
                zdd,
                P,
                amp,
                kk,
                omega2,
                damp,
                mass,
                g,
                speed,
                ks,
                cs,
                phi,
                G,
                rr,
                st == 0,
            )
            wm = 0.0
            wd = 0.0
            am = 0.0
            for i in range(n):
                wm += wmid[i] * q[i]
                wd += wmid[i] * qd[i]
                am += wmid[i] * qdd[i]
            if forced:
                if node > 0 and st == 0:
                    pass  # same node as the previous piece's last node: already counted
                else:
                    if wm > w_max_nodes:
                        w_max_nodes = wm
                    if node > 0 and d_prev > 0.0 and wd <= 0.0:
                        hm = _hermite_max(w_prev, d_prev, wm, wd, h_prev)
                        if hm > w_max:
                            w_max = hm
                    if wm > w_max:
                        w_max = wm
                    if abs(am) > acc_max:
                        acc_max = abs(am)
                for k in range(klo, khi + 1):
                    if P[k] < c_min:
                        c_min = P[k]
            if store:
                t_out[node] = t
                w_out[node] = wm
                a_out[node] = am
                for k in range(klo, khi + 1):
                    p_out[k, node] = P[k]
                    z_out[k, node] = z[k]
            w_prev = wm
            d_prev = wd
            h_prev = h
            if st == nst:
                break  # last node of the piece: evaluated for outputs only
            node += 1
            # ---- RK4 step ----
            h2 = 0.5 * h
            for i in range(n):
                sq[i] = qd[i]
                sv[i] = qdd[i]
                tq[i] = q[i] + h2 * qd[i]
                tv[i] = qd[i] + h2 * qdd[i]
            for k in range(klo, kzh + 1):
                sz[k] = zd[k]
                szd[k] = zdd[k]
                tz[k] = z[k] + h2 * zd[k]
                tzd[k] = zd[k] + h2 * zdd[k]
            sb2 = sb * ch + cb * sh
            cb2 = cb * ch - sb * sh
            _rhs(
                model,
                eta,
                sb2,
                cb2,
                klo,
                khi,
                n,
                tq,
                tv,
                tz,
                tzd,
                qdd,
                zdd,
                P,
                amp,
                kk,
                omega2,
                damp,
                mass,
                g,
                speed,
                ks,
                cs,
                phi,
                G,
                rr,
                True,
            )
            for i in range(n):
                sq[i] += 2.0 * tv[i]
                sv[i] += 2.0 * qdd[i]
            for k in range(klo, kzh + 1):
                sz[k] += 2.0 * tzd[k]
                szd[k] += 2.0 * zdd[k]
            for i in range(n):
                vv = tv[i]
                tq[i] = q[i] + h2 * vv
                tv[i] = qd[i] + h2 * qdd[i]
            for k in range(klo, kzh + 1):
                vz = tzd[k]
                tz[k] = z[k] + h2 * vz
                tzd[k] = zd[k] + h2 * zdd[k]
            _rhs(
                model,
                eta,
                sb2,
                cb2,
                klo,
                khi,
                n,
                tq,
                tv,
                tz,
                tzd,
                qdd,
                zdd,
                P,
                amp,
                kk,
                omega2,
                damp,
                mass,
                g,
                speed,
                ks,
                cs,
                phi,
                G,
                rr,
                False,
            )
            for i in range(n):
                sq[i] += 2.0 * tv[i]
                sv[i] += 2.0 * qdd[i]
            for k in range(klo, kzh + 1):
                sz[k] += 2.0 * tzd[k]
                szd[k] += 2.0 * zdd[k]
            for i in range(n):
                vv = tv[i]
                tq[i] = q[i] + h * vv
                tv[i] = qd[i] + h * qdd[i]
            for k in range(klo, kzh + 1):
                vz = tzd[k]
                tz[k] = z[k] + h * vz
                tzd[k] = zd[k] + h * zdd[k]
            sb4 = sb2 * ch + cb2 * sh
            cb4 = cb2 * ch - sb2 * sh
            _rhs(
                model,
                eta,
                sb4,
                cb4,
                klo,
                khi,
                n,
                tq,
                tv,
                tz,
                tzd,
                qdd,
                zdd,
                P,
                amp,
                kk,
                omega2,
                damp,
                mass,
                g,
                speed,
                ks,
                cs,
                phi,
                G,
                rr,
                True,
            )
            h6 = h / 6.0
            for i in range(n):
                q[i] += h6 * (sq[i] + tv[i])
                qd[i] += h6 * (sv[i] + qdd[i])
            for k in range(klo, kzh + 1):
                z[k] += h6 * (sz[k] + tzd[k])
                zd[k] += h6 * (szd[k] + zdd[k])
    return w_max, acc_max, c_min, w_max_nodes

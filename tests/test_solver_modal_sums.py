"""The lock-step kernel's modal matrices from per-piece harmonic sums (solver._kernel._modal_at)
against the direct sums over the axles, written here from their definitions (Eq. 10-17)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver import _kernel


@pytest.mark.parametrize("n", [1, 3, 5])
def test_modal_matrices_from_harmonic_sums_equal_the_axle_sums(n):
    rng = np.random.default_rng(7)
    span, rhoA, g = 17.0, 12000.0, 9.81
    x = np.sort(rng.uniform(0.0, 40.0, 12))
    x -= x[0]
    mass = rng.uniform(5e3, 2e4, x.size)
    s = 41.3  # leading axle at 41.3 m: the axles with 0 <= s - x_k <= l are on the span
    on = np.nonzero((s - x >= 0.0) & (s - x <= span))[0]
    assert on.size >= 2
    amp = math.sqrt(2.0 / (rhoA * span))
    kk = np.arange(1, n + 1) * math.pi / span
    # direct: phi_ik = amp sin(k_i X_k), dphi_ik = amp k_i cos(k_i X_k)
    X = s - x[on]
    phi = amp * np.sin(np.outer(X, kk))
    dphi = amp * kk * np.cos(np.outer(X, kk))
    M = mass[on]
    A = (phi * M[:, None]).T @ phi
    C = (phi * M[:, None]).T @ dphi
    F = g * (M @ phi)
    Lchol = np.linalg.cholesky(np.eye(n) + A)
    # harmonic sums of the kernel
    nr = 2 * n + 1
    r = np.arange(nr)
    Zre = (M[:, None] * np.cos(np.outer(x[on], r) * kk[0])).sum(axis=0)
    Zim = -(M[:, None] * np.sin(np.outer(x[on], r) * kk[0])).sum(axis=0)
    W = np.empty((2, nr))
    Ak, Cm, Fm, Lf = np.empty((1, n, n)), np.empty((1, n, n)), np.empty((1, n)), np.empty((1, n, n))
    c1, s1 = math.cos(kk[0] * s), math.sin(kk[0] * s)
    _kernel._modal_at(c1, s1, Zre, Zim, n, amp, kk, g, W, Ak, Cm, Fm, Lf, 0)
    scale = np.max(np.abs(A))
    np.testing.assert_allclose(Ak[0], A * kk**2, rtol=0, atol=1e-12 * scale * kk[-1] ** 2)
    np.testing.assert_allclose(Cm[0], -2.0 * C, rtol=0, atol=1e-12 * np.max(np.abs(C)))
    np.testing.assert_allclose(Fm[0], F, rtol=1e-12, atol=1e-12 * np.max(np.abs(F)))
    low = np.tril(Lf[0], -1)
    np.testing.assert_allclose(low, np.tril(Lchol, -1), rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.diag(Lf[0]), 1.0 / np.diag(Lchol), rtol=1e-12)

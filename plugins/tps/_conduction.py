"""Theta-scheme (Crank-Nicolson / backward Euler) kernels for 1-D conduction through TPS slabs.

Finite-volume grid of N nodes through the thickness L: node 0 the outer face, node N-1 the inner
face, spacing dx = L/(N-1), half cells at both faces. Per unit area, node i has heat capacity
C_i = rho cp V_i (V_i = dx, dx/2 at the faces) and face i (between nodes i, i+1) conductance
G_i = k_face/dx. The scheme conserves energy exactly: sum C_i (T_i^{n+1} - T_i^n) equals dt times the
theta-weighted face flux. Inner face adiabatic. Outer face either prescribed (Dirichlet) or an energy
balance q_conv - eps sigma T^4, both at the end of each step, the radiation solved exactly
(:func:`surface_root`); conduction by the theta scheme.

Speed: arrays are node-major ``(N, P)`` so the innermost loops run over panels (SIMD) and no
sequential division chain limits throughput. The tridiagonal system is eliminated from the inner
face upwards, so the factorisation of rows 1..N-1 depends only on (dt, theta) and is reused across
steps; in the energy-balance mode only the outer row's pivot changes each step.
With a prescribed outer face and constant properties (the paper's case) ``march_modal`` solves the
same discrete system in the slab's modes: one eigenproblem serves every panel, because thickness only
scales the Fourier number, and each step is then three multiply-adds per mode and panel (about 4x
faster than the sweep; equal to it to rounding, tested).
``theta_step_numpy`` is a dense pure-numpy reference of one step, used by the tests.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from numba import njit

from rvw_framework.jit import prepare as _prepare_numba

_prepare_numba()  # before any kernel compiles: rvw_framework/jit.py says why
from rvw_framework.physics.gas import STEFAN_BOLTZMANN


@njit(cache=True)
def surface_root(a, c, b):
    """The root x of the outer face's balance a x + c x^4 = b (a > 0, c >= 0), K.

    a x: heat capacity and conduction (the interior eliminated), c x^4: the radiation eps sigma T^4,
    b: everything known. The outer face's boundary terms (convective flux in, radiation out) are
    taken at the end of the step (backward Euler) and the radiation is solved exactly (Newton),
    while conduction keeps the theta scheme (so energy is still conserved exactly). Why: the outer
    node under radiation is stiff -- its time constant rho cp (dx/2) / (4 eps sigma T^3) is ~0.1-0.3 s
    at 2,000 K against 10 s heating steps -- so Crank-Nicolson's weight on the old boundary terms
    makes it ring undamped (amplification ~ -1), and a radiation linearised about the old
    temperature underestimates the radiation of a surface heating within the step (the tangent of
    T^4 lies below it), so the wall overshoots: together +126 K on the Table 4 design's nose
    (2,248 K against 2,119 K converged). Backward Euler damps the stiff node (amplification ~0.03)
    and is accurate where it matters, because that node is quasi-steady (its heat-capacity term is
    ~1 % of the flux). f(x) = a x + c x^4 - b is convex and increasing for x >= 0, so Newton from the
    upper bound min(b/a, (b/c)^1/4) decreases monotonically to the root. b <= 0 (no positive root)
    returns b/a.
    """
    if b <= 0.0 or c <= 0.0:
        return b / a
    x = min(b / a, np.sqrt(np.sqrt(b / c)))
    for _ in range(60):
        x2 = x * x
        f = a * x + c * x2 * x2 - b
        step = f / (a + 4.0 * c * x2 * x)
        x -= step
        if abs(step) <= 1e-12 * x:
            break
    return x


@njit(cache=True)
def _factor(C, G, h, th, inv, e):
    """Upward elimination of rows 1..N-1: inv[i] = 1/b'_i, e[i] = c_{i-1}/b'_i (c_{i-1} = -th G_{i-1})."""
    N, P = C.shape
    for p in range(P):
        inv[N - 1, p] = 1.0 / (C[N - 1, p] / h + th * G[N - 2, p])
        e[N - 1, p] = -th * G[N - 2, p] * inv[N - 1, p]
    for i in range(N - 2, 0, -1):
        for p in range(P):
            gl = G[i - 1, p]
            gr = G[i, p]
            # b'_i = b_i - e_{i+1} a_{i+1}, a_{i+1} = -th G_i
            bp = C[i, p] / h + th * (gl + gr) + e[i + 1, p] * th * gr
            inv[i, p] = 1.0 / bp
            e[i, p] = -th * gl * inv[i, p]


@njit(cache=True)
def _step(T, wall_new, flux_old, flux_new, C, G, h, th, inv, e, eb, eps, d):
    """Advance T (N, P) one step in place with the factorisation (inv, e) of (C, G, h, th); d scratch."""
    N, P = T.shape
    om = 1.0 - th
    for i in range(1, N):
        for p in range(P):
            lap = G[i - 1, p] * (T[i - 1, p] - T[i, p])
            if i < N - 1:
                lap += G[i, p] * (T[i + 1, p] - T[i, p])
            d[i, p] = C[i, p] / h * T[i, p] + om * lap
    if not eb:
        for p in range(P):
            d[1, p] += th * G[0, p] * wall_new[p]
    for i in range(N - 2, 0, -1):
        for p in range(P):
            d[i, p] -= e[i + 1, p] * d[i + 1, p]
    if eb:
        es = eps * STEFAN_BOLTZMANN
        for p in range(P):
            t0 = T[0, p]
            g0 = G[0, p]
            # row 0 with its super-diagonal (c_0 = -th g0) eliminated by row 1 (a_1 = -th g0):
            # A T0' + eps sigma T0'^4 = B, the boundary terms at the step's end (see surface_root)
            tgi = th * g0 * inv[1, p]
            a0 = C[0, p] / h + th * g0 - th * g0 * tgi
            b0 = C[0, p] / h * t0 + flux_new[p] + om * g0 * (T[1, p] - t0) + tgi * d[1, p]
            T[0, p] = surface_root(a0, es, b0)
    else:
        for p in range(P):
            T[0, p] = wall_new[p]
    for p in range(P):
        T[1, p] = (d[1, p] + th * G[0, p] * T[0, p] * (1.0 if eb else 0.0)) * inv[1, p]
    for i in range(2, N):
        for p in range(P):
            T[i, p] = (d[i, p] + th * G[i - 1, p] * T[i - 1, p]) * inv[i, p]


@njit(cache=True, fastmath=True)
def march_uniform(T, wall, flux, cap, cond, dt, theta, eb, eps, outer_out, inner_out):
    """March all panels through all steps with constant properties: the theta scheme of
    :func:`theta_step` (equal to rounding) with the factorisation shared by the panels' blocks.

    cap (P,) = rho cp dx (J/(m^2 K)), cond (P,) = k/dx (W/(m^2 K)). Panels are processed in blocks
    small enough to stay in L1 cache; within a block the explicit part and the upward elimination
    are fused into one sweep and the back-substitution is the second.
    """
    N, P = T.shape
    S = wall.shape[0]
    B = 64
    Tl = np.empty((N, B))
    inv = np.empty((N, B))
    e = np.empty((N, B))
    d = np.empty((N, B))
    ch = np.empty(B)
    tg = np.empty(B)
    og = np.empty(B)
    for p0 in range(0, P, B):
        nb = min(B, P - p0)
        for i in range(N):
            for j in range(nb):
                Tl[i, j] = T[i, p0 + j]
        if not eb:
            for j in range(nb):
                Tl[0, j] = wall[0, p0 + j]
        for j in range(nb):
            outer_out[0, p0 + j] = Tl[0, j]
            inner_out[0, p0 + j] = Tl[N - 1, j]
        last_h = -1.0
        last_th = -1.0
        for s in range(S - 1):
            h = dt[s]
            th = theta[s]
            if h != last_h or th != last_th:
                for j in range(nb):
                    ch[j] = cap[p0 + j] / h
                    tg[j] = th * cond[p0 + j]
                    og[j] = (1.0 - th) * cond[p0 + j]
                    inv[N - 1, j] = 1.0 / (0.5 * ch[j] + tg[j])
                    e[N - 1, j] = -tg[j] * inv[N - 1, j]
                for i in range(N - 2, 0, -1):
                    for j in range(nb):
                        inv[i, j] = 1.0 / (ch[j] + 2.0 * tg[j] + e[i + 1, j] * tg[j])
                        e[i, j] = -tg[j] * inv[i, j]
                last_h = h
                last_th = th
            for j in range(nb):
                d[N - 1, j] = 0.5 * ch[j] * Tl[N - 1, j] + og[j] * (Tl[N - 2, j] - Tl[N - 1, j])
            for i in range(N - 2, 0, -1):
                for j in range(nb):
                    d[i, j] = (ch[j] * Tl[i, j] + og[j] * (Tl[i - 1, j] - 2.0 * Tl[i, j] + Tl[i + 1, j])
                               - e[i + 1, j] * d[i + 1, j])
            if eb:
                es = eps * STEFAN_BOLTZMANN
                for j in range(nb):
                    t0 = Tl[0, j]
                    tgi = tg[j] * inv[1, j]
                    a0 = 0.5 * ch[j] + tg[j] - tg[j] * tgi
                    b0 = 0.5 * ch[j] * t0 + flux[s + 1, p0 + j] + og[j] * (Tl[1, j] - t0) + tgi * d[1, j]
                    Tl[0, j] = surface_root(a0, es, b0)
            else:
                for j in range(nb):
                    Tl[0, j] = wall[s + 1, p0 + j]
            for i in range(1, N):
                for j in range(nb):
                    Tl[i, j] = (d[i, j] + tg[j] * Tl[i - 1, j]) * inv[i, j]
            for j in range(nb):
                outer_out[s + 1, p0 + j] = Tl[0, j]
                inner_out[s + 1, p0 + j] = Tl[N - 1, j]
        for i in range(N):
            for j in range(nb):
                T[i, p0 + j] = Tl[i, j]

@njit(cache=True)
def theta_step(T, wall_new, flux_old, flux_new, C, G, h, th, eb, eps):
    """One step with per-step coefficients C (N, P), G (N-1, P) (temperature-dependent properties)."""
    N, P = T.shape
    inv = np.empty((N, P))
    e = np.empty((N, P))
    d = np.empty((N, P))
    _factor(C, G, h, th, inv, e)
    _step(T, wall_new, flux_old, flux_new, C, G, h, th, inv, e, eb, eps, d)


def theta_step_numpy(T, wall_new, C, G, h, th):
    """Dense pure-numpy reference of one prescribed-outer-face step; T, C (N, P), G (N-1, P). Tests only."""
    N, P = T.shape
    out = T.copy()
    for p in range(P):  # reference implementation for tests, not a hot path
        A = np.zeros((N, N))
        for i in range(N - 1):
            g = G[i, p]
            A[i, i] -= g
            A[i, i + 1] += g
            A[i + 1, i + 1] -= g
            A[i + 1, i] += g
        M = np.diag(C[:, p] / h) - th * A
        rhs = C[:, p] / h * T[:, p] + (1 - th) * A @ T[:, p]
        out[1:, p] = np.linalg.solve(M[1:, 1:], rhs[1:] - M[1:, 0] * wall_new[p])
        out[0, p] = wall_new[p]
    return out


@lru_cache(maxsize=8)
def unit_modes(n_nodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Modes of the prescribed-outer-face slab in units of the panel: (lam (n,), phi (n, n)), n = N-1.

    With constant properties every panel's system for nodes 1..N-1 is C du/dt = A u + G0 e_1 T_0 with
    C = (rho cp dx) D, A = (k/dx) A1 (D = diag(1, .., 1, 1/2) and A1 the unit conductance Laplacian):
    one generalised eigenproblem A1 phi = lam D phi serves all panels, whatever their thickness.
    phi is D-orthonormal (phi^T D phi = I); lam < 0.
    """
    n = n_nodes - 1
    a1 = np.zeros((n, n))
    i = np.arange(n)
    a1[i, i] = -2.0
    a1[-1, -1] = -1.0
    a1[i[:-1], i[:-1] + 1] = 1.0
    a1[i[:-1] + 1, i[:-1]] = 1.0
    d = np.ones(n)
    d[-1] = 0.5
    s = 1.0 / np.sqrt(d)
    lam, q = np.linalg.eigh(s[:, None] * a1 * s[None, :])
    phi = s[:, None] * q
    lam.flags.writeable = phi.flags.writeable = False  # cached: shared by every caller
    return lam, phi


@njit(cache=True, fastmath=True)
def march_modal(y, wall, fourier, dt, theta, lam, phi_first, phi_last, inner_out):
    """Prescribed outer face, constant properties: march every panel in modal coordinates.

    The theta-scheme (C/h - th A) u' = (C/h + (1-th) A) u + G0 e_1 (th w' + (1-th) w) becomes, in the
    modes u = phi y, one independent recurrence per mode, y_k' = mu_k y_k + nu_k (th w' + (1-th) w),
    mu_k = (1 + (1-th) r lam_k) / (1 - th r lam_k), nu_k = r phi_1k / (1 - th r lam_k), r = k h/(rho cp dx^2).
    The same discrete solution as the tridiagonal sweep (to rounding), with no division chain: a
    step costs three multiply-adds per mode and panel.

    y (n, P) modal amplitudes (advanced in place); wall (S, P); fourier (P,) = k/(rho cp dx^2) (1/s);
    dt, theta (S-1,); lam, phi_first, phi_last (n,) from :func:`unit_modes`; inner_out (S, P).
    """
    n, P = y.shape
    S = wall.shape[0]
    B = 128
    yl = np.empty((n, B))
    mu = np.empty((n, B))
    nu = np.empty((n, B))
    acc = np.empty(B)
    src = np.empty(B)
    for p0 in range(0, P, B):
        nb = min(B, P - p0)
        for k in range(n):
            for j in range(nb):
                yl[k, j] = y[k, p0 + j]
        for j in range(nb):
            acc[j] = 0.0
        for k in range(n):
            for j in range(nb):
                acc[j] += phi_last[k] * yl[k, j]
        for j in range(nb):
            inner_out[0, p0 + j] = acc[j]
        last_h = -1.0
        last_th = -1.0
        for s in range(S - 1):
            h = dt[s]
            th = theta[s]
            if h != last_h or th != last_th:
                for k in range(n):
                    for j in range(nb):
                        rl = fourier[p0 + j] * h * lam[k]
                        den = 1.0 / (1.0 - th * rl)
                        mu[k, j] = (1.0 + (1.0 - th) * rl) * den
                        nu[k, j] = fourier[p0 + j] * h * phi_first[k] * den
                last_h = h
                last_th = th
            for j in range(nb):
                acc[j] = 0.0
                src[j] = th * wall[s + 1, p0 + j] + (1.0 - th) * wall[s, p0 + j]
            for k in range(n):
                for j in range(nb):
                    v = mu[k, j] * yl[k, j] + nu[k, j] * src[j]
                    yl[k, j] = v
                    acc[j] += phi_last[k] * v
            for j in range(nb):
                inner_out[s + 1, p0 + j] = acc[j]
        for k in range(n):
            for j in range(nb):
                y[k, p0 + j] = yl[k, j]

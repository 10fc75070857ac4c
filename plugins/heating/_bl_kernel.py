"""Compiled radiative equilibrium for the laminar boundary layer (private to laminar_boundary_layer).

The boundary-layer flux depends on the wall only through T* = a + b T_w and the driving difference:
q(T_w) = F h(T*) (T_aw - T_w), h(T*) = (sqrt(T*)/(T* + S))^1/2, clipped at 0, F >= 0 per element.
For T* above Sutherland's S it falls with T_w, so q(T_w) = eps sigma T_w^4 has one root between the
floor and min(T_aw, (q(T_floor)/eps sigma)^1/4).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from rvw_framework.jit import prepare as _prepare_numba

_prepare_numba()  # before any kernel compiles: rvw_framework/jit.py says why



@njit(cache=True, fastmath=True, error_model="numpy")
def _flux(F, a, b, taw, S, t):  # pragma: no cover - compiled
    ts = max(a + b * t, 1.0)
    return max(F * np.sqrt(np.sqrt(ts) / (ts + S)) * (taw - t), 0.0)


@njit(cache=True, fastmath=True, error_model="numpy")
def _newton_sweep(F, a, b, taw, S, es, lo, hi, t):  # pragma: no cover - compiled
    """One Newton step (analytic derivative) per element, clamped to [lo, hi]; branch-free (SIMD)."""
    for j in range(t.size):
        tj = t[j]
        ts = max(a + b * tj, 1.0)
        h = np.sqrt(np.sqrt(ts) / (ts + S))
        dh = h * (0.25 / ts - 0.5 / (ts + S))
        d = taw - tj
        g = F[j] * h * d - es * tj * tj * tj * tj
        dg = F[j] * (b * dh * d - h) - 4.0 * es * tj * tj * tj
        t[j] = min(max(tj - g / dg, lo[j]), hi[j])


@njit(cache=True, fastmath=True, error_model="numpy")
def _newton_row(F, a, b, taw, S, es, lo, hi, t, prev):  # pragma: no cover - compiled
    """At most 8 Newton sweeps over the row from the upper bound; from the fourth on, stop once no
    element moved by more than 1e-12 of the floor (``lo``). The test is a separate loop so the
    sweep itself stays vectorised (a reduction inside it would not be)."""
    for k in range(8):
        if k >= 3:
            prev[:] = t
        _newton_sweep(F, a, b, taw, S, es, lo, hi, t)
        if k >= 3 and np.max(np.abs(t - prev)) <= 1e-12 * lo[0]:
            return


@njit(cache=True, error_model="numpy")
def _safeguarded(F, a, b, taw, S, es, lo, hi):  # pragma: no cover - compiled
    """Bisection-safeguarded Newton for one element (the rare ones the fixed-count pass misses)."""
    t = hi
    for _ in range(200):
        g = _flux(F, a, b, taw, S, t) - es * t**4
        if g > 0.0:
            lo = t
        else:
            hi = t
        ts = max(a + b * t, 1.0)
        h = np.sqrt(np.sqrt(ts) / (ts + S))
        dg = F * (b * h * (0.25 / ts - 0.5 / (ts + S)) * (taw - t) - h) - 4.0 * es * t**3
        tn = t - g / dg if dg != 0.0 else 0.5 * (lo + hi)
        if not (lo < tn < hi):
            tn = 0.5 * (lo + hi)
        if abs(tn - t) <= 1e-13 * t:
            return tn
        t = tn
    return t


@njit(cache=True, error_model="numpy")
def bl_equilibrium(F2, a1, b, taw1, S, es, floor, tol):  # pragma: no cover - compiled
    """(T_w, q) of shape F2 (T, P); a1, taw1 (T,): per-time T*(T_w = 0) and T_aw; b = dT*/dT_w."""
    n_t, n_p = F2.shape
    t_out = np.empty((n_t, n_p))
    q_out = np.empty((n_t, n_p))
    F = np.empty(n_p)
    lo = np.empty(n_p)
    hi = np.empty(n_p)
    t = np.empty(n_p)
    prev = np.empty(n_p)
    q_floor = np.empty(n_p)
    for r in range(n_t):
        a, taw = a1[r], taw1[r]
        # at the floor, T* and so h(T*) are the same for every panel of the row
        ts = max(a + b * floor, 1.0)
        drive_floor = np.sqrt(np.sqrt(ts) / (ts + S)) * (taw - floor)
        for j in range(n_p):
            v = F2[r, j]
            F[j] = v if np.isfinite(v) and v > 0.0 else 0.0
            q_floor[j] = max(F[j] * drive_floor, 0.0)
            lo[j] = floor
            hi[j] = max(min(np.sqrt(np.sqrt(q_floor[j] / es)), taw), floor)
            t[j] = hi[j]
        _newton_row(F, a, b, taw, S, es, lo, hi, t, prev)
        for j in range(n_p):
            if q_floor[j] <= es * floor**4:
                t_out[r, j] = floor
                q_out[r, j] = q_floor[j]
                continue
            tj = t[j]
            q = _flux(F[j], a, b, taw, S, tj)
            rad = es * tj**4
            if not abs(q - rad) <= tol * rad:
                tj = _safeguarded(F[j], a, b, taw, S, es, floor, hi[j])
                q = _flux(F[j], a, b, taw, S, tj)
            t_out[r, j] = tj
            q_out[r, j] = q
    return t_out, q_out

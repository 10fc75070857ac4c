"""Radiative-equilibrium wall temperature: solvers of q(T_w) = eps sigma T_w^4 (the paper's eq. 4).

Kind-independent kernels (no correlation, no panel geometry): the heating model
(:mod:`rvw_framework.evaluation.heating`) calls them on the (times x panels) grid of one region.

* :func:`radiative_equilibrium` -- any flux q(T_w): a safeguarded Newton iteration whose dq/dT_w is
  the secant slope of successive flux values (so a correlation whose hot-wall dependence is unknown
  works), started from the upper bound T_up = (q(T_floor)/(eps sigma))^1/4 and kept inside a bracket
  (bisection fallback). Where q(T_floor) <= eps sigma T_floor^4 the wall stays at T_floor and the
  reported flux is q(T_floor).
* :func:`linear_radiative_equilibrium` -- fluxes linear in T_w (q = max(q0 + slope T_w, 0),
  optionally capped by a second linear flux): the same roots from the two coefficient arrays, in
  compiled kernels, without calling the correlation.
* :func:`combine_roots` -- the root of min/max of two falling fluxes from each flux's own root.

Temperatures in K, fluxes in W/m^2, sigma = :data:`rvw_framework.physics.gas.STEFAN_BOLTZMANN`.
"""
from __future__ import annotations

from typing import Callable

import numpy as np
from numba import njit, types
from numba.extending import overload

from rvw_framework.jit import prepare as _prepare_numba
from rvw_framework.jit import single_specialisation

_prepare_numba()  # before any kernel compiles: rvw_framework/jit.py says why
from rvw_framework.physics.gas import STEFAN_BOLTZMANN

__all__ = ["radiative_equilibrium", "linear_radiative_equilibrium", "combine_roots"]

def radiative_equilibrium(
    heat_flux: Callable[..., np.ndarray],
    emissivity: float,
    floor_K: float,
    shape: tuple[int, ...],
    tolerance: float = 1e-9,
    max_iterations: int = 40,
    indexed: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """Solve q(T_w) = eps sigma T_w^4 elementwise; returns (T_w, q(T_w)) of ``shape``.

    ``heat_flux(T_w)`` returns the flux at wall temperatures of ``shape``. ``indexed=True`` states that
    it also accepts a second argument ``flat_index`` (an int array into the flattened ``shape``) and
    then takes 1-D wall temperatures of those elements only, so the iteration spends time only where
    it has not converged.
    Safeguarded Newton with the secant slope of q (see the module); elements with
    q(T_floor) <= eps sigma T_floor^4 get T_floor. Converged when |q - eps sigma T^4| <=
    tolerance * eps sigma T^4 everywhere.
    """
    es = emissivity * STEFAN_BOLTZMANN
    floor = float(floor_K)
    lo = np.full(shape, floor)
    q_lo = np.nan_to_num(np.broadcast_to(_call(heat_flux, lo, None, indexed), shape).astype(float), nan=0.0, posinf=0.0)
    heated = q_lo > es * floor**4
    if not heated.any():
        return lo, q_lo
    flat_q_lo = q_lo.ravel()

    def q_at(t_sub: np.ndarray, idx: np.ndarray) -> np.ndarray:
        out = _call(heat_flux, t_sub, idx, indexed, shape)
        return np.nan_to_num(np.asarray(out, dtype=float), nan=0.0, posinf=0.0)

    sel = np.flatnonzero(heated.ravel())
    q0 = flat_q_lo[sel]
    t = np.sqrt(np.sqrt(q0 / es))
    q = q_at(t, sel)
    b_lo = np.full(sel.size, floor)
    # If q grows with T_w (unusual), T_up is not an upper bound: widen until it is.
    for _ in range(60):
        above = q > es * (t * t) ** 2
        if not above.any():
            break
        b_lo = np.where(above, t, b_lo)
        t = np.where(above, 2.0 * t, t)
        q = q_at(t, sel)
    b_hi = t.copy()
    slope = (q - q0) / np.where(t > floor, t - floor, 1.0)
    t, q, slope = _solve_secant_model(q_at, sel, t, q, q0, slope, floor, es, b_lo, b_hi)
    tw_sel, q_sel = t.copy(), q.copy()
    act = np.arange(sel.size)        # positions in sel still iterating
    for _ in range(max_iterations):
        rad = es * (t * t) ** 2  # (t*t)**2: numpy squares by multiplication, t**4 calls pow
        f = q - rad
        done = np.abs(f) <= tolerance * rad
        if done.any():
            tw_sel[act[done]] = t[done]
            q_sel[act[done]] = q[done]
            keep = ~done
            act, t, q, f, rad = act[keep], t[keep], q[keep], f[keep], rad[keep]
            b_lo, b_hi, slope = b_lo[keep], b_hi[keep], slope[keep]
        if act.size == 0:
            break
        b_lo = np.where(f > 0, t, b_lo)
        b_hi = np.where(f > 0, b_hi, t)
        # the root of the quartic on the secant line through the current point (no correlation call)
        t_new = _quartic_root(q - slope * t, slope, es, t, b_lo, b_hi)
        bad = ~((t_new >= b_lo) & (t_new <= b_hi)) | ~np.isfinite(t_new)
        t_new = np.where(bad, 0.5 * (b_lo + b_hi), t_new)
        q_new = q_at(t_new, sel[act])
        dt = t_new - t
        slope = np.where(np.abs(dt) > 1e-12 * t, (q_new - q) / np.where(dt != 0, dt, 1.0), slope)
        t, q = t_new, q_new
    if act.size:  # not converged within max_iterations: keep the last iterate
        tw_sel[act], q_sel[act] = t, q
    tw = lo.ravel().copy()
    qq = flat_q_lo.copy()
    tw[sel] = tw_sel
    qq[sel] = q_sel
    return tw.reshape(shape), qq.reshape(shape)

def _solve_secant_model(q_at, sel, t, q, q0, slope, floor, es, b_lo, b_hi):
    """Solve the quartic on the secant model q(T) ~ q0 + slope (T - T_floor), then check it once.

    Many correlations are linear in the wall temperature (Tauber's hot-wall factor 1 - cp T_w/(V^2/2),
    a cold-wall one with slope 0), for which the model is exact and the root is found without any
    further correlation call; for the others it is a good start for the safeguarded iteration that
    follows. Costs one correlation call (the check) instead of one per Newton step.
    """
    tm = _quartic_root(q0 - slope * floor, slope, es, t, b_lo, b_hi)
    qm = q_at(tm, sel)
    dt = tm - t
    slope = np.where(np.abs(dt) > 1e-12 * t, (qm - q) / np.where(dt != 0, dt, 1.0), slope)
    return tm, qm, slope


@njit(cache=True, error_model="numpy")
def _quartic_root(a, b, es, t0, lo, hi):  # pragma: no cover - compiled
    """Root of a + b T - es T^4 = 0 in [lo, hi] per element: the vectorised Newton from above where it
    lands in the bracket with a small residual, else Newton from t0 safeguarded by bisection."""
    fast = _newton_from_above(a, b, es, 0.0, 8)
    out = np.empty_like(t0)
    for i in range(t0.size):
        t = fast[i]
        t2 = t * t
        rad = es * t2 * t2
        if lo[i] <= t <= hi[i] and abs(a[i] + b[i] * t - rad) <= 1e-11 * rad:
            out[i] = t
            continue
        t, l, h = t0[i], lo[i], hi[i]
        for _ in range(60):
            g = a[i] + b[i] * t - es * t**4
            if g > 0.0:
                l = t
            else:
                h = t
            dg = b[i] - 4.0 * es * t**3
            tn = t - g / dg if dg != 0.0 else 0.5 * (l + h)
            if not (l <= tn <= h):
                tn = 0.5 * (l + h)
            if abs(tn - t) <= 1e-14 * t:
                t = tn
                break
            t = tn
        out[i] = t
    return out


def linear_radiative_equilibrium(q0, slope, q0_cap, slope_cap, emissivity, floor_K: float,
                                 shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Radiative equilibrium for fluxes linear in T_w: q(T) = max(q0 + slope T, 0), optionally capped
    by a second linear flux (q = min of the two). Same result as :func:`radiative_equilibrium` on the
    equivalent ``heat_flux``: the root of the quartic q(T) = eps sigma T^4 (for the capped flux the
    smaller of the two roots, since both fluxes fall with T_w), and T_floor where q(T_floor) is below
    eps sigma T_floor^4.

    ``emissivity``: one number, or a ``(P,)`` array with one per panel (column), e.g. a zoned TPS's
    surface materials: the same roots as one solve per distinct value (a per-time cap keeps one
    root per time and distinct emissivity).
    """
    es = (np.full(shape[1], float(emissivity) * STEFAN_BOLTZMANN) if np.ndim(emissivity) == 0
          else np.ascontiguousarray(np.asarray(emissivity, dtype=float).reshape(shape[1]) * STEFAN_BOLTZMANN))

    def full(a):  # broadcast views: the kernel reads them in place, no copies
        return np.broadcast_to(np.asarray(a, dtype=float), shape)

    has_cap = q0_cap is not None
    args = [full(q0), full(slope)]
    args += [full(q0_cap), full(slope_cap)] if has_cap else [args[0], args[1]]
    # a cap that varies only with time (the stagnation point's) has one root per time, not per panel
    cap_per_time = has_cap and shape[1] > 0 and all(a.strides[1] == 0 for a in args[2:])
    kernel = single_specialisation(_linear_equilibrium_kernel, _LINEAR_KERNEL_SIGNATURE)
    t, q = kernel(*args, bool(has_cap), bool(cap_per_time), es, float(floor_K))
    return t, q


@njit(cache=True, error_model="numpy")
def _linear_root(q0, s, es, floor):  # pragma: no cover - compiled
    """Root of q0 + s T = es T^4 above the floor; floor if unheated.

    g(T) = q0 + s T - es T^4 is concave, so Newton from an upper bound descends monotonically onto
    the root (quadratically); the bisection bracket only guards against round-off.
    """
    f2 = floor * floor
    if q0 + s * floor <= es * f2 * f2:
        return floor
    lo = floor
    if s <= 0.0:
        hi = np.sqrt(np.sqrt(q0 / es))
    else:
        hi = max(np.sqrt(np.sqrt(2.0 * q0 / es)), (2.0 * s / es) ** (1.0 / 3.0), floor)
    t = hi
    for _ in range(60):
        t2 = t * t
        g = q0 + s * t - es * t2 * t2
        if g > 0.0:
            lo = t
        else:
            hi = t
        dg = s - 4.0 * es * t2 * t
        tn = t - g / dg if dg != 0.0 else 0.5 * (lo + hi)
        if not (lo <= tn <= hi):
            tn = 0.5 * (lo + hi)
        if abs(tn - t) <= 1e-12 * t:  # quadratic convergence: the next step would be ~1e-24
            return tn
        t = tn
    return t


def _es_at(es, i):
    """eps sigma of element i: ``es`` itself if one number, else ``es[i]`` (compiled inline)."""
    return es if np.ndim(es) == 0 else es[i]


@overload(_es_at, inline="always")
def _ol_es_at(es, i):
    # a scalar stays in a register, so the sweeps vectorise; per-element loads of es (a zoned TPS)
    # do not (the unzoned kernel ran 1.7 times slower when every call took the array)
    if isinstance(es, types.Array):
        return lambda es, i: es[i]
    return lambda es, i: es


@njit(cache=True, fastmath=True, error_model="numpy")
def _newton_from_above(q0, s, es, floor, n_iter):  # pragma: no cover - compiled
    """At most ``n_iter`` Newton sweeps on g(T) = q0 + s T - es T^4 from the cold-wall upper bound. g
    is concave and decreasing there, so the iterates descend monotonically onto the root. Iterations
    are the outer loop and elements the inner one, which has no branches, so it vectorises (SIMD);
    from the fourth sweep on it stops once no element moved by more than 1e-12 of the floor (the
    test is a separate loop, so the sweep stays vectorised)."""
    n = q0.size
    t = np.empty(n)
    prev = np.empty(n)
    for i in range(n):
        t[i] = max(np.sqrt(np.sqrt(max(q0[i], 0.0) / _es_at(es, i))), floor)
    for k in range(n_iter):
        if k >= 3:
            prev[:] = t
        for i in range(n):
            ti = t[i]
            t2 = ti * ti
            e = _es_at(es, i)
            t[i] = ti - (q0[i] + s[i] * ti - e * t2 * t2) / (s[i] - 4.0 * e * t2 * ti)
        if k >= 3 and np.max(np.abs(t - prev)) <= 1e-12 * max(floor, 1.0):
            break
    return t


@njit(cache=True, error_model="numpy")
def _row(a, i, out):  # pragma: no cover - compiled
    """Row i of a (T, P) array of any layout into ``out``; NaN and inf (no flux) become 0."""
    for j in range(out.size):
        v = a[i, j]
        out[j] = v if np.isfinite(v) else 0.0


#: The one compiled signature of the kernel: its four (T, P) inputs as readonly arrays of any layout
#: (broadcast views of per-time or per-panel factors, or full arrays), read element by element, and
#: eps sigma per panel (P,) (a zoned TPS has a few surface materials)
_LINEAR_KERNEL_SIGNATURE = (types.Array(types.float64, 2, "A", readonly=True),) * 4 + (
    types.boolean, types.boolean, types.Array(types.float64, 1, "A", readonly=True), types.float64)


@njit(cache=True, error_model="numpy")
def _linear_equilibrium_kernel(q0_2d, s_2d, q0c_2d, sc_2d, has_cap, cap_per_time, es, floor):  # pragma: no cover - compiled
    """Row by row (one time at a time), so every temporary stays in cache and broadcast inputs
    (a per-time cap, stride 0 across panels) are never expanded in memory; such a cap is solved
    once per row and distinct emissivity. es (P,): eps sigma per panel (a few distinct values)."""
    n_t, n_p = q0_2d.shape
    t_out = np.empty((n_t, n_p))
    q_out = np.empty((n_t, n_p))
    q0, s, q0c, sc = np.empty(n_p), np.empty(n_p), np.empty(n_p), np.empty(n_p)
    tc_fast = np.empty(n_p)
    # the distinct values of es (a zoned TPS has a few surface materials) and each panel's index
    es_values = np.empty(max(n_p, 1))
    es_index = np.empty(n_p, dtype=np.intp)
    n_values = 0
    for i in range(n_p):
        j = 0
        while j < n_values and es_values[j] != es[i]:
            j += 1
        if j == n_values:
            es_values[j] = es[i]
            n_values += 1
        es_index[i] = j
    tc_values = np.empty(max(n_values, 1))
    bad = np.empty(n_p, dtype=np.bool_)
    f2 = floor * floor
    for r in range(n_t):
        _row(q0_2d, r, q0)
        _row(s_2d, r, s)
        t_fast = (_newton_from_above(q0, s, es_values[0], floor, 8) if n_values == 1
                  else _newton_from_above(q0, s, es, floor, 8))
        if has_cap:
            _row(q0c_2d, r, q0c)
            _row(sc_2d, r, sc)
            if cap_per_time:
                for k in range(n_values):
                    tc_values[k] = _linear_root(q0c[0], sc[0], es_values[k], floor)
                for i in range(n_p):
                    tc_fast[i] = tc_values[es_index[i]]
            else:
                tc_fast = (_newton_from_above(q0c, sc, es_values[0], floor, 8) if n_values == 1
                           else _newton_from_above(q0c, sc, es, floor, 8))
        if n_values == 1:  # one emissivity (an unzoned TPS): the vectorised form (see _es_at)
            _accept_row(t_fast, tc_fast, q0, s, q0c, sc, has_cap, es_values[0], floor, t_out[r], q_out[r], bad)
        else:
            _accept_row(t_fast, tc_fast, q0, s, q0c, sc, has_cap, es, floor, t_out[r], q_out[r], bad)
        for i in range(n_p):
            if bad[i]:  # rare: the vectorised iterate did not solve the element; exact scalar path
                t = _checked(t_fast[i], q0[i], s[i], es[i], floor, f2)
                q = max(q0[i] + s[i] * t, 0.0)
                # The cap's root lies below t only where the cap is below the flux at t (both fall with T_w).
                if has_cap and q0c[i] + sc[i] * t < q:
                    tc = _checked(tc_fast[i], q0c[i], sc[i], es[i], floor, f2)
                    if tc < t:
                        t = tc
                    q = min(max(q0[i] + s[i] * t, 0.0), max(q0c[i] + sc[i] * t, 0.0))
                t_out[r, i] = t
                q_out[r, i] = q
    return t_out, q_out


@njit(cache=True, fastmath=True, error_model="numpy")
def _accept_row(t_fast, tc_fast, q0, s, q0c, sc, has_cap, es, floor, t_row, q_row, bad):  # pragma: no cover - compiled
    """Branch-free (vectorised) acceptance of the Newton iterates of one row: the root of the flux,
    or of the cap where the cap is below the flux, or the floor where unheated. ``bad`` flags the
    elements whose iterate fails the residual test; the caller redoes those exactly. es: one number
    or one per element."""
    f4 = floor * floor * floor * floor
    for i in range(t_fast.size):
        e = _es_at(es, i)
        heated = q0[i] + s[i] * floor > e * f4
        t = t_fast[i] if heated else floor
        rad = e * t * t * t * t
        ok = (not heated) or (t >= floor and abs(q0[i] + s[i] * t - rad) <= 0.5e-11 * rad)
        q = max(q0[i] + s[i] * t, 0.0)
        if has_cap:
            capped = q0c[i] + sc[i] * t < q
            cheated = q0c[i] + sc[i] * floor > e * f4
            tc = tc_fast[i] if cheated else floor
            radc = e * tc * tc * tc * tc
            okc = (not cheated) or (tc >= floor and abs(q0c[i] + sc[i] * tc - radc) <= 0.5e-11 * radc)
            ok = ok and ((not capped) or okc)
            t2 = tc if (capped and tc < t) else t
            qc = min(max(q0[i] + s[i] * t2, 0.0), max(q0c[i] + sc[i] * t2, 0.0))
            q = qc if capped else q
            t = t2
        t_row[i] = t
        q_row[i] = q
        bad[i] = not ok


@njit(cache=True, error_model="numpy")
def _checked(t, q0, s, es, floor, f2):  # pragma: no cover - compiled
    """The vectorised iterate if it solved the element (and it is heated), else the safeguarded root."""
    if q0 + s * floor <= es * f2 * f2:
        return floor
    t2 = t * t
    rad = es * t2 * t2
    if t >= floor and abs(q0 + s * t - rad) <= 1e-11 * rad:
        return t
    return _linear_root(q0, s, es, floor)


def combine_roots(a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray], pick) -> tuple[np.ndarray, np.ndarray]:
    """Roots of min/max of two falling fluxes from each flux's own (T_w, q); ties (both at the floor)
    take min/max of the fluxes, as the combined flux at the floor is."""
    (ta, qa), (tb, qb) = a, b
    t = pick(ta, tb)
    q = np.where(ta == tb, pick(qa, qb), np.where(t == ta, qa, qb))
    return t, q

def _call(heat_flux: Callable[..., np.ndarray], tw: np.ndarray, idx: np.ndarray | None, indexed: bool,
          shape=None) -> np.ndarray:
    """heat_flux on the elements ``idx`` (flat) only if it supports that (``indexed``), else on the full array."""
    if idx is None:
        return heat_flux(tw)
    n = int(np.prod(shape))
    # Gathering flow and site per element costs about as much as one correlation call on the full
    # grid, so it pays only once most elements have converged.
    if indexed and idx.size < 0.3 * n:
        return heat_flux(tw, idx)
    full = np.full(n, 285.0)
    full[idx] = tw
    return np.broadcast_to(heat_flux(full.reshape(shape)), shape).ravel()[idx]


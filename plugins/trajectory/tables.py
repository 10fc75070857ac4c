"""Compiled tables of the flight environment shared by the trajectory models: the atmosphere as a
uniform altitude table (ln rho and speed of sound) and the aerodynamic coefficients as monotone
piecewise cubics (PCHIP) in Mach. Both are C1, so the step control sees no kinks.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from rvw_framework.jit import prepare as _prepare_numba

_prepare_numba()  # before any kernel compiles: rvw_framework/jit.py says why
from rvw_framework import AeroTable


class AtmosphereTable(NamedTuple):
    """ln density and speed of sound at altitudes h0_m + dh_m * i (m, uniform)."""

    h0_m: float
    dh_m: float
    ln_density: np.ndarray  # ln(kg/m^3)
    speed_of_sound_m_s: np.ndarray


class AeroSpline(NamedTuple):
    """CL(M) and CD(M) as piecewise cubics on ``mach_knots`` (coefficients (4, n-1), highest power first)."""

    mach_knots: np.ndarray
    cl_coef: np.ndarray
    cd_coef: np.ndarray


class AeroGrid(NamedTuple):
    """CL(M, alpha), CD(M, alpha): for each angle alpha0_rad + k dalpha_rad of a uniform grid
    (k = 0 .. A-1) a PCHIP cubic in Mach on ``mach_knots`` (coefficients (A, 4, n-1), highest
    power first; (A, 4, 1) with one Mach value). :func:`grid_eval` reads it."""

    mach_knots: np.ndarray
    alpha0_rad: float
    dalpha_rad: float
    cl_coef: np.ndarray
    cd_coef: np.ndarray


#: the grid of a flight that flies no alpha control (never read: the model checks for alpha nodes first)
EMPTY_AERO_GRID = AeroGrid(np.zeros(1), 0.0, 1.0, np.zeros((1, 4, 1)), np.zeros((1, 4, 1)))

_ATM_CACHE: dict[tuple, AtmosphereTable] = {}


def atmosphere_table(atmosphere, h_top_m: float) -> AtmosphereTable:
    """Uniform table from -2 km to ``h_top_m`` + 10 km at 50 m; cached per atmosphere options.
    Raises ValueError if the atmosphere gives non-finite or non-positive values there."""
    try:
        key = (type(atmosphere).__qualname__, repr(sorted(atmosphere.options().items())), h_top_m)
    except Exception:
        key = None
    if key is not None and key in _ATM_CACHE:
        return _ATM_CACHE[key]
    h0, dh = -2000.0, 50.0
    h = h0 + dh * np.arange(int((h_top_m + 10e3 - h0) / dh) + 1)
    s = atmosphere(h)
    lnrho = np.log(np.asarray(s.density_kg_m3, dtype=float))
    a = np.asarray(s.speed_of_sound_m_s, dtype=float)
    if not (np.all(np.isfinite(lnrho)) and np.all(np.isfinite(a)) and np.all(a > 0)):
        raise ValueError("non-finite density or speed of sound between -2 km and the entry altitude")
    out = AtmosphereTable(h0, dh, np.ascontiguousarray(lnrho), np.ascontiguousarray(a))
    if key is not None:
        if len(_ATM_CACHE) > 16:
            _ATM_CACHE.clear()
        _ATM_CACHE[key] = out
    return out


def aero_spline(aero: AeroTable) -> AeroSpline:
    """PCHIP (C1, shape-preserving) cubic coefficients of CL(M), CD(M) of the table."""
    mk = np.asarray(aero.mach, dtype=float)
    cl = np.asarray(aero.CL, dtype=float)
    cd = np.asarray(aero.CD, dtype=float)
    if mk.size == 1:
        return AeroSpline(mk, np.array([[0.0], [0.0], [0.0], [cl[0]]]), np.array([[0.0], [0.0], [0.0], [cd[0]]]))
    return AeroSpline(np.ascontiguousarray(mk), pchip_coefficients(mk, cl), pchip_coefficients(mk, cd))


def aero_grid(aero: AeroTable) -> AeroGrid:
    """The :class:`AeroGrid` of a table's Mach x alpha coefficients (``AeroTable.alpha_grid_rad``,
    ``CL_grid``, ``CD_grid``). ValueError if the table has none, or its alpha grid is not uniform
    and increasing with at least 3 angles."""
    al = aero.alpha_grid_rad
    if al is None or aero.CL_grid is None or aero.CD_grid is None:
        raise ValueError("the aero table has no Mach x alpha grid (the schedule asked for none)")
    al = np.asarray(al, dtype=float)
    d = np.diff(al)
    if al.size < 3 or not np.all(d > 0) or np.ptp(d) > 1e-9 * d[0]:
        raise ValueError("alpha_grid_rad must be at least 3 increasing, uniformly spaced angles")
    mk = np.asarray(aero.mach, dtype=float)
    cl, cd = np.asarray(aero.CL_grid, dtype=float), np.asarray(aero.CD_grid, dtype=float)
    cols = []
    for z in (cl, cd):
        per = [aero_spline_from(mk, z[:, k]) for k in range(al.size)]
        cols.append(np.ascontiguousarray(np.stack(per)))
    return AeroGrid(np.ascontiguousarray(mk), float(al[0]), float(d[0]), cols[0], cols[1])


def aero_spline_from(mach: np.ndarray, y: np.ndarray) -> np.ndarray:
    """PCHIP coefficients (4, n-1) of y(M) (the (4, 1) constant for one Mach value), as :func:`aero_spline`."""
    if mach.size == 1:
        return np.array([[0.0], [0.0], [0.0], [float(y[0])]])
    return pchip_coefficients(mach, y)


@njit(cache=True)
def pchip_locate(x, knots):
    """(interval, offset) of x on ``knots`` for :func:`pchip_eval` and :func:`_grid_at`: interval -1
    below the first knot or for a single knot (held), the last interval's end above the last."""
    n = knots.shape[0]
    if n == 1 or x <= knots[0]:
        return -1, 0.0
    if x >= knots[n - 1]:
        return n - 2, knots[n - 1] - knots[n - 2]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if knots[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, x - knots[lo]


@njit(cache=True)
def _grid_at(coef, k, lo, d):
    """The Mach cubic of grid angle k at the located (interval, offset)."""
    if lo < 0:
        return coef[k, 3, 0]
    return ((coef[k, 0, lo] * d + coef[k, 1, lo]) * d + coef[k, 2, lo]) * d + coef[k, 3, lo]


@njit(cache=True)
def _grid_alpha(coef, lo, d, i, w):
    """Cubic Hermite in alpha on grid interval i (fraction w) with slopes by central differences
    (second-order one-sided at the grid's ends): exact for a coefficient quadratic in alpha."""
    A = coef.shape[0]
    f0 = _grid_at(coef, i, lo, d)
    f1 = _grid_at(coef, i + 1, lo, d)
    if i == 0:
        f2 = _grid_at(coef, 2, lo, d)
        m0 = 0.5 * (-3.0 * f0 + 4.0 * f1 - f2)
    else:
        fm = _grid_at(coef, i - 1, lo, d)
        m0 = 0.5 * (f1 - fm)
    if i + 1 == A - 1:
        fm = _grid_at(coef, i - 1, lo, d)
        m1 = 0.5 * (3.0 * f1 - 4.0 * f0 + fm)
    else:
        f2 = _grid_at(coef, i + 2, lo, d)
        m1 = 0.5 * (f2 - f0)
    w2 = w * w
    w3 = w2 * w
    return ((2 * w3 - 3 * w2 + 1) * f0 + (w3 - 2 * w2 + w) * m0 + (-2 * w3 + 3 * w2) * f1 + (w3 - w2) * m1)


@njit(cache=True)
def grid_eval(mach, alpha, knots, alpha0, dalpha, cl_coef, cd_coef):
    """(CL, CD) at (Mach, alpha rad) of an :class:`AeroGrid`'s arrays: PCHIP in Mach at the grid
    angles, cubic Hermite in alpha (:func:`_grid_alpha`); held outside the grid in both."""
    A = cl_coef.shape[0]
    lo, d = pchip_locate(mach, knots)
    x = (alpha - alpha0) / dalpha
    if x < 0.0:
        x = 0.0
    elif x > A - 1.0:
        x = A - 1.0
    i = int(x)
    if i > A - 2:
        i = A - 2
    w = x - i
    return _grid_alpha(cl_coef, lo, d, i, w), _grid_alpha(cd_coef, lo, d, i, w)


@njit(cache=True)
def grid_eval_array(mach, alpha, knots, alpha0, dalpha, cl_coef, cd_coef):
    """:func:`grid_eval` at every (mach[i], alpha[i]); returns (CL, CD) arrays."""
    n = mach.shape[0]
    cl, cd = np.empty(n), np.empty(n)
    for i in range(n):
        cl[i], cd[i] = grid_eval(mach[i], alpha[i], knots, alpha0, dalpha, cl_coef, cd_coef)
    return cl, cd


@njit(cache=True)
def atm_lookup(h, h0, dh, lnrho, a):
    """(rho kg/m^3, a m/s, d ln rho / dh 1/m) at altitude h (m) from the uniform table by cubic
    Hermite interpolation with central-difference slopes (Catmull-Rom): C1, so the step control
    sees no kinks at the nodes, and exact for ln rho linear in h (the exponential atmosphere).
    Linear extrapolation outside."""
    n = lnrho.shape[0]
    x = (h - h0) / dh
    if x <= 1.0 or x >= n - 2.0:
        i = 0 if x <= 1.0 else n - 2
        w = x - i
        slope = lnrho[i + 1] - lnrho[i]
        return np.exp(lnrho[i] + w * slope), a[i] + w * (a[i + 1] - a[i]), slope / dh
    i = int(x)
    w = x - i
    w2 = w * w
    w3 = w2 * w
    h00 = 2 * w3 - 3 * w2 + 1
    h10 = w3 - 2 * w2 + w
    h01 = -2 * w3 + 3 * w2
    h11 = w3 - w2
    m0 = 0.5 * (lnrho[i + 1] - lnrho[i - 1])
    m1 = 0.5 * (lnrho[i + 2] - lnrho[i])
    lr = h00 * lnrho[i] + h10 * m0 + h01 * lnrho[i + 1] + h11 * m1
    dlr = ((6 * w2 - 6 * w) * lnrho[i] + (3 * w2 - 4 * w + 1) * m0 + (-6 * w2 + 6 * w) * lnrho[i + 1]
           + (3 * w2 - 2 * w) * m1) / dh
    am0 = 0.5 * (a[i + 1] - a[i - 1])
    am1 = 0.5 * (a[i + 2] - a[i])
    aa = h00 * a[i] + h10 * am0 + h01 * a[i + 1] + h11 * am1
    return np.exp(lr), aa, dlr


@njit(cache=True)
def atm_lookup_d(h, h0, dh, lnrho, a):
    """As :func:`atm_lookup`, plus d a / dh (1/s, the derivative of the same interpolant)."""
    n = lnrho.shape[0]
    x = (h - h0) / dh
    if x <= 1.0 or x >= n - 2.0:
        i = 0 if x <= 1.0 else n - 2
        w = x - i
        slope = lnrho[i + 1] - lnrho[i]
        return np.exp(lnrho[i] + w * slope), a[i] + w * (a[i + 1] - a[i]), slope / dh, (a[i + 1] - a[i]) / dh
    i = int(x)
    w = x - i
    w2 = w * w
    w3 = w2 * w
    h00 = 2 * w3 - 3 * w2 + 1
    h10 = w3 - 2 * w2 + w
    h01 = -2 * w3 + 3 * w2
    h11 = w3 - w2
    d00 = 6 * w2 - 6 * w
    d10 = 3 * w2 - 4 * w + 1
    d01 = -6 * w2 + 6 * w
    d11 = 3 * w2 - 2 * w
    m0 = 0.5 * (lnrho[i + 1] - lnrho[i - 1])
    m1 = 0.5 * (lnrho[i + 2] - lnrho[i])
    lr = h00 * lnrho[i] + h10 * m0 + h01 * lnrho[i + 1] + h11 * m1
    dlr = (d00 * lnrho[i] + d10 * m0 + d01 * lnrho[i + 1] + d11 * m1) / dh
    am0 = 0.5 * (a[i + 1] - a[i - 1])
    am1 = 0.5 * (a[i + 2] - a[i])
    aa = h00 * a[i] + h10 * am0 + h01 * a[i + 1] + h11 * am1
    da = (d00 * a[i] + d10 * am0 + d01 * a[i + 1] + d11 * am1) / dh
    return np.exp(lr), aa, dlr, da


@njit(cache=True)
def pchip_eval(x, knots, coef):
    """Piecewise cubic on ``knots`` with coefficients coef[4, n-1] (highest power first); held outside."""
    lo, d = pchip_locate(x, knots)
    if lo < 0:
        return coef[3, 0]
    return ((coef[0, lo] * d + coef[1, lo]) * d + coef[2, lo]) * d + coef[3, lo]


@njit(cache=True)
def pchip_eval_d(x, knots, coef):
    """(value, d value / dx) of the piecewise cubic of :func:`pchip_eval`: held constant, slope 0,
    outside the knots on both sides (the value :func:`pchip_eval` gives there)."""
    lo, d = pchip_locate(x, knots)
    if lo < 0:
        return coef[3, 0], 0.0
    val = ((coef[0, lo] * d + coef[1, lo]) * d + coef[2, lo]) * d + coef[3, lo]
    if x >= knots[knots.shape[0] - 1]:
        return val, 0.0
    der = (3.0 * coef[0, lo] * d + 2.0 * coef[1, lo]) * d + coef[2, lo]
    return val, der


@njit(cache=True)
def pchip_eval_array(x, knots, coef):
    """:func:`pchip_eval` at every element of the 1-D array ``x``."""
    out = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        out[i] = pchip_eval(x[i], knots, coef)
    return out


def pchip_coefficients(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Fritsch-Carlson monotone cubic (PCHIP) coefficients ``(4, n-1)``, highest power first.

    Same construction as scipy.interpolate.PchipInterpolator (weighted harmonic-mean slopes,
    shape-preserving one-sided end slopes); tests compare the two.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    hk = np.diff(x)
    mk = np.diff(y) / hk
    n = x.size
    d = np.zeros(n)
    if n == 2:
        d[:] = mk[0]
    else:
        w1 = 2 * hk[1:] + hk[:-1]
        w2 = hk[1:] + 2 * hk[:-1]
        same = (np.sign(mk[1:]) * np.sign(mk[:-1])) > 0
        with np.errstate(divide="ignore", invalid="ignore"):
            hm = (w1 + w2) / (w1 / mk[:-1] + w2 / mk[1:])
        d[1:-1] = np.where(same, hm, 0.0)
        d[0] = _edge(hk[0], hk[1], mk[0], mk[1])
        d[-1] = _edge(hk[-1], hk[-2], mk[-1], mk[-2])
    c = np.empty((4, n - 1))
    c[3] = y[:-1]
    c[2] = d[:-1]
    c[1] = (3 * mk - 2 * d[:-1] - d[1:]) / hk
    c[0] = (d[:-1] + d[1:] - 2 * mk) / hk**2
    return c


def _edge(h0: float, h1: float, m0: float, m1: float) -> float:
    d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if np.sign(d) != np.sign(m0):
        return 0.0
    if np.sign(m0) != np.sign(m1) and abs(d) > 3 * abs(m0):
        return 3 * m0
    return d

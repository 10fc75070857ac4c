"""Compiled integrators shared by the trajectory models: Dormand-Prince 5(4) with event location and
the L-stable Rosenbrock method RODAS, for any state dimension and any right-hand side.

A model registers numba-compiled functions (``@njit``) for the class of its parameter record
(:func:`register_model`); the integrators call them through the interface names :func:`model_rhs`,
:func:`model_jacobian` and :func:`model_event_value`, resolved at compile time on the record's type
(numba ``overload``): one specialisation of the integrators per model, a direct (inlinable) call in
the hot loop, and no function value in the compiled code, so the model's entry point caches:

- ``rhs(t, y, out, params)``: writes dy/dt into ``out`` (the return value, if any, is ignored);
- ``jacobian(t, y, J, params)``: writes d rhs / d y (n x n) into ``J`` (RODAS only);
- ``event_value(j, t, y, params)``: the value of event function ``j``; an event fires where it
  crosses zero in the direction ``events.direction[j]``.

``params`` is a ``typing.NamedTuple`` of arrays and floats (nested records allowed) that the model's
functions read; the integrators pass it through untouched. Arrays inside it may be changed between
segments (e.g. a parachute's deployment time), which is how an event acts on the dynamics.

The functions that depend on the model are compiled without numba's file cache (a cache keyed on
this file would keep a model's old equations after the model changed); the model caches its own
compiled entry point instead (see :mod:`.dynamics_planar`). They allocate nothing (scratch arrays
come in a :class:`Workspace`) and are compiled without reference counting (numba's ``_nrt=False``):
every access to an array inside a record would otherwise cost an atomic incref / decref pair,
which made the flight ~2-4x slower than the same arithmetic with the arrays as plain arguments.
The model's functions are compiled the same way (``@njit(_nrt=False)``).

Both integrators advance one *segment*: from (t, y) until an event fires, ``t_stop`` is reached, or
a limit (time, step budget, output buffer, step underflow, non-finite state) stops them. The caller
acts on the event and calls again; the step size carries over. Every accepted step and the event
point are appended to the output buffers.

Error control (both methods): weighted RMS norm sqrt(mean((err_i / (atol_i + rtol max(|y_i|,
|y1_i|)))^2)) <= 1; step factor 0.9 norm^(-1/(q+1)) bounded to [0.2, 10] (Dormand-Prince, q = 4)
or [0.2, 5] (RODAS, q = 3). Events are located by bisection on the cubic Hermite interpolant of the
accepted step, then reached by an exact step of the located length; an event that is a level
crossing of one state component (``events.newton_component[j] >= 0``) is refined by Newton steps on
that component until |g| < ``events.newton_tol``.
"""
from __future__ import annotations

from typing import Any, Callable, NamedTuple

import numpy as np
from numba import njit
from numba.extending import overload

from rvw_framework.jit import prepare as _prepare_numba

_prepare_numba()  # before any kernel compiles: rvw_framework/jit.py says why


# Dormand & Prince (1980), "A family of embedded Runge-Kutta formulae", J. Comput. Appl. Math. 6(1):
# the RK5(4)7M tableau (FSAL: the last stage is f at the new point)
C2, C3, C4, C5 = 1 / 5, 3 / 10, 4 / 5, 8 / 9
A21 = 1 / 5
A31, A32 = 3 / 40, 9 / 40
A41, A42, A43 = 44 / 45, -56 / 15, 32 / 9
A51, A52, A53, A54 = 19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729
A61, A62, A63, A64, A65 = 9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656
B1, B3, B4, B5, B6 = 35 / 384, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84
E1, E3, E4, E5, E6, E7 = (
    35 / 384 - 5179 / 57600,
    500 / 1113 - 7571 / 16695,
    125 / 192 - 393 / 640,
    -2187 / 6784 + 92097 / 339200,
    11 / 84 - 187 / 2100,
    -1 / 40,
)

# Hairer & Wanner, Solving ODEs II (2nd ed., 1996), section IV.7, code RODAS: the stiffly
# accurate, L-stable Rosenbrock pair of orders 4 (advancing) and 3, in the form
# (I / (h gamma) - J) K_i = F(y + sum_j a_ij K_j) + sum_j c_ij K_j / h, y1 = y + sum_j m_j K_j,
# error = K_6 (rows 5 and 6 of a: y + ... = the order-3 solution, y1 = that + K_6).
RD_GAMMA = 0.25
RD_A = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [1.544, 0.0, 0.0, 0.0, 0.0],
    [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0],
    [3.314825187068521, 2.896124015972201, 0.9986419139977817, 0.0, 0.0],
    [1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895, 0.0],
    [1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895, 1.0],
])
RD_C = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [-5.6688, 0.0, 0.0, 0.0, 0.0],
    [-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0],
    [-0.1073529058151375, -9.594562251023355, -20.47028614809616, 0.0, 0.0],
    [7.496443313967647, -10.24680431464352, -33.99990352819905, 11.7089089320616, 0.0],
    [8.083246795921522, -7.981132988064893, -31.52159432874371, 16.31930543123136, -6.058818238834054],
])

# How a segment ended (the ``outcome`` returned by dopri5_segment / rodas_segment)
EVENT, T_STOP, TIME_LIMIT, NON_FINITE, MAX_STEPS, STEP_UNDERFLOW, BUFFER_FULL = 0, 1, 2, 3, 4, 5, 6


class StepControl(NamedTuple):
    """Tolerances and limits of a segment (SI: seconds; ``atol`` in the units of each state)."""

    rtol: float
    atol: np.ndarray  # (n,)
    max_step_s: float
    t_max_s: float  # the integration stops with TIME_LIMIT here


class EventSet(NamedTuple):
    """The event functions a segment watches (index j of the model's ``event_value(j, t, y, params)``)."""

    direction: np.ndarray  # (n_ev,) int64: -1 fires on g falling through 0 (g0 > 0 >= g1), +1 on rising
    active: np.ndarray  # (n_ev,) bool: only active events are looked at
    newton_component: np.ndarray  # (n_ev,) int64: g_j = y[c] - level is refined by Newton on y[c]; -1: none
    newton_tol: float  # |g| at which the Newton refinement stops (units of g)


class Workspace(NamedTuple):
    """Scratch arrays of a segment, allocated once per flight (n = state dimension)."""

    K: np.ndarray  # (6, n) stages
    ynew: np.ndarray
    fnew: np.ndarray
    err: np.ndarray
    ytry: np.ndarray
    ftry: np.ndarray
    yh: np.ndarray
    tmp: np.ndarray
    J: np.ndarray  # (n, n)
    W: np.ndarray  # (n, n)
    piv: np.ndarray  # (n,) int64


def make_workspace(n: int) -> Workspace:
    """Scratch arrays for a state of dimension ``n``."""
    v = lambda: np.empty(n)  # noqa: E731
    return Workspace(np.empty((6, n)), v(), v(), v(), v(), v(), v(), v(), np.empty((n, n)), np.empty((n, n)),
                     np.empty(n, dtype=np.int64))


# -- the model interface ------------------------------------------------------------------------
_MODELS: dict[type, dict[str, Any]] = {}


def register_model(params_class: type, rhs: Callable, event_value: Callable, jacobian: Callable | None = None) -> None:
    """Make the integrators call these ``@njit`` functions for a ``params`` record of ``params_class``
    (signatures in the module docstring; ``jacobian`` is needed by RODAS only)."""
    _MODELS[params_class] = {"rhs": rhs, "event_value": event_value, "jacobian": jacobian}


def _model_function(params, role: str):
    fn = _MODELS.get(getattr(params, "instance_class", None), {}).get(role)
    if fn is None:
        raise TypeError(f"no {role} registered for a params record of type {params}; see register_model")
    return fn


def model_rhs(t, y, out, params):
    """dy/dt of the model registered for ``params`` into ``out`` (compiled code only)."""
    raise NotImplementedError("called from compiled code only")


def model_jacobian(t, y, J, params):
    """d f / d y of the model registered for ``params`` into ``J`` (compiled code only)."""
    raise NotImplementedError("called from compiled code only")


def model_event_value(j, t, y, params):
    """Event function ``j`` of the model registered for ``params`` (compiled code only)."""
    raise NotImplementedError("called from compiled code only")


@overload(model_rhs, jit_options={"_nrt": False})
def _ol_rhs(t, y, out, params):
    fn = _model_function(params, "rhs")

    def impl(t, y, out, params):
        return fn(t, y, out, params)
    return impl


@overload(model_jacobian, jit_options={"_nrt": False})
def _ol_jacobian(t, y, J, params):
    fn = _model_function(params, "jacobian")

    def impl(t, y, J, params):
        return fn(t, y, J, params)
    return impl


@overload(model_event_value, jit_options={"_nrt": False})
def _ol_event_value(j, t, y, params):
    fn = _model_function(params, "event_value")

    def impl(j, t, y, params):
        return fn(j, t, y, params)
    return impl


@njit(_nrt=False)  # model-dependent: not file-cached (see the module docstring)
def dopri5_step(params, t, y, f0, hs, ynew, fnew, err, K, tmp):
    """One Dormand-Prince 5(4) step of size ``hs`` (s) from (t, y), f0 = f(t, y): fills ynew,
    fnew = f(t + hs, ynew) and the local error estimate err (5th minus 4th order)."""
    n = y.shape[0]
    for i in range(n):
        tmp[i] = y[i] + hs * A21 * f0[i]
    model_rhs(t + C2 * hs, tmp, K[1], params)
    for i in range(n):
        tmp[i] = y[i] + hs * (A31 * f0[i] + A32 * K[1, i])
    model_rhs(t + C3 * hs, tmp, K[2], params)
    for i in range(n):
        tmp[i] = y[i] + hs * (A41 * f0[i] + A42 * K[1, i] + A43 * K[2, i])
    model_rhs(t + C4 * hs, tmp, K[3], params)
    for i in range(n):
        tmp[i] = y[i] + hs * (A51 * f0[i] + A52 * K[1, i] + A53 * K[2, i] + A54 * K[3, i])
    model_rhs(t + C5 * hs, tmp, K[4], params)
    for i in range(n):
        tmp[i] = y[i] + hs * (A61 * f0[i] + A62 * K[1, i] + A63 * K[2, i] + A64 * K[3, i] + A65 * K[4, i])
    model_rhs(t + hs, tmp, K[5], params)
    for i in range(n):
        ynew[i] = y[i] + hs * (B1 * f0[i] + B3 * K[2, i] + B4 * K[3, i] + B5 * K[4, i] + B6 * K[5, i])
    model_rhs(t + hs, ynew, fnew, params)
    for i in range(n):
        err[i] = hs * (E1 * f0[i] + E3 * K[2, i] + E4 * K[3, i] + E5 * K[4, i] + E6 * K[5, i] + E7 * fnew[i])


@njit(cache=True)
def lu_factor(A, piv):
    """In-place LU with partial pivoting of a square matrix (whole rows swapped); False if singular."""
    n = A.shape[0]
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                p = i
        piv[k] = p
        if big == 0.0 or not np.isfinite(big):
            return False
        if p != k:
            for j in range(n):
                A[k, j], A[p, j] = A[p, j], A[k, j]
        for i in range(k + 1, n):
            A[i, k] /= A[k, k]
            for j in range(k + 1, n):
                A[i, j] -= A[i, k] * A[k, j]
    return True


@njit(cache=True)
def lu_solve(A, piv, b):
    """Solve A x = b in place (b becomes x) with the factors of :func:`lu_factor`."""
    n = A.shape[0]
    for k in range(n):  # whole rows were swapped in lu_factor: permute first, then forward-substitute
        p = piv[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for k in range(n):
        for i in range(k + 1, n):
            b[i] -= A[i, k] * b[k]
    for k in range(n - 1, -1, -1):
        for j in range(k + 1, n):
            b[k] -= A[k, j] * b[j]
        b[k] /= A[k, k]


@njit(_nrt=False)  # model-dependent: not file-cached
def rodas_step(params, t, y, f0, J, hs, ynew, fnew, err, W, piv, Ks, tmp):
    """One RODAS step (order 4, error estimate of order 3) of size ``hs`` (s) in autonomous form:
    every stage evaluates f at t + hs and df/dt is taken as 0, so use it where f does not depend on t.
    J = d f / d y at (t, y); Ks: (6, n) stage storage. Fills ynew, fnew = f(t + hs, ynew), err.
    Returns False if the iteration matrix I / (hs gamma) - J is singular."""
    n = y.shape[0]
    ig = 1.0 / (hs * RD_GAMMA)
    for i in range(n):
        for j in range(n):
            W[i, j] = -J[i, j]
        W[i, i] += ig
    if not lu_factor(W, piv):
        return False
    for st in range(6):
        if st == 0:
            for i in range(n):
                Ks[0, i] = f0[i]
        else:
            for i in range(n):
                acc = y[i]
                for j in range(st):
                    acc += RD_A[st, j] * Ks[j, i]
                tmp[i] = acc
            model_rhs(t + hs, tmp, fnew, params)
            for i in range(n):
                acc = fnew[i]
                for j in range(st):
                    acc += RD_C[st, j] / hs * Ks[j, i]
                Ks[st, i] = acc
        for i in range(n):
            tmp[i] = Ks[st, i]
        lu_solve(W, piv, tmp)
        for i in range(n):
            Ks[st, i] = tmp[i]
    for i in range(n):
        acc = y[i] + Ks[5, i]
        for j in range(5):
            acc += RD_A[5, j] * Ks[j, i]
        ynew[i] = acc
        err[i] = Ks[5, i]
    model_rhs(t + hs, ynew, fnew, params)
    return True


@njit(cache=True)
def hermite(y0, f0, y1, f1, hs, th, out):
    """Cubic Hermite interpolant of a step of size hs (s) at fraction th in [0, 1] into ``out``."""
    h00 = 2 * th**3 - 3 * th**2 + 1
    h10 = th**3 - 2 * th**2 + th
    h01 = -2 * th**3 + 3 * th**2
    h11 = th**3 - th**2
    for i in range(y0.shape[0]):
        out[i] = h00 * y0[i] + h10 * hs * f0[i] + h01 * y1[i] + h11 * hs * f1[i]


@njit(cache=True)
def error_norm(err, y, ynew, atol, rtol):
    """(weighted RMS of the local error estimate, whether the new state is finite)."""
    n = y.shape[0]
    en = 0.0
    finite = True
    for i in range(n):
        sc = atol[i] + rtol * max(abs(y[i]), abs(ynew[i]))
        en += (err[i] / sc) ** 2
        if not np.isfinite(ynew[i]):
            finite = False
    return np.sqrt(en / n), finite


@njit(_nrt=False)  # model-dependent: not file-cached
def locate_event(params, events, t, y, f0, ynew, fnew, hs, yh):
    """(theta, j) of the earliest active event crossed in the accepted step (t, t + hs], located by
    bisection (to 1e-13 of the step) on the cubic Hermite interpolant; j = -1 if none. Ties go to
    the lower index."""
    best_th = 2.0
    best = -1
    for j in range(events.active.shape[0]):
        if not events.active[j]:
            continue
        g0v = model_event_value(j, t, y, params)
        g1v = model_event_value(j, t + hs, ynew, params)
        if events.direction[j] > 0:
            crossed = g0v < 0.0 and g1v >= 0.0
        else:
            crossed = g0v > 0.0 and g1v <= 0.0
        if not crossed:
            continue
        lo, hi = 0.0, 1.0
        glo = g0v
        for _it in range(60):
            mid = 0.5 * (lo + hi)
            hermite(y, f0, ynew, fnew, hs, mid, yh)
            gm = model_event_value(j, t + mid * hs, yh, params)
            if (gm > 0.0) == (glo > 0.0):
                lo = mid
                glo = gm
            else:
                hi = mid
            if hi - lo < 1e-13:
                break
        if hi < best_th:
            best_th = hi
            best = j
    return best_th, best


@njit(cache=True)
def _copy(dst, src):
    # an element loop: a slice assignment may allocate (overlap check), which needs reference counting
    for i in range(src.shape[0]):
        dst[i] = src[i]


@njit(cache=True)
def _append(T_out, Y_out, n_out, t, y):
    T_out[n_out] = t
    for i in range(y.shape[0]):
        Y_out[n_out, i] = y[i]
    return n_out + 1


@njit(_nrt=False)  # model-dependent: not file-cached
def dopri5_segment(params, events, ctl, ws, t, y, f0, hs, t_stop, budget, T_out, Y_out, n_out):
    """Dormand-Prince 5(4) from (t, y), f0 = f(t, y) (both updated in place), first step ``hs`` (s),
    until an active event fires, ``t_stop`` (s; inf: none) is reached exactly, or a limit.

    Returns (t, hs, hs_free, n_out, n_iter, outcome, j): the step size to continue with, the step
    that was proposed before the last cut to t_stop, the rows written to T_out / Y_out so far, the
    loop iterations used of ``budget`` (accepted, rejected and event steps), the outcome (EVENT,
    T_STOP, TIME_LIMIT, NON_FINITE, MAX_STEPS, STEP_UNDERFLOW, BUFFER_FULL) and the event fired (-1).
    On EVENT, (t, y) is the event point and f0 = f there, as the dynamics stood before the event.
    """
    K, ynew, fnew, err, ytry, ftry, yh, tmp = ws.K, ws.ynew, ws.fnew, ws.err, ws.ytry, ws.ftry, ws.yh, ws.tmp
    rtol, atol, max_step, t_max = ctl.rtol, ctl.atol, ctl.max_step_s, ctl.t_max_s
    cap = T_out.shape[0] - 2
    hs_free = hs
    n_iter = 0
    for _ in range(budget):
        n_iter += 1
        if t >= t_max:
            return t, hs, hs_free, n_out, n_iter, TIME_LIMIT, -1
        if t + hs > t_max:
            hs = t_max - t
        clipped = False
        if t + hs > t_stop:  # never true for t_stop = inf
            hs_free = hs
            hs = t_stop - t
            clipped = True
        dopri5_step(params, t, y, f0, hs, ynew, fnew, err, K, tmp)
        en, finite = error_norm(err, y, ynew, atol, rtol)
        if not finite or not np.isfinite(en):
            if hs < 1e-9:
                return t, hs, hs_free, n_out, n_iter, NON_FINITE, -1
            hs *= 0.25
            continue
        if en > 1.0:
            hs *= max(0.2, 0.9 * en ** -0.2)
            if hs < 1e-10:
                return t, hs, hs_free, n_out, n_iter, STEP_UNDERFLOW, -1
            continue
        # accepted: the earliest event crossing in (t, t + hs]
        th, j = locate_event(params, events, t, y, f0, ynew, fnew, hs, yh)
        if j >= 0:
            hev = th * hs
            dopri5_step(params, t, y, f0, hev, ytry, ftry, err, K, tmp)
            c = events.newton_component[j]
            if c >= 0:
                for _n in range(3):  # Newton on g(t) = y_c(t) - level, dg/dt = f_c
                    g = model_event_value(j, t + hev, ytry, params)
                    if ftry[c] == 0.0 or abs(g) < events.newton_tol:
                        break
                    hev = hev - g / ftry[c]
                    dopri5_step(params, t, y, f0, hev, ytry, ftry, err, K, tmp)
            t = t + hev
            _copy(y, ytry)
            _copy(f0, ftry)
            n_out = _append(T_out, Y_out, n_out, t, y)
            return t, hs, hs_free, n_out, n_iter, EVENT, j
        t = t_stop if clipped else t + hs
        _copy(y, ynew)
        _copy(f0, fnew)
        n_out = _append(T_out, Y_out, n_out, t, y)
        if n_out >= cap:
            return t, hs, hs_free, n_out, n_iter, BUFFER_FULL, -1
        if clipped:
            return t, hs, hs_free, n_out, n_iter, T_STOP, -1
        fac = 10.0 if en == 0.0 else min(10.0, max(0.2, 0.9 * en ** -0.2))
        hs = min(hs * fac, max_step)
    return t, hs, hs_free, n_out, n_iter, MAX_STEPS, -1


@njit(_nrt=False)  # model-dependent: not file-cached
def rodas_segment(params, events, ctl, ws, t, y, f0, hs, t_stop, budget,
                  T_out, Y_out, n_out):
    """RODAS (L-stable, order 4(3), autonomous form: see :func:`rodas_step`) from (t, y), f0 =
    f(t, y) (updated in place), first step ``hs`` (s), until an active event fires, ``t_stop`` (s;
    inf: none) is reached exactly, or a limit. The Jacobian is evaluated once per accepted step and
    kept over rejections. Same returns, error norm, events and Newton refinement as
    :func:`dopri5_segment`; step factor exponent -1/4 (error estimate O(h^4)), growth at most 5.
    """
    J, W, piv = ws.J, ws.W, ws.piv
    Ks, ynew, fnew, err, ytry, ftry, yh, tmp = ws.K, ws.ynew, ws.fnew, ws.err, ws.ytry, ws.ftry, ws.yh, ws.tmp
    rtol, atol, max_step, t_max = ctl.rtol, ctl.atol, ctl.max_step_s, ctl.t_max_s
    cap = T_out.shape[0] - 2
    hs_free = hs
    n_iter = 0
    jac_fresh = False
    expo = -0.25  # 1 / (order of the error estimate + 1)
    for _ in range(max(budget, 0)):
        n_iter += 1
        if t >= t_max:
            return t, hs, hs_free, n_out, n_iter, TIME_LIMIT, -1
        if t + hs > t_max:
            hs = t_max - t
        clipped = False
        if t + hs > t_stop:  # never true for t_stop = inf
            hs_free = hs
            hs = t_stop - t
            clipped = True
        if not jac_fresh:
            model_jacobian(t, y, J, params)
            jac_fresh = True
        ok = rodas_step(params, t, y, f0, J, hs, ynew, fnew, err, W, piv, Ks, tmp)
        en, finite = error_norm(err, y, ynew, atol, rtol)
        finite = finite and ok
        if not finite or not np.isfinite(en):
            if hs < 1e-9:
                return t, hs, hs_free, n_out, n_iter, NON_FINITE, -1
            hs *= 0.25
            continue
        if en > 1.0:
            hs *= max(0.2, 0.9 * en ** expo)
            if hs < 1e-10:
                return t, hs, hs_free, n_out, n_iter, STEP_UNDERFLOW, -1
            continue
        th, j = locate_event(params, events, t, y, f0, ynew, fnew, hs, yh)
        if j >= 0:
            hev = th * hs
            rodas_step(params, t, y, f0, J, hev, ytry, ftry, err, W, piv, Ks, tmp)
            c = events.newton_component[j]
            if c >= 0:
                for _n in range(3):  # Newton on g(t) = y_c(t) - level, dg/dt = f_c
                    g = model_event_value(j, t + hev, ytry, params)
                    if ftry[c] == 0.0 or abs(g) < events.newton_tol:
                        break
                    hev = hev - g / ftry[c]
                    rodas_step(params, t, y, f0, J, hev, ytry, ftry, err, W, piv, Ks, tmp)
            t = t + hev
            _copy(y, ytry)
            _copy(f0, ftry)
            n_out = _append(T_out, Y_out, n_out, t, y)
            return t, hs, hs_free, n_out, n_iter, EVENT, j
        t = t_stop if clipped else t + hs
        _copy(y, ynew)
        _copy(f0, fnew)
        jac_fresh = False
        n_out = _append(T_out, Y_out, n_out, t, y)
        if n_out >= cap:
            return t, hs, hs_free, n_out, n_iter, BUFFER_FULL, -1
        if clipped:
            return t, hs, hs_free, n_out, n_iter, T_STOP, -1
        fac = 5.0 if en == 0.0 else min(5.0, max(0.2, 0.9 * en ** expo))
        hs = min(hs * fac, max_step)
    return t, hs, hs_free, n_out, n_iter, MAX_STEPS, -1

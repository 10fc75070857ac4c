"""Compiled kernel of the planar 3-DOF glide: Dormand-Prince 5(4) with event location (numba), and
optionally the Rosenbrock ode23s (Shampine & Reichelt 1997) for the stiff descent under the open canopies.

State y = [V (m/s), gamma (rad), h (m), downrange s (m)]; the paper's eq. (1) over a spherical,
non-rotating Earth with inverse-square gravity, plus ds/dt = V cos(gamma) R / (R + h).

The atmosphere arrives as a uniform altitude table (ln rho and speed of sound, C1 cubic Hermite
interpolation, exact for an exponential atmosphere); the aero coefficients as piecewise-cubic
(PCHIP) coefficients in Mach; parachutes as arrays. Events are located on the cubic Hermite
interpolant of the accepted step, then reached by an exact Dormand-Prince step of the located
length (touchdown is refined by Newton steps on h so that h = 0 to ~1e-9 m).

Under a fully open main canopy the drag relaxes V and gamma with time constants ~V/(2 g) ~ 1 s
while the solution changes on the ~900 s of the atmosphere's scale height over the sink rate:
an explicit method is stability-limited to ~1 s steps there. The L-stable linearly implicit
ode23s (analytic 4 x 4 Jacobian) takes accuracy-limited steps instead (``stiff_descent``).
"""
from __future__ import annotations

import numpy as np
from numba import njit

# Dormand & Prince (1980) RK5(4)7M tableau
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

# status codes
OK, SKIP_OUT, TIME_LIMIT, NON_FINITE, MAX_STEPS, STEP_UNDERFLOW = 0, 1, 2, 3, 4, 5
# stiff_descent methods of integrate (0: Dormand-Prince to touchdown)
STIFF_OFF, STIFF_ODE23S, STIFF_RODAS = 0, 1, 2
# event kinds recorded
EV_TOUCHDOWN, EV_SKIP, EV_MACH, EV_CHUTE = 0, 1, 2, 3


@njit(cache=True)
def atm_lookup(h, h0, dh, lnrho, a):
    """(rho, a, d ln rho / dh) from the uniform table by cubic Hermite interpolation with
    central-difference slopes (Catmull-Rom): C1, so the step control sees no kinks at the nodes,
    and exact for ln rho linear in h (the exponential atmosphere). Linear extrapolation outside."""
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
def pchip_eval(x, knots, coef):
    """Piecewise cubic on ``knots`` with coefficients coef[4, n-1] (highest power first); held outside."""
    n = knots.shape[0]
    if n == 1:
        return coef[3, 0]
    if x <= knots[0]:
        return coef[3, 0]
    if x >= knots[n - 1]:
        d = knots[n - 1] - knots[n - 2]
        return ((coef[0, n - 2] * d + coef[1, n - 2]) * d + coef[2, n - 2]) * d + coef[3, n - 2]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if knots[mid] <= x:
            lo = mid
        else:
            hi = mid
    d = x - knots[lo]
    return ((coef[0, lo] * d + coef[1, lo]) * d + coef[2, lo]) * d + coef[3, lo]


@njit(cache=True)
def chute_fraction(tau, fill, reef_frac, reef_time):
    """Open fraction of a canopy's (CD S) at time ``tau`` after deployment.

    Area grows as the square of time over ``fill`` s (canopy diameter growing at constant rate) to
    ``reef_frac``; held for ``reef_time`` s; then grows again over ``fill`` s to fully open.
    """
    if tau <= 0.0:
        return 0.0
    if tau < fill:
        return reef_frac * (tau / fill) ** 2
    if reef_frac >= 1.0:
        return 1.0
    tau2 = tau - fill - reef_time
    if tau2 <= 0.0:
        return reef_frac
    if tau2 < fill:
        return reef_frac + (1.0 - reef_frac) * (tau2 / fill) ** 2
    return 1.0


@njit(cache=True)
def chute_cds(t, cds, fill, reef_frac, reef_time, t_dep, t_cut):
    total = 0.0
    for k in range(cds.shape[0]):
        if t > t_dep[k] and t < t_cut[k]:
            total += cds[k] * chute_fraction(t - t_dep[k], fill[k], reef_frac[k], reef_time[k])
    return total


@njit(cache=True)
def rhs(t, y, out, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut):
    """dy/dt; P = [mass, S_ref, R_earth, g0]. Returns the Mach number."""
    V, gam, h = y[0], y[1], y[2]
    m, S, R, g0 = P[0], P[1], P[2], P[3]
    r = R + h
    g = g0 * (R / r) ** 2
    rho, a, _ = atm_lookup(h, h0, dh, lnrho, atab)
    M = V / a
    CL = pchip_eval(M, mk, clc)
    CD = pchip_eval(M, mk, cdc)
    q = 0.5 * rho * V * V
    D = q * (S * CD + chute_cds(t, cds, fill, rf, rt, t_dep, t_cut))
    L = q * S * CL
    sg, cg = np.sin(gam), np.cos(gam)
    out[0] = -D / m - g * sg
    out[1] = (L / m - g * cg + V * V / r * cg) / V
    out[2] = V * sg
    out[3] = V * cg * R / r
    return M


@njit(cache=True)
def _mach(y, h0, dh, lnrho, atab):
    _, a, _ = atm_lookup(y[2], h0, dh, lnrho, atab)
    return y[0] / a


@njit(cache=True)
def _dp_step(t, y, f0, hs, ynew, fnew, err, K, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut):
    """One Dormand-Prince step of size hs from (t, y) with f0 = f(t, y); fills ynew, fnew, err."""
    tmp = np.empty(4)
    for i in range(4):
        tmp[i] = y[i] + hs * A21 * f0[i]
    rhs(t + C2 * hs, tmp, K[1], P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    for i in range(4):
        tmp[i] = y[i] + hs * (A31 * f0[i] + A32 * K[1, i])
    rhs(t + C3 * hs, tmp, K[2], P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    for i in range(4):
        tmp[i] = y[i] + hs * (A41 * f0[i] + A42 * K[1, i] + A43 * K[2, i])
    rhs(t + C4 * hs, tmp, K[3], P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    for i in range(4):
        tmp[i] = y[i] + hs * (A51 * f0[i] + A52 * K[1, i] + A53 * K[2, i] + A54 * K[3, i])
    rhs(t + C5 * hs, tmp, K[4], P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    for i in range(4):
        tmp[i] = y[i] + hs * (A61 * f0[i] + A62 * K[1, i] + A63 * K[2, i] + A64 * K[3, i] + A65 * K[4, i])
    rhs(t + hs, tmp, K[5], P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    for i in range(4):
        ynew[i] = y[i] + hs * (B1 * f0[i] + B3 * K[2, i] + B4 * K[3, i] + B5 * K[4, i] + B6 * K[5, i])
    rhs(t + hs, ynew, fnew, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    for i in range(4):
        err[i] = hs * (E1 * f0[i] + E3 * K[2, i] + E4 * K[3, i] + E5 * K[4, i] + E6 * K[5, i] + E7 * fnew[i])


@njit(cache=True)
def _hermite(y0, f0, y1, f1, hs, th, out):
    h00 = 2 * th**3 - 3 * th**2 + 1
    h10 = th**3 - 2 * th**2 + th
    h01 = -2 * th**3 + 3 * th**2
    h11 = th**3 - th**2
    for i in range(4):
        out[i] = h00 * y0[i] + h10 * hs * f0[i] + h01 * y1[i] + h11 * hs * f1[i]


@njit(cache=True)
def _event_value(kind, thr, y, h0, dh, lnrho, atab):
    if kind == EV_TOUCHDOWN:
        return y[2]
    if kind == EV_SKIP:
        return y[2] - thr
    return _mach(y, h0, dh, lnrho, atab) - thr


@njit(cache=True)
def _error_norm(err, y, ynew, atol, rtol):
    """(weighted RMS of the local error estimate, whether the new state is finite)."""
    en = 0.0
    finite = True
    for i in range(4):
        sc = atol[i] + rtol * max(abs(y[i]), abs(ynew[i]))
        en += (err[i] / sc) ** 2
        if not np.isfinite(ynew[i]):
            finite = False
    return np.sqrt(en / 4.0), finite


@njit(cache=True)
def _earliest_event(n_kinds, y, f0, ynew, fnew, hs, yh, h_entry, me_done, mach_events, next_chute, dep_mach,
                    h0, dh, lnrho, atab):
    """(theta, kind, index) of the earliest event crossed in the accepted step (t, t + hs], located
    by bisection on the cubic Hermite interpolant; kind -1 if none. Kinds 0..n_kinds-1 are looked
    at (touchdown, skip-out, the armed Mach events, the next chute's deployment Mach); index is
    the Mach event's, else the next chute's."""
    nc = dep_mach.shape[0]
    n_me = mach_events.shape[0]
    best_th = 2.0
    best_kind = -1
    best_idx = -1
    for kind in range(n_kinds):
        nsub = n_me if kind == EV_MACH else 1
        for j in range(nsub):
            thr = 0.0
            if kind == EV_SKIP:
                thr = h_entry
            elif kind == EV_MACH:
                if me_done[j]:
                    continue
                thr = mach_events[j]
            elif kind == EV_CHUTE:
                if next_chute >= nc:
                    continue
                thr = dep_mach[next_chute]
            g0v = _event_value(kind, thr, y, h0, dh, lnrho, atab)
            g1v = _event_value(kind, thr, ynew, h0, dh, lnrho, atab)
            if kind == EV_SKIP:
                crossed = g0v < 0.0 and g1v >= 0.0
            else:
                crossed = g0v > 0.0 and g1v <= 0.0
            if not crossed:
                continue
            lo, hi = 0.0, 1.0
            glo = g0v
            for _it in range(60):
                mid = 0.5 * (lo + hi)
                _hermite(y, f0, ynew, fnew, hs, mid, yh)
                gm = _event_value(kind, thr, yh, h0, dh, lnrho, atab)
                if (gm > 0.0) == (glo > 0.0):
                    lo = mid
                    glo = gm
                else:
                    hi = mid
                if hi - lo < 1e-13:
                    break
            if hi < best_th:
                best_th = hi
                best_kind = kind
                best_idx = j if kind == EV_MACH else next_chute
    return best_th, best_kind, best_idx


@njit(cache=True)
def integrate(y0, P, h_entry, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, dep_mach, release_prev,
              mach_events, rtol, atol, max_step, t_max, max_steps, T_out, Y_out, ev_kind, ev_index, ev_time,
              stiff_descent=STIFF_OFF):
    """Fly from y0 at t = 0 to touchdown. Returns (n_out, n_ev, status).

    Output: every accepted step and every event point into T_out / Y_out (rows); events into
    ev_kind / ev_index / ev_time. dep_mach: deployment Mach of each chute (deployed in order, on
    Mach falling through it); release_prev: cut chute k-1 when chute k deploys. mach_events:
    thresholds of Mach-falling events (e.g. [2.0]).

    stiff_descent (STIFF_OFF, STIFF_ODE23S or STIFF_RODAS): once the last parachute has deployed, the Dormand-Prince step is cut to end
    exactly when every attached canopy is fully open (:func:`full_open_time`); from there on the
    drag no longer depends on time and the stiff canopy descent is finished by a Rosenbrock
    method, ode23s or RODAS (:func:`_stiff_descent`). Everything before that instant is unchanged.
    """
    nc = cds.shape[0]
    t_dep = np.full(nc, np.inf)
    t_cut = np.full(nc, np.inf)
    n_me = mach_events.shape[0]
    me_done = np.zeros(n_me, dtype=np.bool_)
    next_chute = 0
    y = y0.copy()
    f0 = np.empty(4)
    K = np.empty((6, 4))
    ynew = np.empty(4)
    fnew = np.empty(4)
    err = np.empty(4)
    ytry = np.empty(4)
    ftry = np.empty(4)
    yh = np.empty(4)
    t = 0.0
    rhs(t, y, f0, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    n_out = 0
    n_ev = 0
    T_out[0] = t
    Y_out[0] = y
    n_out = 1
    hs = min(max_step, 1.0)
    status = MAX_STEPS
    t_sw = np.inf  # switch to the stiff integrator (set when the last chute deploys)
    switched = False
    hs_free = hs
    n_iter = 0
    # candidate events: touchdown, skip-out, each armed Mach event, the next chute
    for _ in range(max_steps):
        n_iter += 1
        if t >= t_max:
            status = TIME_LIMIT
            break
        if t + hs > t_max:
            hs = t_max - t
        clipped = False
        if t + hs > t_sw:  # t_sw is inf unless stiff_descent: then this path is the original one
            hs_free = hs
            hs = t_sw - t
            clipped = True
        _dp_step(t, y, f0, hs, ynew, fnew, err, K, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
        en, finite = _error_norm(err, y, ynew, atol, rtol)
        if not finite or not np.isfinite(en):
            if hs < 1e-9:
                status = NON_FINITE
                break
            hs *= 0.25
            continue
        if en > 1.0:
            hs *= max(0.2, 0.9 * en ** -0.2)
            if hs < 1e-10:
                status = STEP_UNDERFLOW
                break
            continue
        # accepted: look for the earliest event crossing in (t, t + hs]
        best_th, best_kind, best_idx = _earliest_event(4, y, f0, ynew, fnew, hs, yh, h_entry, me_done, mach_events,
                                                       next_chute, dep_mach, h0, dh, lnrho, atab)
        if best_kind >= 0:
            hev = best_th * hs
            _dp_step(t, y, f0, hev, ytry, ftry, err, K, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
            if best_kind == EV_TOUCHDOWN:
                for _n in range(3):  # Newton on h(t) = 0 with dh/dt = V sin(gamma)
                    if ftry[2] == 0.0 or abs(ytry[2]) < 1e-9:
                        break
                    hev = hev - ytry[2] / ftry[2]
                    _dp_step(t, y, f0, hev, ytry, ftry, err, K, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
            t = t + hev
            y[:] = ytry
            T_out[n_out] = t
            Y_out[n_out] = y
            n_out += 1
            ev_kind[n_ev] = best_kind
            ev_index[n_ev] = best_idx
            ev_time[n_ev] = t
            n_ev += 1
            if best_kind == EV_TOUCHDOWN:
                status = OK
                break
            if best_kind == EV_SKIP:
                status = SKIP_OUT
                break
            if best_kind == EV_MACH:
                me_done[best_idx] = True
            if best_kind == EV_CHUTE:
                t_dep[best_idx] = t
                if release_prev and best_idx > 0:
                    t_cut[best_idx - 1] = t
                next_chute += 1
                if stiff_descent != STIFF_OFF and next_chute == nc:
                    t_sw = full_open_time(fill, rf, rt, t_dep, t_cut)
            rhs(t, y, f0, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
            if n_out >= T_out.shape[0] - 2:
                break
            continue
        t = t_sw if clipped else t + hs
        y[:] = ynew
        f0[:] = fnew
        T_out[n_out] = t
        Y_out[n_out] = y
        n_out += 1
        if n_out >= T_out.shape[0] - 2:
            break
        if clipped:
            switched = True
            break
        fac = 10.0 if en == 0.0 else min(10.0, max(0.2, 0.9 * en ** -0.2))
        hs = min(hs * fac, max_step)
    if switched:
        n_out, n_ev, status = _stiff_descent(
            stiff_descent, t, y, f0, min(hs_free, max_step), P, h_entry, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt,
            t_dep, t_cut, mach_events, me_done, rtol, atol, max_step, t_max, max_steps - n_iter,
            T_out, Y_out, n_out, ev_kind, ev_index, ev_time, n_ev)
    return n_out, n_ev, status


@njit(cache=True)
def full_open_time(fill, rf, rt, t_dep, t_cut):
    """Earliest time after which every deployed, attached canopy is fully open (chute_fraction = 1):
    deploy + fill, or deploy + fill + reefed time + fill for a reefed canopy. A canopy cut away
    before it opens contributes nothing from its cut on."""
    ts = -np.inf
    for k in range(t_dep.shape[0]):
        if not np.isfinite(t_dep[k]):
            continue
        full = fill[k] if rf[k] >= 1.0 else 2.0 * fill[k] + rt[k]
        ts = max(ts, min(t_dep[k] + full, t_cut[k]))
    return ts


# -- stiff canopy descent: Rosenbrock ode23s -------------------------------------------------------
# Shampine & Reichelt, "The MATLAB ODE suite", SIAM J. Sci. Comput. 18(1), 1997, section 3: the
# L-stable modified Rosenbrock pair of orders 2 (advancing) and 3 (error estimate).
ROS_D = 1.0 / (2.0 + np.sqrt(2.0))
ROS_E32 = 6.0 + np.sqrt(2.0)


@njit(cache=True)
def atm_lookup_d(h, h0, dh, lnrho, a):
    """As :func:`atm_lookup`, plus d a / dh (the derivative of the same interpolant)."""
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
def pchip_eval_d(x, knots, coef):
    """(value, d value / dx) of the piecewise cubic of :func:`pchip_eval` (held constant below the knots)."""
    n = knots.shape[0]
    if n == 1 or x <= knots[0]:
        return coef[3, 0], 0.0
    if x >= knots[n - 1]:
        lo = n - 2
    else:
        lo, hi = 0, n - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if knots[mid] <= x:
                lo = mid
            else:
                hi = mid
    d = x - knots[lo]
    val = ((coef[0, lo] * d + coef[1, lo]) * d + coef[2, lo]) * d + coef[3, lo]
    der = (3.0 * coef[0, lo] * d + 2.0 * coef[1, lo]) * d + coef[2, lo]
    return val, der


@njit(cache=True)
def jacobian(t, y, J, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut):
    """Analytic d f / d y (4 x 4) of :func:`rhs` at fixed t (the chute area enters as a constant)."""
    V, gam, h = y[0], y[1], y[2]
    m, S, R, g0 = P[0], P[1], P[2], P[3]
    r = R + h
    g = g0 * (R / r) ** 2
    dg = -2.0 * g / r
    rho, a, dlr, da = atm_lookup_d(h, h0, dh, lnrho, atab)
    M = V / a
    CL, dCL = pchip_eval_d(M, mk, clc)
    CD, dCD = pchip_eval_d(M, mk, cdc)
    q = 0.5 * rho * V * V
    stot = S * CD + chute_cds(t, cds, fill, rf, rt, t_dep, t_cut)
    dM_dV = 1.0 / a
    dM_dh = -M / a * da
    D = q * stot
    L = q * S * CL
    dD_dV = rho * V * stot + q * S * dCD * dM_dV
    dD_dh = D * dlr + q * S * dCD * dM_dh
    dL_dV = rho * V * S * CL + q * S * dCL * dM_dV
    dL_dh = L * dlr + q * S * dCL * dM_dh
    sg, cg = np.sin(gam), np.cos(gam)
    J[0, 0] = -dD_dV / m
    J[0, 1] = -g * cg
    J[0, 2] = -dD_dh / m - dg * sg
    J[1, 0] = dL_dV / (m * V) - L / (m * V * V) + g * cg / (V * V) + cg / r
    J[1, 1] = g * sg / V - V * sg / r
    J[1, 2] = dL_dh / (m * V) - dg * cg / V - V * cg / (r * r)
    J[2, 0] = sg
    J[2, 1] = V * cg
    J[2, 2] = 0.0
    J[3, 0] = cg * R / r
    J[3, 1] = -V * sg * R / r
    J[3, 2] = -V * cg * R / (r * r)
    for i in range(4):
        J[i, 3] = 0.0


@njit(cache=True)
def _lu4(A, piv):
    """In-place LU with partial pivoting of a 4 x 4 matrix; returns False if singular."""
    for k in range(4):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, 4):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                p = i
        piv[k] = p
        if big == 0.0 or not np.isfinite(big):
            return False
        if p != k:
            for j in range(4):
                A[k, j], A[p, j] = A[p, j], A[k, j]
        for i in range(k + 1, 4):
            A[i, k] /= A[k, k]
            for j in range(k + 1, 4):
                A[i, j] -= A[i, k] * A[k, j]
    return True


@njit(cache=True)
def _lus4(A, piv, b):
    """Solve in place with the factors of :func:`_lu4`."""
    for k in range(4):  # whole rows were swapped in _lu4: permute first, then forward-substitute
        p = piv[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for k in range(4):
        for i in range(k + 1, 4):
            b[i] -= A[i, k] * b[k]
    for k in range(3, -1, -1):
        for j in range(k + 1, 4):
            b[k] -= A[k, j] * b[j]
        b[k] /= A[k, k]


@njit(cache=True)
def _ros_step(t, y, f0, J, hs, ynew, fnew, err, W, piv, k1, k2, k3, f1, tmp,
              P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut):
    """One ode23s step of size hs for the autonomous system (dF/dt = 0 after full inflation):
    W = I - hs d J; k1 = W^-1 F0; F1 = F(y + hs k1 / 2); k2 = W^-1 (F1 - k1) + k1;
    y1 = y + hs k2; F2 = F(y1); k3 = W^-1 (F2 - e32 (k2 - F1) - 2 (k1 - F0));
    err = hs / 6 (k1 - 2 k2 + k3). Returns False if W is singular."""
    for i in range(4):
        for j in range(4):
            W[i, j] = -hs * ROS_D * J[i, j]
        W[i, i] += 1.0
    if not _lu4(W, piv):
        return False
    for i in range(4):
        k1[i] = f0[i]
    _lus4(W, piv, k1)
    for i in range(4):
        tmp[i] = y[i] + 0.5 * hs * k1[i]
    rhs(t + 0.5 * hs, tmp, f1, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    for i in range(4):
        k2[i] = f1[i] - k1[i]
    _lus4(W, piv, k2)
    for i in range(4):
        k2[i] += k1[i]
        ynew[i] = y[i] + hs * k2[i]
    rhs(t + hs, ynew, fnew, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    for i in range(4):
        k3[i] = fnew[i] - ROS_E32 * (k2[i] - f1[i]) - 2.0 * (k1[i] - f0[i])
    _lus4(W, piv, k3)
    for i in range(4):
        err[i] = hs / 6.0 * (k1[i] - 2.0 * k2[i] + k3[i])
    return True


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


@njit(cache=True)
def _rodas_step(t, y, f0, J, hs, ynew, fnew, err, W, piv, Ks, tmp,
                P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut):
    """One RODAS (order 4, error estimate of order 3) step of size hs, autonomous form
    (dF/dt = 0 after full inflation). Ks: (6, 4) stage storage. Returns False if W is singular."""
    ig = 1.0 / (hs * RD_GAMMA)
    for i in range(4):
        for j in range(4):
            W[i, j] = -J[i, j]
        W[i, i] += ig
    if not _lu4(W, piv):
        return False
    for st in range(6):
        if st == 0:
            for i in range(4):
                Ks[0, i] = f0[i]
        else:
            for i in range(4):
                acc = y[i]
                for j in range(st):
                    acc += RD_A[st, j] * Ks[j, i]
                tmp[i] = acc
            rhs(t + hs, tmp, fnew, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
            for i in range(4):
                acc = fnew[i]
                for j in range(st):
                    acc += RD_C[st, j] / hs * Ks[j, i]
                Ks[st, i] = acc
        for i in range(4):
            tmp[i] = Ks[st, i]
        _lus4(W, piv, tmp)
        for i in range(4):
            Ks[st, i] = tmp[i]
    for i in range(4):
        acc = y[i] + Ks[5, i]
        for j in range(5):
            acc += RD_A[5, j] * Ks[j, i]
        ynew[i] = acc
        err[i] = Ks[5, i]
    rhs(t + hs, ynew, fnew, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    return True


@njit(cache=True)
def _stiff_step(method, t, y, f0, J, hs, ynew, fnew, err, W, piv, Ks, tmp,
                P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut):
    if method == STIFF_ODE23S:
        return _ros_step(t, y, f0, J, hs, ynew, fnew, err, W, piv, Ks[0], Ks[1], Ks[2], Ks[3], tmp,
                         P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
    return _rodas_step(t, y, f0, J, hs, ynew, fnew, err, W, piv, Ks, tmp,
                       P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)


@njit(cache=True)
def _stiff_descent(method, t, y, f0, hs, P, h_entry, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut,
                   mach_events, me_done, rtol, atol, max_step, t_max, max_steps,
                   T_out, Y_out, n_out, ev_kind, ev_index, ev_time, n_ev):
    """Continue :func:`integrate` from (t, y), f0 = f(t, y), with Rosenbrock steps to touchdown.

    Same weighted RMS error norm, tolerances, step bound and events (touchdown refined by Newton
    on h, skip-out, the armed Mach events) as the Dormand-Prince path. ``method``: STIFF_RODAS
    (order 4, error estimate O(h^4): step exponent 1/4) or STIFF_ODE23S (order 2, error estimate
    O(h^3): exponent 1/3; at rtol 1e-8 it needs ~4x the steps of RODAS, see the tests).
    The Jacobian is evaluated once per accepted step and kept over rejections. Returns (n_out, n_ev, status).
    """
    J = np.empty((4, 4))
    W = np.empty((4, 4))
    piv = np.empty(4, dtype=np.int64)
    Ks = np.empty((6, 4))
    tmp = np.empty(4)
    ynew = np.empty(4)
    fnew = np.empty(4)
    err = np.empty(4)
    ytry = np.empty(4)
    ftry = np.empty(4)
    yh = np.empty(4)
    status = MAX_STEPS
    jac_fresh = False
    expo = -1.0 / 3.0 if method == STIFF_ODE23S else -0.25  # 1 / (order of the error estimate + 1)
    for _ in range(max(max_steps, 0)):
        if t >= t_max:
            status = TIME_LIMIT
            break
        if t + hs > t_max:
            hs = t_max - t
        if not jac_fresh:
            jacobian(t, y, J, P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
            jac_fresh = True
        ok = _stiff_step(method, t, y, f0, J, hs, ynew, fnew, err, W, piv, Ks, tmp,
                         P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
        en, finite = _error_norm(err, y, ynew, atol, rtol)
        finite = finite and ok
        if not finite or not np.isfinite(en):
            if hs < 1e-9:
                status = NON_FINITE
                break
            hs *= 0.25
            continue
        if en > 1.0:
            hs *= max(0.2, 0.9 * en ** expo)
            if hs < 1e-10:
                status = STEP_UNDERFLOW
                break
            continue
        # accepted: earliest crossing in (t, t + hs] of touchdown, skip-out, an armed Mach event
        # (every chute is out: kinds 0-2 only)
        best_th, best_kind, best_idx = _earliest_event(3, y, f0, ynew, fnew, hs, yh, h_entry, me_done, mach_events,
                                                       cds.shape[0], cds, h0, dh, lnrho, atab)
        if best_kind >= 0:
            hev = best_th * hs
            _stiff_step(method, t, y, f0, J, hev, ytry, ftry, err, W, piv, Ks, tmp,
                        P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
            if best_kind == EV_TOUCHDOWN:
                for _n in range(3):  # Newton on h(t) = 0 with dh/dt = V sin(gamma)
                    if ftry[2] == 0.0 or abs(ytry[2]) < 1e-9:
                        break
                    hev = hev - ytry[2] / ftry[2]
                    _stiff_step(method, t, y, f0, J, hev, ytry, ftry, err, W, piv, Ks, tmp,
                                P, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, t_dep, t_cut)
            t = t + hev
            y[:] = ytry
            f0[:] = ftry
            jac_fresh = False
            T_out[n_out] = t
            Y_out[n_out] = y
            n_out += 1
            ev_kind[n_ev] = best_kind
            ev_index[n_ev] = best_idx
            ev_time[n_ev] = t
            n_ev += 1
            if best_kind == EV_TOUCHDOWN:
                status = OK
                break
            if best_kind == EV_SKIP:
                status = SKIP_OUT
                break
            me_done[best_idx] = True
            if n_out >= T_out.shape[0] - 2:
                break
            continue
        t = t + hs
        y[:] = ynew
        f0[:] = fnew
        jac_fresh = False
        T_out[n_out] = t
        Y_out[n_out] = y
        n_out += 1
        if n_out >= T_out.shape[0] - 2:
            break
        fac = 5.0 if en == 0.0 else min(5.0, max(0.2, 0.9 * en ** expo))
        hs = min(hs * fac, max_step)
    return n_out, n_ev, status


@njit(cache=True)
def pchip_eval_array(x, knots, coef):
    out = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        out[i] = pchip_eval(x[i], knots, coef)
    return out


@njit(cache=True)
def chute_cds_array(t, cds, fill, reef_frac, reef_time, t_dep, t_cut):
    out = np.empty(t.shape[0])
    for i in range(t.shape[0]):
        out[i] = chute_cds(t[i], cds, fill, reef_frac, reef_time, t_dep, t_cut)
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

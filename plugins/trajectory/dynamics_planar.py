"""Planar point-mass equations of motion with parachute drag (compiled), in the form the shared
integrators (:mod:`.integrators`) and the entry event sequence (:mod:`.events`) call.

State y = [V (m/s), gamma (rad), h (m), downrange s (m)]; the paper's eq. (1) over a spherical,
non-rotating Earth with inverse-square gravity g = g0 (R / (R + h))^2, plus
ds/dt = V cos(gamma) R / (R + h). Drag is the vehicle's q S CD(M) plus the canopies' q (CD S)(t).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from rvw_framework.jit import prepare as _prepare_numba

_prepare_numba()  # before any kernel compiles: rvw_framework/jit.py says why
from .events import EV_SKIP, EV_TOUCHDOWN, fly_sequence, mach_threshold, shared_sources_digest
from .integrators import register_model
from .parachutes import ChuteSet, chute_set_cds
from .tables import AeroSpline, AtmosphereTable, atm_lookup, atm_lookup_d, pchip_eval, pchip_eval_d

#: index of the altitude in the state (touchdown is refined by Newton on it)
ALTITUDE = 2
N_STATES = 4


class PlanarParams(NamedTuple):
    """Everything the planar equations of motion and their events read (SI)."""

    mass_kg: float
    reference_area_m2: float
    earth_radius_m: float
    g0_m_s2: float
    atmosphere: AtmosphereTable
    aero: AeroSpline
    chutes: ChuteSet
    skip_altitude_m: float  # skip-out event: climbing back through this altitude
    mach_events: np.ndarray  # Mach numbers whose falling crossing is an event (e.g. [2.0])


@njit(_nrt=False)  # compiled into fly_planar (cached there, with its dependencies)
def planar_rhs(t, y, out, p):
    """dy/dt at time t (s) into ``out``; returns the Mach number."""
    V, gam, h = y[0], y[1], y[2]
    m, S, R, g0 = p.mass_kg, p.reference_area_m2, p.earth_radius_m, p.g0_m_s2
    atm, aero = p.atmosphere, p.aero
    r = R + h
    g = g0 * (R / r) ** 2
    rho, a, _ = atm_lookup(h, atm.h0_m, atm.dh_m, atm.ln_density, atm.speed_of_sound_m_s)
    M = V / a
    CL = pchip_eval(M, aero.mach_knots, aero.cl_coef)
    CD = pchip_eval(M, aero.mach_knots, aero.cd_coef)
    q = 0.5 * rho * V * V
    D = q * (S * CD + chute_set_cds(t, p.chutes))
    L = q * S * CL
    sg, cg = np.sin(gam), np.cos(gam)
    out[0] = -D / m - g * sg
    out[1] = (L / m - g * cg + V * V / r * cg) / V
    out[2] = V * sg
    out[3] = V * cg * R / r
    return M


@njit(_nrt=False)  # compiled into fly_planar (cached there, with its dependencies)
def planar_jacobian(t, y, J, p):
    """Analytic d f / d y (4 x 4) of :func:`planar_rhs` at fixed t (the chute area enters as a constant)."""
    V, gam, h = y[0], y[1], y[2]
    m, S, R, g0 = p.mass_kg, p.reference_area_m2, p.earth_radius_m, p.g0_m_s2
    atm, aero = p.atmosphere, p.aero
    r = R + h
    g = g0 * (R / r) ** 2
    dg = -2.0 * g / r
    rho, a, dlr, da = atm_lookup_d(h, atm.h0_m, atm.dh_m, atm.ln_density, atm.speed_of_sound_m_s)
    M = V / a
    CL, dCL = pchip_eval_d(M, aero.mach_knots, aero.cl_coef)
    CD, dCD = pchip_eval_d(M, aero.mach_knots, aero.cd_coef)
    q = 0.5 * rho * V * V
    stot = S * CD + chute_set_cds(t, p.chutes)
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


@njit(_nrt=False)  # compiled into fly_planar (cached there, with its dependencies)
def planar_mach(y, p):
    """Flight Mach number of state y."""
    atm = p.atmosphere
    _, a, _ = atm_lookup(y[2], atm.h0_m, atm.dh_m, atm.ln_density, atm.speed_of_sound_m_s)
    return y[0] / a


@njit(_nrt=False)  # compiled into fly_planar (cached there, with its dependencies)
def planar_event_value(j, t, y, p):
    """Event function j of the entry sequence (layout in :mod:`.events`): altitude h (m) for
    touchdown, h - skip altitude for skip-out, Mach - threshold for the Mach and deployment events."""
    if j == EV_TOUCHDOWN:
        return y[2]
    if j == EV_SKIP:
        return y[2] - p.skip_altitude_m
    return planar_mach(y, p) - mach_threshold(j, p)


register_model(PlanarParams, planar_rhs, planar_event_value, planar_jacobian)


def _make_fly_planar(digest: str):
    # numba keys a cached function on its own file and on the values of its closure variables:
    # the digest of the other sources compiled into it makes an edit there recompile it too
    @njit(cache=True)
    def fly_planar(params, events, ctl, ws, opts, y0, out):
        """:func:`.events.fly_sequence` of the planar equations; returns (n_out, n_ev, status)."""
        if len(digest) == 0:  # never: the digest only has to be a closure variable
            return 0, 0, -1
        return fly_sequence(params, events, ctl, ws, opts, y0, out)
    return fly_planar


#: The model's compiled, cached entry point: ``fly_planar(params, events, ctl, ws, opts, y0, out)``
#: with a :class:`PlanarParams`, :func:`.events.entry_events`, :class:`.integrators.StepControl`,
#: :func:`.integrators.make_workspace`, :class:`.events.SequenceOptions`, the entry state y0 and
#: :class:`.events.FlightBuffers`; returns (n_out, n_ev, status).
fly_planar = _make_fly_planar(shared_sources_digest())

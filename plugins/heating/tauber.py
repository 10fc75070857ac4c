"""Tauber's engineering heating correlations (NASA TP-2914, 1989; Tauber, Menees & Adelman,
J. Aircraft 24(9), 1987): q_w = C rho_inf^N V_inf^M, W/m^2 with rho in kg/m^3, V in m/s, lengths in m.

The TP prints C for W/cm^2; the constants here are the W/m^2 forms (x 1e4). Components:

* ``tauber-stagnation``: sphere stagnation point, N = 0.5, M = 3, C = 1.83e-4 rn^-1/2 (1 - h_w/h_0)
  (the paper's eq. 6).
* ``tauber-flat-plate``: laminar flat plate, N = 0.5, M = 3.2,
  C = k_C cos^1/2(phi) sin(phi) x^-1/2 (1 - h_w/h_0) (the paper's eq. 7). Tauber's report gives
  k_C = 2.53e-5 (the default here); the paper prints 2.42e-5, which ``studies/paper.yaml`` sets.
* ``tauber-flat-plate-turbulent``: turbulent flat plate with Tauber's two velocity branches,
  V <= 3962 m/s: N = 0.8, M = 3.37, C = 3.89e-4 cos^1.78 sin^1.6 x_T^-1/5 (T_w/556)^-1/4 (1 - 1.11 h_w/h_0);
  V > 3962 m/s: N = 0.8, M = 3.7, C = 2.2e-5 cos^2.08 sin^1.6 x_T^-1/5 (1 - 1.11 h_w/h_0).
  3962 m/s = 13,000 ft/s and 556 K = 1000 R (the fit was made in English units). The branches are
  not continuous (at 3962 m/s the low branch is 1.17x the high one), as in the source.

h_w/h_0 = cp T_w / (V^2/2) as the paper writes it; ``include_static_enthalpy=True`` uses
h_0 = cp T_inf + V^2/2 instead. Constants and exponents: physics.md 2.1 [CORROBORATED by two public
implementations; the TP's full text was not read].
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, vectorize

from rvw_framework.jit import prepare as _prepare_numba

_prepare_numba()  # before any kernel compiles: rvw_framework/jit.py says why
from rvw_framework import Component, Configurable, hookimpl, require
from rvw_framework.model import FlowState, HeatingSite

from ._common import HotWallLinear, arr, hot_wall_factor, positive_density, positive_speed

#: Tauber's turbulent branch split, 13,000 ft/s in m/s.
TURBULENT_SPLIT_M_S = 3962.4


def _flat_plate_flux(sin_phi, x, free) -> np.ndarray:
    """cos^1/2(phi) sin(phi) x^-1/2 * free, phi clipped to [0, pi/2], broadcast like numpy.

    One compiled pass (the numpy expression made nine); the common layout, sines (T, P) with x
    per panel and ``free`` per time, takes a row kernel that needs x^-1/2 once per panel.
    """
    s = np.asarray(sin_phi, dtype=float)
    if s.ndim == 2:
        n_t, n_p = s.shape
        try:
            x_row = np.broadcast_to(np.asarray(x, dtype=float), (1, n_p))
            free_col = np.broadcast_to(np.asarray(free, dtype=float), (n_t, 1))
        except ValueError:
            pass
        else:
            return _flat_plate_rows(s, x_row, free_col)
    return _flat_plate_ufunc(s, x, free)


@njit(cache=True, fastmath=True)
def _flat_plate_rows(s, x_row, free_col):  # pragma: no cover - compiled
    n_t, n_p = s.shape
    out = np.empty((n_t, n_p))
    inv_sqrt_x = np.empty(n_p)
    for j in range(n_p):
        inv_sqrt_x[j] = 1.0 / np.sqrt(x_row[0, j])
    for r in range(n_t):
        f = free_col[r, 0]
        for j in range(n_p):
            v = min(max(s[r, j], 0.0), 1.0)
            out[r, j] = np.sqrt(np.sqrt(1.0 - v * v)) * v * inv_sqrt_x[j] * f
    return out


@vectorize(["float64(float64, float64, float64)"], cache=True)
def _flat_plate_ufunc(sin_phi, x, free):  # pragma: no cover - compiled
    s = min(max(sin_phi, 0.0), 1.0)
    return np.sqrt(np.sqrt(1.0 - s * s)) * s / np.sqrt(x) * free


@dataclass(frozen=True)
class TauberStagnation(HotWallLinear, Configurable):
    """Tauber (NASA TP-2914, 1989) laminar stagnation point of a sphere, hot-wall corrected (eq. 6).

    q = constant rn^-1/2 rho^0.5 V^3 (1 - h_w/h_0), W/m^2. ``constant`` in W/m^2 units
    (kg^0.5 m^-1 ... i.e. the TP's 1.83e-8 for W/cm^2 times 1e4).
    """

    constant: float = 1.83e-4
    include_static_enthalpy: bool = False

    def cold_wall_flux(self, flow: FlowState, site: HeatingSite) -> np.ndarray:
        v = positive_speed(flow)
        return self.constant * np.sqrt(positive_density(flow) / arr(site.nose_radius_m)) * v * v * v


@dataclass(frozen=True)
class TauberFlatPlate(HotWallLinear, Configurable):
    """Tauber (NASA TP-2914, 1989) laminar flat plate at incidence, hot-wall corrected (the paper's eq. 7).

    q = k_C cos^1/2(phi) sin(phi) x^-1/2 rho^0.5 V^3.2 (1 - h_w/h_0), W/m^2; phi the local body angle,
    x the running length from the stagnation point (m). ``constant`` (k_C): 2.53e-5 in Tauber's report
    (default); the paper prints 2.42e-5 (set in studies/paper.yaml).
    """

    constant: float = 2.53e-5
    include_static_enthalpy: bool = False

    def cold_wall_flux(self, flow: FlowState, site: HeatingSite) -> np.ndarray:
        s = site.sin_body_angle
        if s is None:
            s = site.sin_body_angle_or_computed()
        v = positive_speed(flow)
        free = self.constant * np.sqrt(positive_density(flow)) * v ** 3.2
        # one compiled pass over panels and times (the numpy expression made nine)
        return _flat_plate_flux(s, arr(site.running_length_m), free)



@dataclass(frozen=True)
class TauberFlatPlateTurbulent(Configurable):
    """Tauber (NASA TP-2914, 1989) turbulent flat plate, two velocity branches split at 3962 m/s.

    x_T is taken as the running length from the stagnation point (fully turbulent from the nose; a
    conservative choice). Constants (W/m^2 forms) are options so a user can refit them; the defaults
    are physics.md 2.1.
    """

    low_speed_constant: float = 3.89e-4
    high_speed_constant: float = 2.2e-5
    split_velocity_m_s: float = TURBULENT_SPLIT_M_S
    include_static_enthalpy: bool = False

    def __post_init__(self) -> None:
        for name in ("low_speed_constant", "high_speed_constant", "split_velocity_m_s"):
            v = getattr(self, name)
            require(np.isfinite(v) and v > 0, name, v, "a positive number")
        require(isinstance(self.include_static_enthalpy, bool), "include_static_enthalpy",
                self.include_static_enthalpy, "true or false")

    def heat_flux(self, flow: FlowState, site: HeatingSite, wall_temperature_K) -> np.ndarray:
        phi = np.clip(arr(site.body_angle_rad), 0.0, 0.5 * np.pi)
        c, s = np.cos(phi), np.sin(phi)
        tw = arr(wall_temperature_K)
        v = positive_speed(flow)
        rho08 = positive_density(flow) ** 0.8
        x_fac = arr(site.running_length_m) ** -0.2
        wall = hot_wall_factor(flow, tw, self.include_static_enthalpy, coefficient=1.11)
        # (T_w/556 K)^-1/4, 556 K = 1000 R; the floor keeps a 0 K (cold-wall) input finite.
        low = self.low_speed_constant * c ** 1.78 * (np.maximum(tw, 1.0) / 556.0) ** -0.25 * v ** 3.37
        high = self.high_speed_constant * c ** 2.08 * v ** 3.7
        return np.where(v <= self.split_velocity_m_s, low, high) * s ** 1.6 * x_fac * rho08 * wall


@hookimpl
def rvw_heating_correlations():
    yield Component("tauber-stagnation", TauberStagnation,
                    "Tauber (NASA TP-2914) laminar stagnation point, hot-wall corrected")
    yield Component("tauber-flat-plate", TauberFlatPlate,
                    "Tauber (NASA TP-2914) laminar flat plate at incidence, hot-wall corrected")
    yield Component("tauber-flat-plate-turbulent", TauberFlatPlateTurbulent,
                    "Tauber (NASA TP-2914) turbulent flat plate, two velocity branches")

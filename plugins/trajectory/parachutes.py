"""Drag parachutes of the trajectory models: the Soyuz sequence, the canopy opening law and the
canopies' total drag area (CD S, m^2) over time, compiled."""
from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numba import njit

from rvw_framework.jit import prepare as _prepare_numba

_prepare_numba()  # before any kernel compiles: rvw_framework/jit.py says why
from rvw_framework.physics.parachutes import SOYUZ_PARACHUTE_AREAS_M2

#: Soyuz descent-module sequence (physics.md section 4). The paper fixes CD = 0.8 and the deploy
#: Mach numbers 0.8 / 0.25. Drogue area 14 m^2 (ru.wikipedia): with CD = 0.8 it reproduces the
#: reported ~90 m/s drogue descent, whereas the 24-25 m^2 figures would need CD ~ 0.4. Main 1000 m^2
#: (Tekhnodinamika/Rostec): with CD = 0.8 about 7.6 m/s at sea level, close to the 7-7.2 m/s figure;
#: reefed for ~4 s (Rostec). Fill times are assumptions (a few seconds), not sourced values.
SOYUZ_PARACHUTES: tuple[dict[str, Any], ...] = (
    {"name": "drogue", "deploy_mach": 0.8, "cd": 0.8, "area_m2": SOYUZ_PARACHUTE_AREAS_M2[0], "fill_time_s": 2.0},
    {"name": "main", "deploy_mach": 0.25, "cd": 0.8, "area_m2": SOYUZ_PARACHUTE_AREAS_M2[1], "fill_time_s": 4.0,
     "reefed_fraction": 0.1, "reefed_time_s": 4.0},
)


class ChuteSet(NamedTuple):
    """The canopies of a flight, in deployment order (all arrays (n_chutes,), SI).

    ``deploy_time_s`` / ``cut_time_s`` are inf until the flight sets them (deployment, release).
    """

    cds_m2: np.ndarray  # CD S of each fully open canopy
    fill_time_s: np.ndarray
    reefed_fraction: np.ndarray
    reefed_time_s: np.ndarray
    deploy_mach: np.ndarray
    deploy_time_s: np.ndarray
    cut_time_s: np.ndarray


@njit(cache=True)
def chute_fraction(tau, fill, reef_frac, reef_time):
    """Open fraction of a canopy's (CD S) at time ``tau`` (s) after deployment.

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
    """Total CD S (m^2) of the canopies deployed and attached at time t (s)."""
    total = 0.0
    for k in range(cds.shape[0]):
        if t > t_dep[k] and t < t_cut[k]:
            total += cds[k] * chute_fraction(t - t_dep[k], fill[k], reef_frac[k], reef_time[k])
    return total


@njit(cache=True, inline="always")
def chute_set_cds(t, c):
    """:func:`chute_cds` of a :class:`ChuteSet` at time t (s), m^2."""
    return chute_cds(t, c.cds_m2, c.fill_time_s, c.reefed_fraction, c.reefed_time_s, c.deploy_time_s, c.cut_time_s)


@njit(cache=True)
def chute_cds_array(t, cds, fill, reef_frac, reef_time, t_dep, t_cut):
    """:func:`chute_cds` at every time of the 1-D array ``t`` (s), m^2."""
    out = np.empty(t.shape[0])
    for i in range(t.shape[0]):
        out[i] = chute_cds(t[i], cds, fill, reef_frac, reef_time, t_dep, t_cut)
    return out


@njit(cache=True)
def full_open_time(fill, rf, rt, t_dep, t_cut):
    """Earliest time (s) after which every deployed, attached canopy is fully open (chute_fraction = 1):
    deploy + fill, or deploy + fill + reefed time + fill for a reefed canopy. A canopy cut away
    before it opens contributes nothing from its cut on."""
    ts = -np.inf
    for k in range(t_dep.shape[0]):
        if not np.isfinite(t_dep[k]):
            continue
        full = fill[k] if rf[k] >= 1.0 else 2.0 * fill[k] + rt[k]
        ts = max(ts, min(t_dep[k] + full, t_cut[k]))
    return ts

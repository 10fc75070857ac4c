"""3-D point-mass entry to touchdown over a spherical, optionally rotating Earth, with a bank-angle
schedule, the planar model's angle-of-attack schedule and the same drag parachutes.

The equations of motion are :mod:`.dynamics_spherical` (Vinh, Busemann & Culp 1980); they are
flown by the same compiled integrators and event sequence as planar-3dof (:mod:`.integrators`,
:mod:`.events`: Dormand-Prince 5(4) with event location, RODAS under the fully open canopies).
Downrange is the great-circle distance from the entry point, cross-range the signed great-circle
distance from the entry great circle (the plane of the entry position and entry heading), positive
to the right of the entry heading.
"""
from __future__ import annotations

import math
from dataclasses import replace
from typing import Any, Mapping, Sequence

import numpy as np

from rvw_framework import (
    AeroTable,
    AlphaSchedule,
    Component,
    FlightHistory,
    MassBreakdown,
    Variable,
    hookimpl,
    is_number,
    require,
)

from . import events as E
from . import integrators as ig
from .dynamics_spherical import (
    ALTITUDE,
    N_STATES,
    OMEGA_EARTH_RAD_S,
    SphericalParams,
    bank_angle_array,
    fly_spherical,
)
from .parachutes import SOYUZ_PARACHUTES, ChuteSet
from .planar_3dof import _STATUS, Planar3DOF, _empty, _event_at, _history, _peak_heating
from .tables import EMPTY_AERO_GRID, aero_grid, aero_spline, atmosphere_table, grid_eval_array

#: default node velocities of the bank schedule (m/s), from entry speed down to the transonic range
DEFAULT_BANK_NODES_M_S: tuple[float, ...] = (7000.0, 5500.0, 4000.0, 2500.0, 1000.0)


def unit_position(lat_rad, lon_rad) -> np.ndarray:
    """Earth-fixed unit position vectors (..., 3) of geocentric latitude / longitude (rad)."""
    lat, lon = np.asarray(lat_rad, dtype=float), np.asarray(lon_rad, dtype=float)
    return np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)], axis=-1)


def ground_ranges(lat_rad, lon_rad, lat0_rad: float, lon0_rad: float, heading0_rad: float,
                  radius_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(downrange, cross-range) in m on a sphere of ``radius_m``: the great-circle distance of each
    point from the entry point, and its signed great-circle distance from the entry great circle
    (positive to the right of the entry heading ``heading0_rad``, azimuth from north)."""
    p = unit_position(lat_rad, lon_rad)
    p0 = unit_position(lat0_rad, lon0_rad)
    east = np.array([-math.sin(lon0_rad), math.cos(lon0_rad), 0.0])
    north = np.array([-math.sin(lat0_rad) * math.cos(lon0_rad), -math.sin(lat0_rad) * math.sin(lon0_rad),
                      math.cos(lat0_rad)])
    d0 = math.sin(heading0_rad) * east + math.cos(heading0_rad) * north
    right = np.cross(d0, p0)  # unit normal of the entry great circle, on the right of the heading
    down = radius_m * np.arctan2(np.linalg.norm(np.cross(p0, p), axis=-1), p @ p0)
    cross = radius_m * np.arcsin(np.clip(p @ right, -1.0, 1.0))
    return down, cross


class Entry3DOF(Planar3DOF):
    """3-D entry to touchdown over a spherical Earth (SI units; degrees for ``*_deg`` options).

    Every option of planar-3dof keeps its meaning (entry altitude and speed, Earth radius and g0,
    the angle-of-attack schedule ``alpha_deg`` / Mach ramp that the aero table is computed along,
    parachutes, skip-out, numerics). Added:

    - ``earth_rotation`` (default False) and ``omega_rad_s`` (7.2921159e-5 rad/s, IERS): Coriolis
      and centrifugal terms; V, gamma and heading are then relative to the rotating Earth.
    - entry point ``entry_latitude_deg``, ``entry_longitude_deg`` and ``entry_heading_deg``
      (azimuth from north, clockwise; default 0, 0, 90: due east along the equator).
    - footprint family (``footprint_bank_deg``, default empty: none): for each magnitude b (deg)
      the vehicle is also flown at constant bank +b and -b and, if
      ``footprint_reversal_velocity_m_s`` is set, with one reversal (+b -> -b and -b -> +b, the
      sign changing linearly over V_r +- 50 m/s); the landing points (NaN for a member that does
      not touch down) go to ``FlightHistory.footprint_latitude_rad`` / ``footprint_longitude_rad``.
      The history itself is the nominal trajectory's, flown with the design's own bank nodes.
      ``footprint_constraints`` says which trajectories the load and heating constraints (the
      quantities with ``per_flight``: peak dynamic pressure, load factors, TPS temperatures, heat
      flux) apply to: ``nominal`` (default) the nominal one only; ``every-member`` the nominal one
      and every member that touches down (kept as ``FlightHistory.footprint_members``; the
      pipeline runs heating and thermal on each, and such a constraint takes the worst margin of
      them all). A member that does not touch down is outside the footprint and constrains nothing.
    - bank schedule: piecewise linear in speed through ``bank_node_velocities_m_s`` (m/s, default
      7000 ... 1000), held outside them, zero once the first parachute deploys. Design variables
      ``bank_1_deg`` ... ``bank_n_deg`` (node k at the k-th listed velocity) within
      ``bank_bounds_deg`` (default [-90, 90]; positive banks to the right), default
      ``bank_default_deg`` (a number, or one per node).
    - angle-of-attack schedule (``alpha_node_velocities_m_s``, default None: planar-3dof's
      ``alpha_deg`` with its Mach ramp): piecewise linear in speed through these node speeds (m/s),
      held outside them; design variables ``alpha_1_deg`` ... ``alpha_n_deg`` (node k at the k-th
      listed speed) within ``alpha_bounds_deg``, default ``alpha_nodes_default_deg`` (a number or
      one per node; None: ``alpha_default_deg``). ``alpha_deg`` and the Mach ramp options are then
      unused. The aero stage tabulates CL, CD over (its Mach values x a uniform alpha grid spanning
      ``alpha_bounds_deg`` at most ``alpha_grid_step_deg`` apart, default 1 deg), flown as CL(M,
      alpha(V)), CD(M, alpha(V)) (:func:`.tables.grid_eval`: cubic in alpha, exact for coefficients
      at most quadratic in alpha). A node outside the grid (bounds widened by the study's
      ``design:``) fails the flight with that reason.
    - ``terminal_altitude_m`` (default 0: touchdown): the flight ends where the altitude falls
      through it (event ``terminal_altitude``; ``touchdown`` at 0). For entry problems that end
      above the ground, e.g. the Betts shuttle problem at 80,000 ft (24,384 m).

    The history adds latitude, longitude, heading, cross-range and bank (FlightHistory optional
    fields); downrange is the great-circle distance from the entry point.
    """

    def __init__(
        self,
        entry_altitude_m: float = 120e3,
        entry_velocity_m_s: float = 7830.0,
        earth_radius_m: float = 6371e3,
        g0_m_s2: float = 9.80665,
        alpha_low_deg: float = 15.0,
        mach_ramp_high: float = 6.0,
        mach_ramp_low: float = 1.5,
        parachutes: Sequence[Mapping[str, Any]] = SOYUZ_PARACHUTES,
        release_previous_chute: bool = False,
        alpha_bounds_deg: Sequence[float] = (35.0, 42.0),
        alpha_default_deg: float = 40.0,
        gamma0_bounds_deg: Sequence[float] = (-3.0, -0.5),
        gamma0_default_deg: float = -1.5,
        rtol: float = 1e-8,
        max_step_s: float = 5.0,
        time_limit_s: float = 20000.0,
        max_steps: int = 200000,
        skip_out_altitude_m: float | None = None,
        stiff_descent: bool = True,
        earth_rotation: bool = False,
        omega_rad_s: float = OMEGA_EARTH_RAD_S,
        entry_latitude_deg: float = 0.0,
        entry_longitude_deg: float = 0.0,
        entry_heading_deg: float = 90.0,
        bank_node_velocities_m_s: Sequence[float] = DEFAULT_BANK_NODES_M_S,
        bank_bounds_deg: Sequence[float] = (-90.0, 90.0),
        bank_default_deg: float | Sequence[float] = 0.0,
        footprint_bank_deg: Sequence[float] = (),
        footprint_reversal_velocity_m_s: float | None = None,
        footprint_constraints: str = "nominal",
        alpha_node_velocities_m_s: Sequence[float] | None = None,
        alpha_nodes_default_deg: float | Sequence[float] | None = None,
        alpha_grid_step_deg: float = 1.0,
        terminal_altitude_m: float = 0.0,
    ):
        # before the base class's checks: whether alpha_default_deg is used (see _alpha_default_used)
        self._own_alpha_default = alpha_node_velocities_m_s is not None and alpha_nodes_default_deg is not None
        super().__init__(
            entry_altitude_m=entry_altitude_m, entry_velocity_m_s=entry_velocity_m_s, earth_radius_m=earth_radius_m,
            g0_m_s2=g0_m_s2, alpha_low_deg=alpha_low_deg, mach_ramp_high=mach_ramp_high, mach_ramp_low=mach_ramp_low,
            parachutes=parachutes, release_previous_chute=release_previous_chute, alpha_bounds_deg=alpha_bounds_deg,
            alpha_default_deg=alpha_default_deg, gamma0_bounds_deg=gamma0_bounds_deg,
            gamma0_default_deg=gamma0_default_deg, rtol=rtol, max_step_s=max_step_s, time_limit_s=time_limit_s,
            max_steps=max_steps, skip_out_altitude_m=skip_out_altitude_m, stiff_descent=stiff_descent)
        self.earth_rotation = earth_rotation
        self.omega_rad_s = omega_rad_s
        self.entry_latitude_deg = entry_latitude_deg
        self.entry_longitude_deg = entry_longitude_deg
        self.entry_heading_deg = entry_heading_deg
        self.bank_node_velocities_m_s = bank_node_velocities_m_s
        self.bank_bounds_deg = bank_bounds_deg
        self.bank_default_deg = bank_default_deg
        self.footprint_bank_deg = footprint_bank_deg
        self.footprint_reversal_velocity_m_s = footprint_reversal_velocity_m_s
        self.footprint_constraints = footprint_constraints
        require(footprint_constraints in ("nominal", "every-member"), "footprint_constraints", footprint_constraints,
                '"nominal" or "every-member"')
        fb = footprint_bank_deg
        require(isinstance(fb, (list, tuple)) and all(is_number(x) and 0 < x <= 90 for x in fb),
                "footprint_bank_deg", fb, "a list of bank magnitudes in (0, 90] deg (empty: no footprint)")
        vr = footprint_reversal_velocity_m_s
        require(vr is None or (is_number(vr) and vr > 100.0), "footprint_reversal_velocity_m_s", vr,
                "None (no reversal members) or a speed > 100 m/s")
        require(isinstance(earth_rotation, bool), "earth_rotation", earth_rotation, "true or false")
        require(is_number(omega_rad_s) and omega_rad_s >= 0, "omega_rad_s", omega_rad_s, "a number >= 0")
        require(is_number(entry_latitude_deg) and -85 <= entry_latitude_deg <= 85, "entry_latitude_deg",
                entry_latitude_deg, "degrees in [-85, 85] (the equations are singular at the poles)")
        for name in ("entry_longitude_deg", "entry_heading_deg"):
            require(is_number(getattr(self, name)), name, getattr(self, name), "a number (degrees)")
        nodes = bank_node_velocities_m_s
        require(isinstance(nodes, (list, tuple)) and all(is_number(v) and v > 0 for v in nodes)
                and len(set(float(v) for v in nodes)) == len(nodes),
                "bank_node_velocities_m_s", nodes, "a list of distinct positive speeds (m/s)")
        b = bank_bounds_deg
        require(isinstance(b, (list, tuple)) and len(b) == 2 and all(is_number(x) for x in b) and -180 <= b[0] <= b[1] <= 180,
                "bank_bounds_deg", b, "[lower, upper] within [-180, 180] with lower <= upper")
        d = bank_default_deg
        defaults = [d] * len(nodes) if is_number(d) else d
        require(isinstance(defaults, (list, tuple)) and len(defaults) == len(nodes)
                and all(is_number(x) and b[0] <= x <= b[1] for x in defaults),
                "bank_default_deg", d, f"a number or {len(nodes)} numbers within bank_bounds_deg {list(b)}")
        self._bank_defaults = [float(x) for x in defaults]
        self.alpha_node_velocities_m_s = alpha_node_velocities_m_s
        self.alpha_nodes_default_deg = alpha_nodes_default_deg
        self.alpha_grid_step_deg = alpha_grid_step_deg
        self.terminal_altitude_m = terminal_altitude_m
        require(is_number(terminal_altitude_m) and 0 <= terminal_altitude_m < entry_altitude_m, "terminal_altitude_m",
                terminal_altitude_m, f"a height in [0, entry_altitude_m = {entry_altitude_m}) (m)")
        require(is_number(alpha_grid_step_deg) and 0.01 <= alpha_grid_step_deg <= 10, "alpha_grid_step_deg",
                alpha_grid_step_deg, "degrees in [0.01, 10]")
        an = alpha_node_velocities_m_s
        self._alpha_defaults: list[float] = []
        if an is not None:
            require(isinstance(an, (list, tuple)) and len(an) >= 1 and all(is_number(v) and v > 0 for v in an)
                    and len(set(float(v) for v in an)) == len(an),
                    "alpha_node_velocities_m_s", an, "None, or a list of distinct positive speeds (m/s)")
            ab = self.alpha_bounds_deg
            d = alpha_default_deg if alpha_nodes_default_deg is None else alpha_nodes_default_deg
            ad = [d] * len(an) if is_number(d) else d
            require(isinstance(ad, (list, tuple)) and len(ad) == len(an)
                    and all(is_number(x) and ab[0] <= x <= ab[1] for x in ad),
                    "alpha_nodes_default_deg", alpha_nodes_default_deg,
                    f"None, a number or {len(an)} numbers within alpha_bounds_deg {list(ab)}")
            self._alpha_defaults = [float(x) for x in ad]

    def _alpha_default_used(self) -> bool:
        """alpha_default_deg is unused when the alpha nodes have their own default."""
        return not self._own_alpha_default

    # -- contract ------------------------------------------------------------------------------
    def bank_variable_names(self) -> list[str]:
        """``bank_1_deg`` ... ``bank_n_deg``, one per node of ``bank_node_velocities_m_s`` (in its order)."""
        return [f"bank_{k + 1}_deg" for k in range(len(self.bank_node_velocities_m_s))]

    def alpha_variable_names(self) -> list[str]:
        """``alpha_1_deg`` ... ``alpha_n_deg``, one per node of ``alpha_node_velocities_m_s``; empty without."""
        return [f"alpha_{k + 1}_deg" for k in range(len(self.alpha_node_velocities_m_s or ()))]

    def variables(self) -> list[Variable]:
        """planar-3dof's ``alpha_deg`` (or the alpha nodes ``alpha_k_deg``) and ``gamma0_deg``, then
        the bank nodes ``bank_k_deg``."""
        lo, hi = float(self.bank_bounds_deg[0]), float(self.bank_bounds_deg[1])
        if self.alpha_node_velocities_m_s is None:
            base = super().variables()
        else:  # the nodes replace alpha_deg (whose default need not lie within the bounds, then)
            alo, ahi = float(self.alpha_bounds_deg[0]), float(self.alpha_bounds_deg[1])
            base = [Variable(name, alo, ahi, dflt, "deg", f"angle of attack at V = {float(v):g} m/s")
                    for name, v, dflt in zip(self.alpha_variable_names(), self.alpha_node_velocities_m_s,
                                             self._alpha_defaults)] + [self._gamma0_variable()]
        return base + [
            Variable(name, lo, hi, dflt, "deg", f"bank angle at V = {float(v):g} m/s (positive: right)")
            for name, v, dflt in zip(self.bank_variable_names(), self.bank_node_velocities_m_s, self._bank_defaults)
        ]

    def bank_schedule(self, params: Mapping[str, float] | None) -> tuple[np.ndarray, np.ndarray]:
        """(node velocities increasing, m/s; bank at the nodes, rad) for a design."""
        params = params or {}
        v = np.array([float(x) for x in self.bank_node_velocities_m_s])
        b = np.radians([float(params.get(n, d)) for n, d in zip(self.bank_variable_names(), self._bank_defaults)])
        order = np.argsort(v)
        return np.ascontiguousarray(v[order]), np.ascontiguousarray(b[order])

    def alpha_nodes(self, params: Mapping[str, float] | None) -> tuple[np.ndarray, np.ndarray]:
        """(node velocities increasing, m/s; alpha at the nodes, rad) of the alpha schedule; both
        empty without ``alpha_node_velocities_m_s``."""
        if self.alpha_node_velocities_m_s is None:
            return np.empty(0), np.empty(0)
        params = params or {}
        v = np.array([float(x) for x in self.alpha_node_velocities_m_s])
        a = np.radians([float(params.get(n, d)) for n, d in zip(self.alpha_variable_names(), self._alpha_defaults)])
        order = np.argsort(v)
        return np.ascontiguousarray(v[order]), np.ascontiguousarray(a[order])

    def alpha_grid_rad(self) -> tuple[float, ...]:
        """The uniform alpha grid (rad) the aero stage tabulates for the alpha nodes: spanning
        ``alpha_bounds_deg`` (one step either side of a fixed angle), at most
        ``alpha_grid_step_deg`` apart, at least 3 angles."""
        lo, hi = (float(x) for x in self.alpha_bounds_deg)
        step = float(self.alpha_grid_step_deg)
        if hi - lo < 1e-9:
            lo, hi = lo - step, hi + step
        n = max(3, int(math.ceil((hi - lo) / step - 1e-9)) + 1)
        return tuple(float(x) for x in np.radians(np.linspace(lo, hi, n)))

    def alpha_schedule(self, params: Mapping[str, float]) -> AlphaSchedule:
        """planar-3dof's Mach ramp; with alpha nodes, the constant angle of the highest-speed node
        (the 1-D table) and the alpha grid the flight reads its coefficients from."""
        if self.alpha_node_velocities_m_s is None:
            return super().alpha_schedule(params)
        _, a = self.alpha_nodes(params)
        return AlphaSchedule(alpha_rad=float(a[-1]), alpha_grid_rad=self.alpha_grid_rad())

    def fly(self, vehicle, mass: MassBreakdown, aero: AeroTable, atmosphere, params: Mapping[str, float]) -> FlightHistory:
        """Integrate from the entry state to touchdown; never raises for a bad design (status says why)."""
        m = float(mass.total_kg)
        gamma0 = math.radians(self._param(params, "gamma0_deg"))
        if not (m > 0 and math.isfinite(m)):
            return _empty(m, f"failed: vehicle mass must be positive and finite, got {m}")
        S = float(aero.reference_area_m2)
        if not (S > 0 and math.isfinite(S)):
            return _empty(m, f"failed: aero reference area must be positive, got {S}")
        try:
            atm = atmosphere_table(atmosphere, max(self.entry_altitude_m, self.skip_out_altitude_m or 0.0))
        except Exception as exc:  # an atmosphere that cannot be tabulated is a failed flight, not a crash
            return _empty(m, f"failed: atmosphere: {exc}")
        h_skip = float(self.entry_altitude_m if self.skip_out_altitude_m is None else self.skip_out_altitude_m)
        spline = aero_spline(aero)
        if not (np.all(np.isfinite(spline.cl_coef)) and np.all(np.isfinite(spline.cd_coef))):
            return _empty(m, "failed: non-finite aero coefficients")
        ref = float(mass.parachute_reference_mass_kg)
        if not (ref > 0 and math.isfinite(ref)):
            return _empty(m, f"failed: parachute reference mass must be positive and finite, got {ref}")
        scale = m / ref
        ch = self._chutes
        nc = len(ch)
        chutes = ChuteSet(
            cds_m2=np.array([c["cd"] * c["area_m2"] * scale for c in ch], dtype=float),
            fill_time_s=np.array([c["fill_time_s"] for c in ch], dtype=float),
            reefed_fraction=np.array([c["reefed_fraction"] for c in ch], dtype=float),
            reefed_time_s=np.array([c["reefed_time_s"] for c in ch], dtype=float),
            deploy_mach=np.array([c["deploy_mach"] for c in ch], dtype=float),
            deploy_time_s=np.full(nc, np.inf),
            cut_time_s=np.full(nc, np.inf),
        )
        bank_v, bank_rad = self.bank_schedule(params)
        alpha_v, alpha_rad = self.alpha_nodes(params)
        grid = EMPTY_AERO_GRID
        if alpha_v.size:
            try:
                grid = aero_grid(aero)
            except ValueError as exc:
                return _empty(m, f"failed: alpha schedule: {exc}")
            top = grid.alpha0_rad + grid.dalpha_rad * (grid.cl_coef.shape[0] - 1)
            tol = 1e-9 * max(1.0, abs(top))
            if np.any(alpha_rad < grid.alpha0_rad - tol) or np.any(alpha_rad > top + tol):
                return _empty(m, f"failed: alpha nodes {np.degrees(alpha_rad).round(4).tolist()} deg outside the aero "
                                 f"grid [{math.degrees(grid.alpha0_rad):g}, {math.degrees(top):g}] deg (alpha_bounds_deg)")
        omega = float(self.omega_rad_s) if self.earth_rotation else 0.0
        R = float(self.earth_radius_m)
        mach_events = np.array([2.0])
        p = SphericalParams(m, S, R, float(self.g0_m_s2), omega, atm, spline, chutes, h_skip, mach_events,
                            bank_v, bank_rad, np.empty((3, N_STATES)), float(self.terminal_altitude_m),
                            alpha_v, alpha_rad, grid)
        lat0, lon0, psi0 = (math.radians(float(x)) for x in
                            (self.entry_latitude_deg, self.entry_longitude_deg, self.entry_heading_deg))
        y0 = np.array([float(self.entry_altitude_m), lon0, lat0, float(self.entry_velocity_m_s), gamma0, psi0])
        rtol = float(self.rtol)
        # absolute tolerances: 1 m in altitude, 1 m on the ground in longitude / latitude, 1 m/s,
        # 1 mrad in the angles, each times rtol (the planar model's weights)
        atol = rtol * np.array([1.0, 1.0 / R, 1.0 / R, 1.0, 1e-3, 1e-3])
        ctl = ig.StepControl(rtol, atol, float(self.max_step_s), float(self.time_limit_s))
        opts = E.SequenceOptions(bool(self.release_previous_chute), bool(self.stiff_descent), int(self.max_steps))
        n_buf = int(self.max_steps) + 16
        out = E.FlightBuffers(np.empty(n_buf), np.empty((n_buf, N_STATES)), np.empty(nc + 8, dtype=np.int64),
                              np.empty(nc + 8, dtype=np.int64), np.empty(nc + 8))
        events = E.entry_events(mach_events.size, nc, ALTITUDE)
        ws = ig.make_workspace(N_STATES)
        ctx = (m, S, R, lat0, lon0, psi0, aero, atmosphere, chutes, spline, alpha_v, alpha_rad, grid)
        fp_lat, fp_lon, members = self._footprint(p, events, ctl, ws, opts, y0, out, ctx)
        n, ne, status = fly_spherical(p, events, ctl, ws, opts, y0, out)
        hist = self._assemble(out, n, ne, status, bank_v, bank_rad, ctx)
        return replace(hist, footprint_latitude_rad=fp_lat, footprint_longitude_rad=fp_lon,
                       footprint_members=members)

    def _assemble(self, out, n: int, ne: int, status: int, bank_v: np.ndarray, bank_rad: np.ndarray,
                  ctx: tuple) -> FlightHistory:
        """The FlightHistory of the flight just flown into the buffers ``out``."""
        m, S, R, lat0, lon0, psi0, aero, atmosphere, chutes, spline, alpha_v, alpha_rad, grid = ctx
        ch = self._chutes
        nc = len(ch)
        T, Y, ek, ei, et = out
        T, Y = T[:n], Y[:n]
        keep = np.concatenate([[True], np.diff(T) > 0])  # an event at a step end repeats the time
        T, Y = T[keep], Y[keep]
        ok_rows = np.all(np.isfinite(Y), axis=1)
        if not ok_rows.all():
            first_bad = int(np.argmin(ok_rows))
            T, Y = T[:first_bad], Y[:first_bad]
            status = E.NON_FINITE
        t_dep = np.full(nc, np.inf)
        t_cut = np.full(nc, np.inf)
        for k in range(ne):
            kind, idx, te = int(ek[k]), int(ei[k]), float(et[k])
            if kind == E.KIND_CHUTE:
                t_dep[idx] = te
                if self.release_previous_chute and idx > 0:
                    t_cut[idx - 1] = te
        h, lon, lat, V, gam, psi = (Y[:, i] for i in range(N_STATES))
        down, cross = ground_ranges(lat, lon, lat0, lon0, psi0, R)
        planar_states = np.column_stack([V, gam, h, down])
        coefficients = None
        if alpha_v.size:
            al = np.interp(V, alpha_v, alpha_rad)
            st = atmosphere(np.clip(h, -2000.0, None))
            mach = V / np.asarray(st.speed_of_sound_m_s, dtype=float)
            cl, cd = grid_eval_array(np.ascontiguousarray(mach), np.ascontiguousarray(al), grid.mach_knots,
                                     grid.alpha0_rad, grid.dalpha_rad, grid.cl_coef, grid.cd_coef)
            coefficients = (al, cl, cd)
        hist = _history(T, planar_states, m, S, aero, atmosphere,
                        chutes._replace(deploy_time_s=t_dep, cut_time_s=t_cut), self.g0_m_s2, spline, coefficients)
        hist = replace(hist, latitude_rad=lat, longitude_rad=lon, heading_rad=psi, crossrange_m=cross,
                       bank_rad=bank_angle_array(T, V, bank_v, bank_rad, float(t_dep[0]) if nc else math.inf))
        evs = []
        end = "touchdown" if self.terminal_altitude_m == 0 else "terminal_altitude"
        for k in range(ne):
            kind, idx, te = int(ek[k]), int(ei[k]), float(et[k])
            name = {E.KIND_TOUCHDOWN: end, E.KIND_SKIP: "skip_out", E.KIND_MACH: "mach_2"}.get(kind)
            if kind == E.KIND_CHUTE:
                name = f"{ch[idx]['name']}_deploy"
            evs.append(_event_at(name, te, hist))
        pk = _peak_heating(hist)
        if pk is not None:
            evs.append(pk)
        evs.sort(key=lambda e: e.time_s)
        return replace(hist, events=tuple(evs), status=_STATUS[int(status)])

    def footprint_profiles(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """The bank profiles of the footprint family: (node velocities increasing, m/s; bank, rad)."""
        out = []
        vr = self.footprint_reversal_velocity_m_s
        for b in self.footprint_bank_deg:
            br = math.radians(float(b))
            for sgn in (1.0, -1.0):
                out.append((np.array([1.0]), np.array([sgn * br])))
            if vr is not None:
                for sgn in (1.0, -1.0):  # sgn before the reversal (high speed), -sgn after
                    out.append((np.array([float(vr) - 50.0, float(vr) + 50.0]), np.array([-sgn * br, sgn * br])))
        return out

    def _footprint(self, p: SphericalParams, events, ctl, ws, opts, y0, out, ctx: tuple):
        """(landing latitude, longitude (rad) of each member of the footprint family, NaN where a
        member does not touch down; with ``footprint_constraints: every-member`` the members that
        touched down as FlightHistory records, in family order, else None); (None, None, None)
        without a family."""
        profiles = self.footprint_profiles()
        if not profiles:
            return None, None, None
        every = self.footprint_constraints == "every-member"
        lat = np.full(len(profiles), np.nan)
        lon = np.full(len(profiles), np.nan)
        members = []
        for k, (bv, bb) in enumerate(profiles):
            n, ne, status = fly_spherical(p._replace(bank_v_m_s=bv, bank_rad=bb), events, ctl, ws, opts, y0, out)
            if status == E.OK and n > 0:
                lat[k], lon[k] = out.state[n - 1, 2], out.state[n - 1, 1]
                if every:
                    member = self._assemble(out, n, ne, status, bv, bb, ctx)
                    if member.status == "ok":  # (a non-finite state truncates the history and fails it)
                        members.append(member)
        return lat, lon, (tuple(members) if every else None)


@hookimpl
def rvw_trajectory_models():
    yield Component("entry-3dof", Entry3DOF,
                    "3-D entry over a spherical (optionally rotating) Earth: bank and alpha schedules, Soyuz-scaled parachutes")

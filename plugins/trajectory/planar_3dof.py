"""Planar 3-DOF glide to touchdown with an angle-of-attack schedule and drag parachutes.

The paper's eq. (1) (point mass in the descent plane, spherical non-rotating Earth, inverse-square
gravity) plus downrange, integrated by a compiled Dormand-Prince 5(4) kernel with event location
(:mod:`.integrators`) driven through the entry's event sequence (:mod:`.events`), switching to the
L-stable Rosenbrock method RODAS for the stiff descent under the open main canopy. The equations of
motion are :mod:`.dynamics_planar`. Parachute areas scale linearly with vehicle mass from the Soyuz
descent module; the mass model owns the reference mass (``MassBreakdown.parachute_reference_mass_kg``).
"""
from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from rvw_framework import (
    AeroTable,
    AlphaSchedule,
    Component,
    Configurable,
    FlightEvent,
    FlightHistory,
    MassBreakdown,
    Variable,
    hookimpl,
    is_number,
    require,
)

from . import events as E
from . import integrators as ig
from .dynamics_planar import ALTITUDE, N_STATES, PlanarParams, fly_planar
from .parachutes import SOYUZ_PARACHUTES, ChuteSet, chute_cds_array
from .tables import AeroSpline, atmosphere_table, aero_spline, pchip_eval_array

_CHUTE_KEYS = {"name", "deploy_mach", "cd", "area_m2", "fill_time_s", "reefed_fraction", "reefed_time_s"}
_STATUS = {
    E.OK: "ok",
    E.SKIP_OUT: "failed: skip-out (climbed back above the entry altitude)",
    E.TIME_LIMIT: "failed: time limit reached before touchdown",
    E.NON_FINITE: "failed: non-finite state",
    E.MAX_STEPS: "failed: step limit reached before touchdown",
    E.STEP_UNDERFLOW: "failed: step size underflow",
}


class Planar3DOF(Configurable):
    """Planar 3-DOF entry to touchdown (SI units; degrees for ``*_deg`` options).

    Entry state: ``entry_altitude_m`` (120 km), ``entry_velocity_m_s`` (7830 m/s; paper eq. 2) and
    the design variable ``gamma0_deg``. Earth: ``earth_radius_m`` 6371 km, ``g0_m_s2`` 9.80665,
    g = g0 (R/(R+h))^2. Angle of attack: design variable ``alpha_deg`` above ``mach_ramp_high``,
    ``alpha_low_deg`` below ``mach_ramp_low``, linear in Mach between (defaults 6 -> 1.5, 15 deg:
    an assumption, the paper gives only the hypersonic alpha). Parachutes: list of dicts with
    ``name``, ``deploy_mach``, ``cd``, ``area_m2`` (Soyuz reference area), ``fill_time_s`` and
    optional ``reefed_fraction`` / ``reefed_time_s``; areas scale with the vehicle mass over the
    mass model's ``MassBreakdown.parachute_reference_mass_kg`` (study key
    ``mass.parachute_reference_mass_kg``: the mass model sizes and pays for the canopies the
    trajectory flies); deployed in list order as Mach falls through ``deploy_mach``;
    with ``release_previous_chute`` (default False: drag only adds, no drop) the previous canopy is
    cut when the next deploys, as Soyuz does.
    Skip-out: climbing back above ``skip_out_altitude_m`` (default: the entry altitude) fails the flight.
    Numerics: ``rtol`` (relative tolerance), ``max_step_s`` (also the output spacing bound),
    ``time_limit_s``, ``max_steps``; ``stiff_descent`` (default True): once the last parachute is
    fully open (deploy + fill, + reefed time + fill if reefed) the stiff canopy descent is finished
    by the L-stable 4th-order Rosenbrock method RODAS (Hairer & Wanner, Solving ODEs II, IV.7) with
    the same tolerances, step bound and events (touchdown within 1e-8 relative of the explicit
    path, tested); False keeps Dormand-Prince to touchdown. Events: ``mach_2``, ``<name>_deploy``,
    ``peak_heating``
    (max sqrt(rho) V^3), ``touchdown`` (h = 0), ``skip_out``.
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
    ):
        self.entry_altitude_m = entry_altitude_m
        self.entry_velocity_m_s = entry_velocity_m_s
        self.earth_radius_m = earth_radius_m
        self.g0_m_s2 = g0_m_s2
        self.alpha_low_deg = alpha_low_deg
        self.mach_ramp_high = mach_ramp_high
        self.mach_ramp_low = mach_ramp_low
        self.parachutes = parachutes
        self.release_previous_chute = release_previous_chute
        self.alpha_bounds_deg = alpha_bounds_deg
        self.alpha_default_deg = alpha_default_deg
        self.gamma0_bounds_deg = gamma0_bounds_deg
        self.gamma0_default_deg = gamma0_default_deg
        self.rtol = rtol
        self.max_step_s = max_step_s
        self.time_limit_s = time_limit_s
        self.max_steps = max_steps
        self.skip_out_altitude_m = skip_out_altitude_m
        self.stiff_descent = stiff_descent
        require(isinstance(stiff_descent, bool), "stiff_descent", stiff_descent, "true or false")
        require(skip_out_altitude_m is None or (is_number(skip_out_altitude_m) and skip_out_altitude_m >= entry_altitude_m),
                "skip_out_altitude_m", skip_out_altitude_m, "None (the entry altitude) or a height >= entry_altitude_m")
        for name in ("entry_altitude_m", "entry_velocity_m_s", "earth_radius_m", "g0_m_s2",
                     "max_step_s", "time_limit_s"):
            v = getattr(self, name)
            require(is_number(v) and v > 0, name, v, "a positive number")
        require(is_number(rtol) and 1e-13 <= rtol <= 1e-3, "rtol", rtol, "a number in [1e-13, 1e-3]")
        require(isinstance(max_steps, int) and max_steps >= 10, "max_steps", max_steps, "an integer >= 10")
        require(is_number(alpha_low_deg) and -10 <= alpha_low_deg <= 60, "alpha_low_deg", alpha_low_deg, "degrees in [-10, 60]")
        require(is_number(mach_ramp_high) and is_number(mach_ramp_low) and 0 <= mach_ramp_low <= mach_ramp_high,
                "mach_ramp_low", mach_ramp_low, f"a number in [0, mach_ramp_high = {mach_ramp_high}]")
        for name in ("alpha_bounds_deg", "gamma0_bounds_deg"):
            b = getattr(self, name)
            require(isinstance(b, (list, tuple)) and len(b) == 2 and all(is_number(x) for x in b) and b[0] <= b[1],
                    name, b, "[lower, upper] with lower <= upper")
        require(self.gamma0_bounds_deg[1] < 0, "gamma0_bounds_deg", gamma0_bounds_deg, "negative angles (a descent)")
        if self._alpha_default_used():
            require(self.alpha_bounds_deg[0] <= alpha_default_deg <= self.alpha_bounds_deg[1], "alpha_default_deg",
                    alpha_default_deg, f"within alpha_bounds_deg {list(alpha_bounds_deg)}")
        require(self.gamma0_bounds_deg[0] <= gamma0_default_deg <= self.gamma0_bounds_deg[1], "gamma0_default_deg",
                gamma0_default_deg, f"within gamma0_bounds_deg {list(gamma0_bounds_deg)}")
        self._chutes = self._parse_chutes(parachutes)

    def _alpha_default_used(self) -> bool:
        """Whether ``alpha_default_deg`` is some variable's default (a subclass with its own angle
        schedule may not use it, and then need not check it)."""
        return True

    @staticmethod
    def _parse_chutes(chutes: Any) -> list[dict[str, float]]:
        require(isinstance(chutes, (list, tuple)), "parachutes", chutes, "a list of dicts")
        out, last = [], math.inf
        for i, c in enumerate(chutes):
            where = f"parachutes[{i}]"
            require(isinstance(c, Mapping), where, c, "a dict with name, deploy_mach, cd, area_m2, fill_time_s")
            extra = set(c) - _CHUTE_KEYS
            require(not extra, f"{where}", sorted(extra), f"keys among {sorted(_CHUTE_KEYS)}")
            for key in ("deploy_mach", "cd", "area_m2", "fill_time_s"):
                require(key in c and is_number(c[key]) and c[key] > 0, f"{where}.{key}", c.get(key), "a positive number")
            rf = c.get("reefed_fraction", 1.0)
            require(is_number(rf) and 0 < rf <= 1, f"{where}.reefed_fraction", rf, "a number in (0, 1]")
            rt = c.get("reefed_time_s", 0.0)
            require(is_number(rt) and rt >= 0, f"{where}.reefed_time_s", rt, "a number >= 0")
            require(c["deploy_mach"] < last, f"{where}.deploy_mach", c["deploy_mach"],
                    "a Mach number below the previous parachute's (deployed in order)")
            last = c["deploy_mach"]
            name = str(c.get("name", f"chute{i + 1}"))
            out.append({"name": name, "deploy_mach": float(c["deploy_mach"]), "cd": float(c["cd"]),
                        "area_m2": float(c["area_m2"]), "fill_time_s": float(c["fill_time_s"]),
                        "reefed_fraction": float(rf), "reefed_time_s": float(rt)})
        return out

    # -- contract ------------------------------------------------------------------------------
    def variables(self) -> list[Variable]:
        """``alpha_deg`` (hypersonic angle of attack) and ``gamma0_deg`` (entry flight-path angle)."""
        return [
            Variable("alpha_deg", float(self.alpha_bounds_deg[0]), float(self.alpha_bounds_deg[1]),
                     float(self.alpha_default_deg), "deg", "hypersonic angle of attack"),
            self._gamma0_variable(),
        ]

    def _gamma0_variable(self) -> Variable:
        return Variable("gamma0_deg", float(self.gamma0_bounds_deg[0]), float(self.gamma0_bounds_deg[1]),
                        float(self.gamma0_default_deg), "deg", "entry flight-path angle (negative: descending)")

    def _param(self, params: Mapping[str, float], name: str) -> float:
        default = self.alpha_default_deg if name == "alpha_deg" else self.gamma0_default_deg
        return float(params.get(name, default)) if params is not None else float(default)

    def alpha_schedule(self, params: Mapping[str, float]) -> AlphaSchedule:
        return AlphaSchedule(
            alpha_rad=math.radians(self._param(params, "alpha_deg")),
            alpha_low_rad=math.radians(self.alpha_low_deg),
            mach_high=float(self.mach_ramp_high),
            mach_low=float(self.mach_ramp_low),
        )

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
        scale = m / ref  # = mass.parachute_area_scale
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
        mach_events = np.array([2.0])
        p = PlanarParams(m, S, float(self.earth_radius_m), float(self.g0_m_s2), atm, spline, chutes, h_skip, mach_events)
        y0 = np.array([float(self.entry_velocity_m_s), gamma0, float(self.entry_altitude_m), 0.0])
        rtol = float(self.rtol)
        ctl = ig.StepControl(rtol, rtol * np.array([1.0, 1e-3, 1.0, 1.0]), float(self.max_step_s), float(self.time_limit_s))
        opts = E.SequenceOptions(bool(self.release_previous_chute), bool(self.stiff_descent), int(self.max_steps))
        n_buf = int(self.max_steps) + 16
        out = E.FlightBuffers(np.empty(n_buf), np.empty((n_buf, N_STATES)), np.empty(nc + 8, dtype=np.int64),
                              np.empty(nc + 8, dtype=np.int64), np.empty(nc + 8))
        events = E.entry_events(mach_events.size, nc, ALTITUDE)
        n, ne, status = fly_planar(p, events, ctl, ig.make_workspace(N_STATES), opts, y0, out)
        T, Y, ek, ei, et = out
        T, Y = T[:n], Y[:n]
        keep = np.concatenate([[True], np.diff(T) > 0])  # an event at a step end repeats the time
        T, Y = T[keep], Y[keep]
        ok_rows = np.all(np.isfinite(Y), axis=1)
        if not ok_rows.all():
            first_bad = int(np.argmin(ok_rows))
            T, Y = T[:first_bad], Y[:first_bad]
            status = E.NON_FINITE
        events = []
        t_dep = np.full(len(ch), np.inf)
        t_cut = np.full(len(ch), np.inf)
        for k in range(ne):
            kind, idx, te = int(ek[k]), int(ei[k]), float(et[k])
            if kind == E.KIND_CHUTE:
                t_dep[idx] = te
                if self.release_previous_chute and idx > 0:
                    t_cut[idx - 1] = te
        hist = _history(T, Y, m, S, aero, atmosphere, chutes._replace(deploy_time_s=t_dep, cut_time_s=t_cut),
                        self.g0_m_s2, spline)
        for k in range(ne):
            kind, idx, te = int(ek[k]), int(ei[k]), float(et[k])
            name = {E.KIND_TOUCHDOWN: "touchdown", E.KIND_SKIP: "skip_out", E.KIND_MACH: "mach_2"}.get(kind)
            if kind == E.KIND_CHUTE:
                name = f"{ch[idx]['name']}_deploy"
            events.append(_event_at(name, te, hist))
        pk = _peak_heating(hist)
        if pk is not None:
            events.append(pk)
        events.sort(key=lambda e: e.time_s)
        from dataclasses import replace

        return replace(hist, events=tuple(events), status=_STATUS[int(status)])


# -- helpers ---------------------------------------------------------------------------------
def _history(T, Y, m, S, aero, atmosphere, chutes: ChuteSet, g0: float, spline: AeroSpline,
             coefficients: tuple | None = None) -> FlightHistory:
    """The flight's time series from the states (SI); ``chutes`` with the flown deploy / cut times;
    ``coefficients``: (alpha rad, CL, CD) at the states when the model flew its own alpha schedule
    (None: along the table's Mach schedule)."""
    V, gam, h, s = Y[:, 0], Y[:, 1], Y[:, 2], Y[:, 3]
    st = atmosphere(np.clip(h, -2000.0, None))
    rho = np.asarray(st.density_kg_m3, dtype=float)
    a = np.asarray(st.speed_of_sound_m_s, dtype=float)
    mach = V / a
    if coefficients is None:
        CL = pchip_eval_array(mach, spline.mach_knots, spline.cl_coef)
        CD = pchip_eval_array(mach, spline.mach_knots, spline.cd_coef)
        alpha = np.interp(mach, aero.mach, aero.alpha_rad)
    else:
        alpha, CL, CD = coefficients
    q = 0.5 * rho * V**2
    L, D = q * S * CL, q * S * CD
    c = chutes
    Dc = q * chute_cds_array(T, c.cds_m2, c.fill_time_s, c.reefed_fraction, c.reefed_time_s, c.deploy_time_s, c.cut_time_s)
    w = m * g0
    return FlightHistory(
        time_s=T, altitude_m=h, velocity_m_s=V, flight_path_angle_rad=gam, downrange_m=s,
        density_kg_m3=rho, temperature_K=np.asarray(st.temperature_K, dtype=float),
        pressure_Pa=np.asarray(st.pressure_Pa, dtype=float), mach=mach, dynamic_pressure_Pa=q, alpha_rad=alpha,
        normal_load_factor=(L * np.cos(alpha) + D * np.sin(alpha)) / w,
        axial_load_factor=(D * np.cos(alpha) - L * np.sin(alpha)) / w,
        total_load_factor=np.sqrt(L**2 + (D + Dc) ** 2) / w,
        mass_kg=m,
    )


def _event_at(name: str, t: float, hist: FlightHistory) -> FlightEvent:
    i = int(np.argmin(np.abs(hist.time_s - t))) if hist.time_s.size else 0
    if not hist.time_s.size:
        return FlightEvent(name, t, float("nan"), float("nan"), float("nan"))
    return FlightEvent(name, float(t), float(hist.altitude_m[i]), float(hist.velocity_m_s[i]), float(hist.mach[i]))


def _peak_heating(hist: FlightHistory) -> FlightEvent | None:
    """Max of the stagnation heating proxy sqrt(rho) V^3, refined by a parabola through 3 samples."""
    if hist.time_s.size < 3:
        return None
    f = np.sqrt(hist.density_kg_m3) * hist.velocity_m_s**3
    i = int(np.clip(np.nanargmax(f), 1, f.size - 2))
    t3, f3 = hist.time_s[i - 1:i + 2], f[i - 1:i + 2]
    # vertex of the parabola through the three samples (divided differences; unequal spacing)
    d01 = (f3[1] - f3[0]) / (t3[1] - t3[0])
    d12 = (f3[2] - f3[1]) / (t3[2] - t3[1])
    curv = (d12 - d01) / (t3[2] - t3[0])
    tp = 0.5 * (t3[0] + t3[1]) - d01 / (2.0 * curv) if curv < 0 else t3[1]
    tp = float(np.clip(tp, t3[0], t3[2]))
    return FlightEvent("peak_heating", tp + 0.0, float(np.interp(tp, hist.time_s, hist.altitude_m)),
                       float(np.interp(tp, hist.time_s, hist.velocity_m_s)), float(np.interp(tp, hist.time_s, hist.mach)))


def _empty(m: float, status: str) -> FlightHistory:
    e = np.empty(0)
    return FlightHistory(e, e, e, e, e, e, e, e, e, e, e, e, e, e, mass_kg=m, status=status)


@hookimpl
def rvw_trajectory_models():
    yield Component("planar-3dof", Planar3DOF, "Planar 3-DOF glide to touchdown, alpha schedule, Soyuz-scaled drag parachutes")

"""Planar 3-DOF glide to touchdown with an angle-of-attack schedule and drag parachutes.

The paper's eq. (1) (point mass in the descent plane, spherical non-rotating Earth, inverse-square
gravity) plus downrange, integrated by a compiled Dormand-Prince 5(4) kernel with event location
(:mod:`._kernel`), switching to an L-stable Rosenbrock method for the stiff descent under the open
main canopy. Parachute areas scale linearly with vehicle mass from the Soyuz descent module.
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

from . import _kernel as K

#: Soyuz descent-module sequence (physics.md section 4). The paper fixes CD = 0.8 and the deploy
#: Mach numbers 0.8 / 0.25. Drogue area 14 m^2 (ru.wikipedia): with CD = 0.8 it reproduces the
#: reported ~90 m/s drogue descent, whereas the 24-25 m^2 figures would need CD ~ 0.4. Main 1000 m^2
#: (Tekhnodinamika/Rostec): with CD = 0.8 about 7.6 m/s at sea level, close to the 7-7.2 m/s figure;
#: reefed for ~4 s (Rostec). Fill times are assumptions (a few seconds), not sourced values.
SOYUZ_PARACHUTES: tuple[dict[str, Any], ...] = (
    {"name": "drogue", "deploy_mach": 0.8, "cd": 0.8, "area_m2": 14.0, "fill_time_s": 2.0},
    {"name": "main", "deploy_mach": 0.25, "cd": 0.8, "area_m2": 1000.0, "fill_time_s": 4.0,
     "reefed_fraction": 0.1, "reefed_time_s": 4.0},
)
#: Soyuz descent-module mass at parachute deployment, kg (physics.md 4: about 2900-3000 kg, UNVERIFIED).
SOYUZ_MASS_KG = 2900.0
_CHUTE_KEYS = {"name", "deploy_mach", "cd", "area_m2", "fill_time_s", "reefed_fraction", "reefed_time_s"}
_STATUS = {
    K.OK: "ok",
    K.SKIP_OUT: "failed: skip-out (climbed back above the entry altitude)",
    K.TIME_LIMIT: "failed: time limit reached before touchdown",
    K.NON_FINITE: "failed: non-finite state",
    K.MAX_STEPS: "failed: step limit reached before touchdown",
    K.STEP_UNDERFLOW: "failed: step size underflow",
}


class Planar3DOF(Configurable):
    """Planar 3-DOF entry to touchdown (SI units; degrees for ``*_deg`` options).

    Entry state: ``entry_altitude_m`` (120 km), ``entry_velocity_m_s`` (7830 m/s; paper eq. 2) and
    the design variable ``gamma0_deg``. Earth: ``earth_radius_m`` 6371 km, ``g0_m_s2`` 9.80665,
    g = g0 (R/(R+h))^2. Angle of attack: design variable ``alpha_deg`` above ``mach_ramp_high``,
    ``alpha_low_deg`` below ``mach_ramp_low``, linear in Mach between (defaults 6 -> 1.5, 15 deg:
    an assumption, the paper gives only the hypersonic alpha). Parachutes: list of dicts with
    ``name``, ``deploy_mach``, ``cd``, ``area_m2`` (Soyuz reference area), ``fill_time_s`` and
    optional ``reefed_fraction`` / ``reefed_time_s``; areas scale with vehicle mass /
    ``parachute_reference_mass_kg``; deployed in list order as Mach falls through ``deploy_mach``;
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
        parachute_reference_mass_kg: float = SOYUZ_MASS_KG,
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
        self.parachute_reference_mass_kg = parachute_reference_mass_kg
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
                     "parachute_reference_mass_kg", "max_step_s", "time_limit_s"):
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
        require(self.alpha_bounds_deg[0] <= alpha_default_deg <= self.alpha_bounds_deg[1], "alpha_default_deg",
                alpha_default_deg, f"within alpha_bounds_deg {list(alpha_bounds_deg)}")
        require(self.gamma0_bounds_deg[0] <= gamma0_default_deg <= self.gamma0_bounds_deg[1], "gamma0_default_deg",
                gamma0_default_deg, f"within gamma0_bounds_deg {list(gamma0_bounds_deg)}")
        self._chutes = self._parse_chutes(parachutes)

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
            Variable("gamma0_deg", float(self.gamma0_bounds_deg[0]), float(self.gamma0_bounds_deg[1]),
                     float(self.gamma0_default_deg), "deg", "entry flight-path angle (negative: descending)"),
        ]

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
            h0, dh, lnrho, atab = _atm_table(atmosphere, max(self.entry_altitude_m, self.skip_out_altitude_m or 0.0))
        except Exception as exc:  # an atmosphere that cannot be tabulated is a failed flight, not a crash
            return _empty(m, f"failed: atmosphere: {exc}")
        h_skip = float(self.entry_altitude_m if self.skip_out_altitude_m is None else self.skip_out_altitude_m)
        mk, clc, cdc = _aero_pchip(aero)
        if not (np.all(np.isfinite(clc)) and np.all(np.isfinite(cdc))):
            return _empty(m, "failed: non-finite aero coefficients")
        scale = m / self.parachute_reference_mass_kg
        ch = self._chutes
        cds = np.array([c["cd"] * c["area_m2"] * scale for c in ch], dtype=float)
        fill = np.array([c["fill_time_s"] for c in ch], dtype=float)
        rf = np.array([c["reefed_fraction"] for c in ch], dtype=float)
        rt = np.array([c["reefed_time_s"] for c in ch], dtype=float)
        dep = np.array([c["deploy_mach"] for c in ch], dtype=float)
        P = np.array([m, S, float(self.earth_radius_m), float(self.g0_m_s2)])
        y0 = np.array([float(self.entry_velocity_m_s), gamma0, float(self.entry_altitude_m), 0.0])
        rtol = float(self.rtol)
        atol = rtol * np.array([1.0, 1e-3, 1.0, 1.0])
        n_buf = int(self.max_steps) + 16
        T = np.empty(n_buf)
        Y = np.empty((n_buf, 4))
        ek = np.empty(len(ch) + 8, dtype=np.int64)
        ei = np.empty(len(ch) + 8, dtype=np.int64)
        et = np.empty(len(ch) + 8)
        n, ne, status = K.integrate(
            y0, P, h_skip, h0, dh, lnrho, atab, mk, clc, cdc, cds, fill, rf, rt, dep,
            bool(self.release_previous_chute), np.array([2.0]), rtol, atol, float(self.max_step_s),
            float(self.time_limit_s), int(self.max_steps), T, Y, ek, ei, et, K.STIFF_RODAS if self.stiff_descent else K.STIFF_OFF,
        )
        T, Y = T[:n], Y[:n]
        keep = np.concatenate([[True], np.diff(T) > 0])  # an event at a step end repeats the time
        T, Y = T[keep], Y[keep]
        ok_rows = np.all(np.isfinite(Y), axis=1)
        if not ok_rows.all():
            first_bad = int(np.argmin(ok_rows))
            T, Y = T[:first_bad], Y[:first_bad]
            status = K.NON_FINITE
        events = []
        t_dep = np.full(len(ch), np.inf)
        t_cut = np.full(len(ch), np.inf)
        for k in range(ne):
            kind, idx, te = int(ek[k]), int(ei[k]), float(et[k])
            if kind == K.EV_CHUTE:
                t_dep[idx] = te
                if self.release_previous_chute and idx > 0:
                    t_cut[idx - 1] = te
        hist = _history(T, Y, m, S, aero, atmosphere, cds, fill, rf, rt, t_dep, t_cut, self.g0_m_s2, (mk, clc, cdc))
        for k in range(ne):
            kind, idx, te = int(ek[k]), int(ei[k]), float(et[k])
            name = {K.EV_TOUCHDOWN: "touchdown", K.EV_SKIP: "skip_out", K.EV_MACH: "mach_2"}.get(kind)
            if kind == K.EV_CHUTE:
                name = f"{ch[idx]['name']}_deploy"
            events.append(_event_at(name, te, hist))
        pk = _peak_heating(hist)
        if pk is not None:
            events.append(pk)
        events.sort(key=lambda e: e.time_s)
        from dataclasses import replace

        return replace(hist, events=tuple(events), status=_STATUS[int(status)])


# -- helpers ---------------------------------------------------------------------------------
_ATM_CACHE: dict[tuple, tuple] = {}


def _atm_table(atmosphere, h_entry: float) -> tuple[float, float, np.ndarray, np.ndarray]:
    """Uniform table (h0, dh, ln rho, a) from -2 km to entry + 10 km at 50 m; cached per atmosphere options."""
    try:
        key = (type(atmosphere).__qualname__, repr(sorted(atmosphere.options().items())), h_entry)
    except Exception:
        key = None
    if key is not None and key in _ATM_CACHE:
        return _ATM_CACHE[key]
    h0, dh = -2000.0, 50.0
    h = h0 + dh * np.arange(int((h_entry + 10e3 - h0) / dh) + 1)
    s = atmosphere(h)
    lnrho = np.log(np.asarray(s.density_kg_m3, dtype=float))
    a = np.asarray(s.speed_of_sound_m_s, dtype=float)
    if not (np.all(np.isfinite(lnrho)) and np.all(np.isfinite(a)) and np.all(a > 0)):
        raise ValueError("non-finite density or speed of sound between -2 km and the entry altitude")
    out = (h0, dh, np.ascontiguousarray(lnrho), np.ascontiguousarray(a))
    if key is not None:
        if len(_ATM_CACHE) > 16:
            _ATM_CACHE.clear()
        _ATM_CACHE[key] = out
    return out


def _aero_pchip(aero: AeroTable) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """PCHIP (C1, shape-preserving) cubic coefficients of CL(M), CD(M): smooth for the step control."""
    mk = np.asarray(aero.mach, dtype=float)
    cl = np.asarray(aero.CL, dtype=float)
    cd = np.asarray(aero.CD, dtype=float)
    if mk.size == 1:
        return mk, np.array([[0.0], [0.0], [0.0], [cl[0]]]), np.array([[0.0], [0.0], [0.0], [cd[0]]])
    return np.ascontiguousarray(mk), K.pchip_coefficients(mk, cl), K.pchip_coefficients(mk, cd)


def _history(T, Y, m, S, aero, atmosphere, cds, fill, rf, rt, t_dep, t_cut, g0, pchip) -> FlightHistory:
    V, gam, h, s = Y[:, 0], Y[:, 1], Y[:, 2], Y[:, 3]
    st = atmosphere(np.clip(h, -2000.0, None))
    rho = np.asarray(st.density_kg_m3, dtype=float)
    a = np.asarray(st.speed_of_sound_m_s, dtype=float)
    mach = V / a
    mk, clc, cdc = pchip
    CL = K.pchip_eval_array(mach, mk, clc)
    CD = K.pchip_eval_array(mach, mk, cdc)
    alpha = np.interp(mach, aero.mach, aero.alpha_rad)
    q = 0.5 * rho * V**2
    L, D = q * S * CL, q * S * CD
    Dc = q * K.chute_cds_array(T, cds, fill, rf, rt, t_dep, t_cut)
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

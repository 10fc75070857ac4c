"""Independent check of the paper's Table 4 design under the paper's printed equations.

What is taken from the project: only vehicle-level inputs of ``studies/paper.yaml`` evaluated at
``studies/designs/table4_optimum.yaml``: the vehicle mass (``ev.mass_kg``), the aero reference area,
the nose radius (``ev.vehicle.nose_radius_m``, = Table 4 rn = 0.29431 m) and the aero table
CL(M), CD(M), alpha(M) of the aero stage (``ev.aero``: alpha = 41 deg above Mach 6, the study's
alpha ramp below). Everything else is written here, none of the project's trajectory, atmosphere,
heating or root-finding code is called.

Atmosphere: U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), implemented here.
  * 0-86 km: the seven hydrostatic layers, linear in molecular-scale temperature T_M versus
    geopotential H = r0 Z / (r0 + Z); g0 = 9.80665 m/s^2, R* = 8.31432 J/(mol K),
    M0 = 28.9644 g/mol, r0 = 6356.766 km, lapse rates -6.5, 0, +1, +2.8, 0, -2.8, -2 K/km
    (physics.md 1.2); rho = p M0 / (R* T_M), a = sqrt(1.4 R* T_M / M0).
  * 86-120 km: the standard's Table I values as listed in physics.md 1.1 (86, 91, 100, 110, 120 km;
    [VERIFIED] there), ln rho and ln p interpolated by a monotone cubic (PCHIP) in Z. Above 86 km the
    standard does not define a; a = sqrt(1.4 p / rho) is used (physics.md 1.1 note); it only picks
    the Mach number for the aero table, which is flat (CL, CD within 0.1 %) above Mach 20.
  The ``ambiance`` package stops at 81 km (physics.md 1.2), so it cannot cover 81-120 km.

Equations of motion (the paper's eq. 1; planar point mass, spherical non-rotating Earth, the
planetocentric frame taken as inertial; Vinh, Busemann & Culp, *Hypersonic and Planetary Entry
Flight Mechanics*, 1980, ch. 2, with bank angle 0 and Earth rotation 0; the same form as Allen &
Eggers, NACA TR-1381, without the ballistic simplifications), r = R + h:

    dV/dt     = -D/m - g sin(gamma)
    dgamma/dt = [ L/m - g cos(gamma) + V^2 cos(gamma) / r ] / V
    dh/dt     = V sin(gamma)
    ds/dt     = V cos(gamma) R / r                     (downrange over the surface)
    g = mu / r^2,  L = q S CL(M),  D = q S CD(M),  q = rho V^2 / 2,  M = V / a(h).

Earth constants: the paper prints none (eq. 1 has only R_earth). The primary check uses the study's
stated values, R = 6371 km and g0 = 9.80665 m/s^2 at r = R, i.e. mu = g0 R^2 = 3.98040e14 m^3/s^2
(``studies/paper.yaml``: earth_radius_m). physics.md 7.1 lists Betts' (dymos) Earth, R_e =
20,902,900 ft = 6371.204 km and mu = 0.14076539e17 ft^3/s^2 = 3.98601e14 m^3/s^2; the benchmark
(``benchmarks/table4_check.py``) reruns with those as a sensitivity case, and the infeasibility is
asserted for both sets here.

Heating (the paper's eqs. 4-6): q_gw = C rho^0.5 V^3, C = 1.83e-4 rn^-1/2 (1 - cp T_w / (0.5 V^2))
in W/m^2 (physics.md 2.1: Tauber's sphere stagnation point, W/m^2 form). cp is the air's, 1004.5
J/(kg K) (h_w = cp_air T_w; physics.md 2.5 uses the same value; the 628 J/(kg K) of Table 1 is the
tile's). Radiative equilibrium q_gw(T_w) = eps sigma T_w^4, eps = 0.88 (paper Table 1; the value of
``li900`` in plugins/tps/materials.py; physics.md 3 lists RCG coating emittance ~0.85 as UNVERIFIED),
sigma = 5.670374419e-8 W/(m^2 K^4) (CODATA 2018, exact). Solved by our own vectorised bisection
(the residual is strictly decreasing in T_w, bracket [0, min(V^2/(2 cp), (q_cold/(eps sigma))^1/4)])
polished by two Newton steps.

Normal load factor: body-axis normal force over weight, n_z = (L cos(alpha) + D sin(alpha)) / (m g0),
alpha(M) from the aero table (linear in M between the table's nodes).

Integration: scipy solve_ivp DOP853, rtol 1e-10, from 120 km / 7830 m/s (eq. 2) to the drogue
deployment Mach 0.8 (parachute drag is not modelled here; the peak q and n_z must come before it,
which is asserted on the project's flight).

Tolerances (error budget, not fitted):
  * Below 86 km both atmospheres are the same standard with the same constants (agree to ~1e-6);
    above 86 km the Table I interpolation here and the project's diffusion-equation integration
    differ by up to ~1 % in density (ussa1976 itself differs from Table I by 0.8 % at 120 km,
    physics.md 1.2). The lift felt above 86 km is < 3 % of g, so this moves the glide slightly;
    the benchmark measures it (rho above 86 km x 1.01). Integrator: project DP5(4) at rtol 1e-8,
    here DOP853 at 1e-10. Budget for the same-time-grid comparison: 0.1 % on T_w, 0.4 % on q_w
    (q ~ T_w^4 at equilibrium), 0.5 % on peak q and n_z, 0.5 % on states h, V at common times.
  * Time grid: the project heats the flight resampled every ``heating.time_step_s`` = 10 s, so its
    peak is the grid maximum, below the continuous one. Near the peak T_w(t) ~ T_pk - c (t-t_pk)^2/2,
    so the grid loses at most c (5 s)^2 / 2. That bound is computed from our own trajectory
    (finite-difference curvature) and added to the tolerance for the continuous comparison.
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator
from scipy.optimize import minimize_scalar

ROOT = Path(__file__).resolve().parents[3]
STUDY = ROOT / "studies" / "paper.yaml"
DESIGN = ROOT / "studies" / "designs" / "table4_optimum.yaml"

# -- constants -------------------------------------------------------------------------------
G0 = 9.80665                   # m/s^2, standard gravity (US76 and the study's g at r = R)
R_EARTH = 6371.0e3             # m, the study's spherical Earth (paper eq. 1 prints no value)
MU_STUDY = G0 * R_EARTH**2     # 3.98040e14 m^3/s^2
FT = 0.3048
R_BETTS = 20902900.0 * FT      # physics.md 7.1 (Betts / dymos): 6371.204 km
MU_BETTS = 0.14076539e17 * FT**3   # 3.98601e14 m^3/s^2
CP_AIR = 1004.5                # J/(kg K)
SIGMA = 5.670374419e-8         # W/(m^2 K^4)
EPS_LI900 = 0.88               # paper Table 1
TAUBER_STAG_C = 1.83e-4        # W/m^2 form, paper eq. 6 / physics.md 2.1
T_LIM = 1760.0                 # K, paper Table 1 and section 5
T_INNER_LIM = 422.0            # K, paper section 5
H_ENTRY, V_ENTRY = 120.0e3, 7830.0   # paper eq. 2
DEPLOY_MACH = 0.8              # first parachute (paper section 3)
HEATING_END_MACH = 2.0         # paper: thermal integration until Mach <= 2
HEATING_DT = 10.0              # s, studies/paper.yaml heating.time_step_s

# -- U.S. Standard Atmosphere 1976 -------------------------------------------------------------
_RSTAR, _M0, _R0 = 8.31432, 28.9644e-3, 6356.766e3
_HB = np.array([0.0, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3, 84852.0])     # geopotential m
_LB = np.array([-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3])  # K/m
_TB = np.empty(8)
_PB = np.empty(8)
_TB[0], _PB[0] = 288.15, 101325.0
for _i in range(7):
    _dh = _HB[_i + 1] - _HB[_i]
    _TB[_i + 1] = _TB[_i] + _LB[_i] * _dh
    if _LB[_i] == 0.0:
        _PB[_i + 1] = _PB[_i] * math.exp(-G0 * _M0 * _dh / (_RSTAR * _TB[_i]))
    else:
        _PB[_i + 1] = _PB[_i] * (_TB[_i] / _TB[_i + 1]) ** (G0 * _M0 / (_RSTAR * _LB[_i]))
#: Table I above 86 km (physics.md 1.1): Z (m), p (Pa), rho (kg/m^3).
TABLE1_UPPER = np.array([
    [86e3, 0.37338, 6.958e-6],
    [91e3, 0.15381, 2.860e-6],
    [100e3, 3.2011e-2, 5.604e-7],
    [110e3, 7.1042e-3, 9.708e-8],
    [120e3, 2.5382e-3, 2.222e-8],
])


class ScalarPchip:
    """scipy's PchipInterpolator, evaluated for one float by bisect + Horner on its own PPoly
    coefficients (the scipy call costs ~100 us, too slow inside the ODE right-hand side)."""

    def __init__(self, x, y):
        self.pp = PchipInterpolator(x, y)
        self.x = [float(v) for v in self.pp.x]
        self.c = [[float(v) for v in col] for col in self.pp.c.T]   # per interval, highest power first

    def __call__(self, z: float) -> float:
        i = min(max(bisect.bisect_right(self.x, z) - 1, 0), len(self.c) - 1)
        d = z - self.x[i]
        c = self.c[i]
        return ((c[0] * d + c[1]) * d + c[2]) * d + c[3]


_LNP_UP = ScalarPchip(TABLE1_UPPER[:, 0], np.log(TABLE1_UPPER[:, 1]))
_LNR_UP = ScalarPchip(TABLE1_UPPER[:, 0], np.log(TABLE1_UPPER[:, 2]))
_HB_LIST = [float(v) for v in _HB]


def us76(z_m: float, upper_density_factor: float = 1.0) -> tuple[float, float, float]:
    """(p Pa, rho kg/m^3, a m/s) at geometric altitude z_m in [-2 km, 120 km] (scalar)."""
    if z_m <= 86e3:
        h = _R0 * z_m / (_R0 + z_m)
        i = min(max(bisect.bisect_right(_HB_LIST, h) - 1, 0), 6)
        tm = _TB[i] + _LB[i] * (h - _HB[i])
        if _LB[i] == 0.0:
            p = _PB[i] * math.exp(-G0 * _M0 * (h - _HB[i]) / (_RSTAR * _TB[i]))
        else:
            p = _PB[i] * (_TB[i] / tm) ** (G0 * _M0 / (_RSTAR * _LB[i]))
        return p, p * _M0 / (_RSTAR * tm), math.sqrt(1.4 * _RSTAR * tm / _M0)
    z = min(z_m, 120e3 + 10e3)   # PCHIP extrapolates smoothly the few metres a skip could need
    p = math.exp(_LNP_UP(z))
    rho = math.exp(_LNR_UP(z)) * upper_density_factor
    return p, rho, math.sqrt(1.4 * p / rho)


# -- vehicle inputs from the project -----------------------------------------------------------
@dataclass(frozen=True)
class VehicleInputs:
    mass_kg: float
    area_m2: float
    nose_radius_m: float
    mach: np.ndarray
    CL: np.ndarray
    CD: np.ndarray
    alpha_rad: np.ndarray


def vehicle_inputs(ev) -> VehicleInputs:
    a = ev.aero
    return VehicleInputs(float(ev.mass_kg), float(a.reference_area_m2), float(ev.vehicle.nose_radius_m),
                         np.asarray(a.mach, float), np.asarray(a.CL, float), np.asarray(a.CD, float),
                         np.asarray(a.alpha_rad, float))


# -- heating -----------------------------------------------------------------------------------
def tauber_cold_wall(rho, V, rn):
    """q_cold = 1.83e-4 rn^-1/2 rho^1/2 V^3 (W/m^2); the hot-wall factor is applied separately."""
    return TAUBER_STAG_C / np.sqrt(rn) * np.sqrt(rho) * np.asarray(V) ** 3


def radiative_equilibrium(q_cold, V, eps=EPS_LI900, iterations=80):
    """T_w solving q_cold (1 - cp T_w / (V^2/2)) = eps sigma T_w^4 (vectorised bisection + Newton)."""
    q_cold = np.atleast_1d(np.asarray(q_cold, float))
    b = CP_AIR / (0.5 * np.atleast_1d(np.asarray(V, float)) ** 2)

    def f(T):
        return q_cold * (1.0 - b * T) - eps * SIGMA * T**4

    lo = np.zeros_like(q_cold)
    hi = np.minimum(1.0 / b, (q_cold / (eps * SIGMA)) ** 0.25)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        pos = f(mid) > 0.0
        lo = np.where(pos, mid, lo)
        hi = np.where(pos, hi, mid)
    T = 0.5 * (lo + hi)
    for _ in range(2):
        T = T - f(T) / (-q_cold * b - 4.0 * eps * SIGMA * T**3)
    return T, q_cold * (1.0 - b * T)


# -- trajectory --------------------------------------------------------------------------------
@dataclass
class Trajectory:
    sol: object
    t_end: float
    t_mach2: float
    veh: VehicleInputs
    mu: float
    R: float
    upper_density_factor: float

    def states(self, t):
        y = self.sol.sol(np.atleast_1d(t))
        return y[0], y[1], y[2], y[3]   # h, V, gamma, s

    def flow(self, t):
        h, V, gam, s = self.states(t)
        atm = np.array([us76(float(z), self.upper_density_factor) for z in h])
        rho, a = atm[:, 1], atm[:, 2]
        mach = V / a
        q = 0.5 * rho * V**2
        cl = PchipInterpolator(self.veh.mach, self.veh.CL)(np.clip(mach, self.veh.mach[0], self.veh.mach[-1]))
        cd = PchipInterpolator(self.veh.mach, self.veh.CD)(np.clip(mach, self.veh.mach[0], self.veh.mach[-1]))
        alpha = np.interp(mach, self.veh.mach, self.veh.alpha_rad)
        L, D = q * self.veh.area_m2 * cl, q * self.veh.area_m2 * cd
        nz = (L * np.cos(alpha) + D * np.sin(alpha)) / (self.veh.mass_kg * G0)
        return dict(h=h, V=V, gamma=gam, s=s, rho=rho, mach=mach, q=q, nz=nz)

    def wall(self, t):
        f = self.flow(t)
        T, qw = radiative_equilibrium(tauber_cold_wall(f["rho"], f["V"], self.veh.nose_radius_m), f["V"])
        return T, qw


def fly(veh: VehicleInputs, gamma0_deg: float, mu: float = MU_STUDY, R: float = R_EARTH,
        upper_density_factor: float = 1.0) -> Trajectory:
    m, S = veh.mass_kg, veh.area_m2
    cl_i = ScalarPchip(veh.mach, veh.CL)
    cd_i = ScalarPchip(veh.mach, veh.CD)
    m_lo, m_hi = veh.mach[0], veh.mach[-1]

    def mach_of(y):
        return y[1] / us76(y[0], upper_density_factor)[2]

    def rhs(t, y):
        h, V, gam, _ = y
        _, rho, a = us76(h, upper_density_factor)
        M = min(max(V / a, m_lo), m_hi)
        qS_m = 0.5 * rho * V * V * S / m
        r = R + h
        g = mu / (r * r)
        return [V * math.sin(gam),
                -qS_m * cd_i(M) - g * math.sin(gam),
                (qS_m * cl_i(M) - g * math.cos(gam) + V * V * math.cos(gam) / r) / V,
                V * math.cos(gam) * R / r]

    def deploy(t, y):
        return mach_of(y) - DEPLOY_MACH
    deploy.terminal, deploy.direction = True, -1

    def ground(t, y):
        return y[0]
    ground.terminal, ground.direction = True, -1

    def mach2(t, y):
        return mach_of(y) - HEATING_END_MACH
    mach2.direction = -1

    y0 = [H_ENTRY, V_ENTRY, math.radians(gamma0_deg), 0.0]
    sol = solve_ivp(rhs, (0.0, 20000.0), y0, method="DOP853", rtol=1e-10, atol=[1e-6, 1e-7, 1e-12, 1e-6],
                    dense_output=True, events=(deploy, ground, mach2))
    assert sol.status == 1 and sol.t_events[0].size == 1, f"no drogue-deploy event: {sol.message}"
    return Trajectory(sol, float(sol.t_events[0][0]), float(sol.t_events[2][0]), veh, mu, R, upper_density_factor)


def _peak(fun, t_grid):
    """Continuous maximum of fun(t) (array -> array): grid maximum refined by a bounded search."""
    v = fun(t_grid)
    i = int(np.argmax(v))
    lo, hi = t_grid[max(i - 1, 0)], t_grid[min(i + 1, t_grid.size - 1)]
    r = minimize_scalar(lambda t: -float(fun(np.array([t]))[0]), bounds=(lo, hi), method="bounded",
                        options={"xatol": 1e-6})
    return float(r.x), float(-r.fun)


def independent_results(veh: VehicleInputs, gamma0_deg: float, **kw) -> dict:
    """Peaks of the independent model: continuous and on the project's 10-s heating grid."""
    tr = fly(veh, gamma0_deg, **kw)
    t_heat = np.arange(0.0, tr.t_mach2, 0.5)
    t_pk, T_pk = _peak(lambda t: tr.wall(t)[0], t_heat)
    _, q_pk = _peak(lambda t: tr.wall(t)[1], t_heat)
    f_pk = tr.flow(np.array([t_pk]))
    # cold-wall proxy sqrt(rho) V^3 peak: the project's ``peak_heating`` event definition
    t_sq, _ = _peak(lambda t: (lambda f: np.sqrt(f["rho"]) * f["V"] ** 3)(tr.flow(t)), t_heat)
    h_sq = float(tr.flow(np.array([t_sq]))["h"][0])
    # curvature of T_w at the peak -> what a 10-s grid can lose (max offset 5 s)
    d = 2.0
    Tm, T0, Tp = tr.wall(np.array([t_pk - d, t_pk, t_pk + d]))[0]
    curv = -(Tp - 2 * T0 + Tm) / d**2
    grid_loss_T = 0.5 * curv * (0.5 * HEATING_DT) ** 2
    grid = np.arange(0.0, tr.t_mach2, HEATING_DT)  # 10-s steps, the last one shorter: ends at Mach 2
    grid = np.append(grid, tr.t_mach2) if tr.t_mach2 - grid[-1] > 1e-9 * HEATING_DT else grid
    Tg, qg = tr.wall(grid)
    t_dense = np.arange(0.0, tr.t_end, 0.25)
    t_q, q_max = _peak(lambda t: tr.flow(t)["q"], t_dense)
    t_n, nz_max = _peak(lambda t: tr.flow(t)["nz"], t_dense)
    return dict(traj=tr, T_wall_peak=T_pk, q_stag_peak=q_pk, t_T_peak=t_pk, h_T_peak=float(f_pk["h"][0]),
                t_sqrt_rho_V3_peak=t_sq, h_sqrt_rho_V3_peak=h_sq, grid_loss_T=grid_loss_T,
                T_wall_peak_grid=float(Tg.max()), q_stag_peak_grid=float(qg.max()), grid=grid,
                q_max=q_max, t_q_max=t_q, nz_max=nz_max, t_nz_max=t_n,
                t_mach2=tr.t_mach2, t_deploy=tr.t_end)


# -- the project side --------------------------------------------------------------------------
def project_evaluation(gamma0_deg: float):
    import yaml

    import rvw_framework as rvw
    study = rvw.load_study(str(STUDY))
    design = yaml.safe_load(DESIGN.read_text())
    design["gamma0_deg"] = gamma0_deg
    return study.evaluate(design)


def project_results(ev) -> dict:
    th, he, fl = ev.thermal, ev.heating, ev.flight
    stag = np.asarray(he.region) == 0
    ev_pk = next(e for e in fl.events if e.name == "peak_heating")
    t_dep = next(e for e in fl.events if e.name == "drogue_deploy").time_s
    iq, inz = int(np.argmax(fl.dynamic_pressure_Pa)), int(np.argmax(fl.normal_load_factor))
    return dict(T_wall_peak=float(np.max(th.max_wall_temperature_K)),
                # windward panels near the nose are capped at the stagnation value (nose_treatment
                # "cap"), so they tie with it; no panel may exceed the stagnation-region peak
                T_stag_region_peak=float(np.max(np.asarray(th.max_wall_temperature_K)[stag])),
                q_stag_peak=float(np.max(np.asarray(he.heat_flux_W_m2)[:, stag])),
                heating_times=np.asarray(th.times_s, float),
                t_peak_heating=float(ev_pk.time_s), h_peak_heating=float(ev_pk.altitude_m),
                q_max=float(fl.dynamic_pressure_Pa[iq]), t_q_max=float(fl.time_s[iq]),
                nz_max=float(fl.normal_load_factor[inz]), t_nz_max=float(fl.time_s[inz]), t_deploy=float(t_dep),
                inner_max=float(np.max(th.max_inner_temperature_K)),
                n_inner_over=int(np.sum(th.max_inner_temperature_K > T_INNER_LIM)),
                n_outer_over=int(np.sum(th.max_wall_temperature_K > T_LIM)),
                n_panels=int(np.size(th.max_wall_temperature_K)))


# -- tests -------------------------------------------------------------------------------------
GAMMAS = (-1.5, -0.5)
TOL_T, TOL_QW, TOL_FLIGHT, TOL_STATE = 1e-3, 4e-3, 5e-3, 5e-3


@pytest.fixture(scope="module")
def cases():
    out = {}
    for g in GAMMAS:
        ev = project_evaluation(g)
        assert ev.status == "ok" and ev.flight.status == "ok", ev.status
        out[g] = (ev, independent_results(vehicle_inputs(ev), g), project_results(ev))
    return out


def test_own_atmosphere_reproduces_table1():
    """The atmosphere written here against the 1976 Table I values of physics.md 1.1."""
    table = [(11e3, 22699.9, 0.364801, 295.154), (20e3, 5529.30, 0.0889098, 295.069),
             (32e3, 889.061, 1.35551e-2, 303.025), (47e3, 115.850, 1.49651e-3, 329.210),
             (51e3, 70.4576, 9.06897e-4, 329.799), (71e3, 4.47952, 7.19646e-5, 295.203),
             (86e3, 0.37338, 6.958e-6, 274.096)]
    for z, p, rho, a in table:
        pp, rr, aa = us76(z)
        assert pp == pytest.approx(p, rel=2e-5) and rr == pytest.approx(rho, rel=2e-4)
        assert aa == pytest.approx(a, rel=1e-5)
    for z, p, rho in TABLE1_UPPER:
        assert us76(z + 1e-9)[1] == pytest.approx(rho, rel=1e-9)
    # the interpolation between Table I nodes: leave 91 km out and predict it (error estimate)
    sub = TABLE1_UPPER[[0, 2, 3, 4]]
    pred = math.exp(float(PchipInterpolator(sub[:, 0], np.log(sub[:, 2]))(91e3)))
    assert pred == pytest.approx(2.860e-6, rel=0.03)


def test_own_radiative_equilibrium_root():
    T, qw = radiative_equilibrium(np.array([1.0e6, 2.0e5]), np.array([7000.0, 5000.0]))
    assert np.allclose(qw, EPS_LI900 * SIGMA * T**4, rtol=1e-12)
    # physics.md 2.1 worked value: rho 1e-4, V 7000 m/s, rn 1 m, cold wall -> 6.27690e5 W/m^2
    assert tauber_cold_wall(1e-4, 7000.0, 1.0) == pytest.approx(6.27690e5, rel=1e-5)


@pytest.mark.parametrize("gamma0", GAMMAS)
def test_trajectory_states_agree(cases, gamma0):
    """h(t), V(t) of the independent integration at the project's output times (before deployment)."""
    ev, ind, _ = cases[gamma0]
    fl = ev.flight
    t = np.asarray(fl.time_s)
    keep = t < min(ind["t_deploy"], next(e.time_s for e in fl.events if e.name == "drogue_deploy")) - 1.0
    h, V, gam, s = ind["traj"].states(t[keep])
    assert np.max(np.abs(h - fl.altitude_m[keep]) / np.maximum(fl.altitude_m[keep], 1e3)) < TOL_STATE
    assert np.max(np.abs(V - fl.velocity_m_s[keep]) / fl.velocity_m_s[keep]) < TOL_STATE


@pytest.mark.parametrize("gamma0", GAMMAS)
def test_peak_stagnation_heating_agrees(cases, gamma0):
    ev, ind, prj = cases[gamma0]
    assert prj["T_wall_peak"] == pytest.approx(prj["T_stag_region_peak"], rel=1e-12)
    # same 10-s grid as the project's heating stage
    assert np.allclose(ind["grid"], prj["heating_times"], atol=1e-9)
    assert prj["T_wall_peak"] == pytest.approx(ind["T_wall_peak_grid"], rel=TOL_T)
    assert prj["q_stag_peak"] == pytest.approx(ind["q_stag_peak_grid"], rel=TOL_QW)
    # continuous peak: the grid can only lose, by at most the curvature bound
    assert ind["T_wall_peak_grid"] <= ind["T_wall_peak"] + 1e-9
    assert ind["T_wall_peak"] - ind["T_wall_peak_grid"] <= ind["grid_loss_T"] * 1.05 + 1e-6
    assert abs(prj["T_wall_peak"] - ind["T_wall_peak"]) <= TOL_T * ind["T_wall_peak"] + ind["grid_loss_T"]


@pytest.mark.parametrize("gamma0", GAMMAS)
def test_flight_peaks_agree(cases, gamma0):
    ev, ind, prj = cases[gamma0]
    # the project's peaks come before the drogue, so a parachute-free integration covers them
    assert prj["t_q_max"] < prj["t_deploy"] and prj["t_nz_max"] < prj["t_deploy"]
    assert prj["q_max"] == pytest.approx(ind["q_max"], rel=TOL_FLIGHT)
    assert prj["nz_max"] == pytest.approx(ind["nz_max"], rel=TOL_FLIGHT)
    assert prj["t_q_max"] == pytest.approx(ind["t_q_max"], abs=10.0)
    assert prj["t_nz_max"] == pytest.approx(ind["t_nz_max"], abs=10.0)
    # peak heating event (max sqrt(rho) V^3): time within 2 s, altitude within 200 m
    assert prj["t_peak_heating"] == pytest.approx(ind["t_sqrt_rho_V3_peak"], abs=2.0)
    assert prj["h_peak_heating"] == pytest.approx(ind["h_sqrt_rho_V3_peak"], abs=200.0)


@pytest.mark.parametrize("gamma0", GAMMAS)
def test_table4_is_infeasible_under_printed_equations(cases, gamma0):
    ev, ind, prj = cases[gamma0]
    assert ind["T_wall_peak"] > T_LIM and prj["T_wall_peak"] > T_LIM
    # still infeasible with physics.md's (Betts) Earth constants
    alt = independent_results(vehicle_inputs(ev), gamma0, mu=MU_BETTS, R=R_BETTS)
    assert alt["T_wall_peak"] > T_LIM

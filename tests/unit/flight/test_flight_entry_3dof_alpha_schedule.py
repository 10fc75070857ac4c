"""entry-3dof's angle-of-attack schedule in speed, its terminal altitude, the aero stage's Mach x
alpha grid and the terminal-condition quantities: options, errors naming the field, and the grid."""
import math

import numpy as np
import pytest

import rvw_framework as rvw
from rvw_framework import MassBreakdown, OptionError
from rvw_framework.evaluation.pipeline import aero_table

POLY = {"CL": [-0.20704, 0.029244], "CD": [0.07854, -0.61592e-2, 0.621408e-3]}


def _entry(**kw):
    base = dict(entry_altitude_m=79248.0, entry_velocity_m_s=7802.88, parachutes=[], skip_out_altitude_m=100e3,
                gamma0_default_deg=-1.0, alpha_node_velocities_m_s=[7000.0, 3000.0, 1000.0],
                alpha_bounds_deg=[10.0, 30.0], alpha_default_deg=20.0, alpha_nodes_default_deg=17.0, terminal_altitude_m=24384.0)
    base.update(kw)
    return rvw.create("trajectory", "entry-3dof", **base)


def test_alpha_nodes_are_the_design_variables():
    tr = _entry()
    names = [v.name for v in tr.variables()]
    assert names[:3] == ["alpha_1_deg", "alpha_2_deg", "alpha_3_deg"] and "alpha_deg" not in names
    v = {x.name: x for x in tr.variables()}
    assert (v["alpha_2_deg"].lower, v["alpha_2_deg"].upper, v["alpha_2_deg"].default) == (10.0, 30.0, 17.0)
    sched = tr.alpha_schedule({"alpha_1_deg": 20.0})
    assert sched.alpha_rad == pytest.approx(math.radians(20.0))  # the highest-speed node
    grid = np.degrees(sched.alpha_grid_rad)
    assert grid[0] == pytest.approx(10.0) and grid[-1] == pytest.approx(30.0) and np.allclose(np.diff(grid), 1.0)
    # without nodes: planar-3dof's alpha_deg and no grid
    plain = rvw.create("trajectory", "entry-3dof")
    assert "alpha_deg" in [x.name for x in plain.variables()] and plain.alpha_schedule({}).alpha_grid_rad is None


@pytest.mark.parametrize("key, value", [
    ("alpha_node_velocities_m_s", [7000.0, 7000.0]),
    ("alpha_node_velocities_m_s", [-1.0]),
    ("alpha_node_velocities_m_s", []),
    ("alpha_nodes_default_deg", 35.0),
    ("alpha_nodes_default_deg", [17.0, 18.0]),
    ("terminal_altitude_m", -5.0),
    ("terminal_altitude_m", 90000.0),
    ("alpha_grid_step_deg", 0.0),
])
def test_bad_options_name_the_field(key, value):
    with pytest.raises(OptionError, match=key):
        _entry(**{key: value})


def test_aero_stage_tabulates_the_grid_and_the_flight_ends_at_the_terminal_altitude():
    tr = _entry()
    aero = rvw.create("aero", "tabulated", polynomial=POLY, reference_area_m2=249.909, mach_grid=[0.0, 10.0, 30.0])
    design = {"alpha_1_deg": 18.0, "alpha_2_deg": 22.5, "alpha_3_deg": 12.25, "bank_1_deg": -40.0}
    tab = aero_table(aero, None, tr.alpha_schedule(design))
    assert tab.CL_grid.shape == tab.CD_grid.shape == (3, 21)
    a = np.degrees(tab.alpha_grid_rad)
    np.testing.assert_allclose(tab.CL_grid[1], POLY["CL"][0] + POLY["CL"][1] * a)
    atm = rvw.create("atmosphere", "exponential", density0_kg_m3=1.2255708, scale_height_m=7254.24)
    f = tr.fly(None, MassBreakdown({"orbiter": 92079.39}), tab, atm, design)
    assert f.status == "ok"
    assert f.altitude_m[-1] == pytest.approx(24384.0, abs=1e-6) and f.altitude_m.min() >= 24384.0 - 1e-6
    assert f.event("terminal_altitude") is not None and f.event("touchdown") is None
    # the flown alpha and coefficients are the schedule's (the fit, exactly)
    al = np.degrees(f.alpha_rad)
    np.testing.assert_allclose(al, np.interp(f.velocity_m_s, [1000.0, 3000.0, 7000.0], [12.25, 22.5, 18.0]), atol=1e-9)
    L = f.dynamic_pressure_Pa * 249.909 * (POLY["CL"][0] + POLY["CL"][1] * al)
    D = f.dynamic_pressure_Pa * 249.909 * np.polynomial.polynomial.polyval(al, POLY["CD"])
    np.testing.assert_allclose(f.total_load_factor, np.hypot(L, D) / (92079.39 * 9.80665), rtol=1e-9)
    # a node outside the grid (bounds widened by a study's design: section) fails with the reason
    bad = tr.fly(None, MassBreakdown({"orbiter": 92079.39}), tab, atm, {**design, "alpha_2_deg": 31.0})
    assert bad.status.startswith("failed: alpha nodes") and "alpha_bounds_deg" in bad.status
    # a table without the grid (an aero stage that ignored the schedule's request) fails, too
    plain = aero.table(None, tr.alpha_schedule(design))
    assert tr.fly(None, MassBreakdown({"orbiter": 92079.39}), plain, atm, design).status.startswith(
        "failed: alpha schedule")


def test_perturbed_aero_scales_the_grid():
    from rvw_framework.uncertainty.perturbation import Perturbation

    tr = _entry()
    aero = rvw.create("aero", "tabulated", polynomial=POLY, reference_area_m2=249.909, mach_grid=[0.0])
    tab = aero_table(aero, None, tr.alpha_schedule({}))
    p = Perturbation.__new__(Perturbation)
    object.__setattr__(p, "cl_factor", 1.1)
    object.__setattr__(p, "cd_factor", 0.9)
    out = Perturbation.aero(p, tab)
    np.testing.assert_allclose(out.CL_grid, 1.1 * tab.CL_grid)
    np.testing.assert_allclose(out.CD_grid, 0.9 * tab.CD_grid)


def test_terminal_condition_quantities():
    from rvw_framework.evaluation.quantities import StageResults
    from rvw_framework.model import FlightHistory

    e = np.array([0.0, 1.0])
    f = FlightHistory(e, e, np.array([7800.0, 770.0]), np.radians([-1.0, -5.2]), e, e, e, e, e, e, e, e, e, e,
                      mass_kg=1.0)
    r = StageResults({}, flight=f)
    assert rvw.create("quantity", "final_velocity_error", target_m_s=762.0).value(r) == pytest.approx(8.0)
    assert rvw.create("quantity", "final_flight_path_angle_error", target_deg=-5.0).value(r) == pytest.approx(0.2)
    with pytest.raises(OptionError, match="target_m_s"):
        rvw.create("quantity", "final_velocity_error", target_m_s=-1.0)
    with pytest.raises(OptionError, match="target_deg"):
        rvw.create("quantity", "final_flight_path_angle_error", target_deg=95.0)


def test_alpha_default_is_not_checked_when_the_nodes_have_their_own_default():
    """With alpha nodes and alpha_nodes_default_deg, alpha_default_deg is unused, so its planar-3dof
    default (40 deg) outside narrower bounds is no error; it is still checked when it is the nodes'
    default."""
    tr = _entry(alpha_default_deg=40.0)  # bounds [10, 30], nodes default 17
    assert {v.name: v.default for v in tr.variables()}["alpha_1_deg"] == 17.0
    with pytest.raises(OptionError, match="alpha_default_deg"):
        _entry(alpha_default_deg=40.0, alpha_nodes_default_deg=None)
    with pytest.raises(OptionError, match="alpha_default_deg"):
        rvw.create("trajectory", "planar-3dof", alpha_bounds_deg=[10.0, 30.0])  # alpha_deg's default

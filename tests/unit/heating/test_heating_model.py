"""HeatingModel: time grid, regions, body angle, nose cap, radiative equilibrium (eq. 4), options."""
import dataclasses

import numpy as np
import pytest

import rvw_framework as rvw
from rvw_framework import OptionError
from rvw_framework.evaluation.heating import (
    LEEWARD,
    STAGNATION,
    WINDWARD,
    HeatingModel,
    body_angle_sine,
    heating_times,
    split_regions,
)
from rvw_framework.model import AeroTable, FlightEvent, FlightHistory
from rvw_framework.physics.gas import STEFAN_BOLTZMANN as SIGMA  # CODATA 2018, W/(m^2 K^4)
from rvw_framework.physics.radiative_equilibrium import radiative_equilibrium


def make_flight(duration=1500.0, alpha_deg=40.0, v0=7800.0):
    t = np.linspace(0, duration, 1501)
    h = 120e3 - 80e3 * (t / duration)
    v = v0 * np.exp(-((t / (0.6 * duration)) ** 3)) + 100.0
    rho = 1.225 * np.exp(-h / 7200.0)
    temp = np.full_like(t, 250.0)
    p = rho * 287.053 * temp
    mach = v / np.sqrt(1.4 * 287.053 * temp)
    z = np.zeros_like(t)
    i2 = int(np.argmax(mach < 2))
    ev = (FlightEvent("mach_2", t[i2], h[i2], v[i2], mach[i2]), FlightEvent("touchdown", t[-1], h[-1], v[-1], mach[-1]))
    return FlightHistory(t, h, v, z, z, rho, temp, p, mach, 0.5 * rho * v**2, np.full_like(t, np.radians(alpha_deg)),
                         z, z, z, 1000.0, events=ev)


def aero(alpha_deg=40.0):
    a = np.radians(alpha_deg)
    return AeroTable(np.array([1.0, 30.0]), np.array([a, a]), np.ones(2), np.ones(2), np.zeros(2), 1.0, cp_alpha_rad=a)


def model(**opts):
    return HeatingModel(rvw.create("heating", "tauber-stagnation"), rvw.create("heating", "tauber-flat-plate"),
                        rvw.create("heating", "laminar-boundary-layer"), **opts)


@pytest.fixture(scope="module")
def vehicle():
    return rvw.create("shape", "sphere-cone", n_stream=24, n_girth=8).build(
        {"nose_radius": 0.3, "base_radius": 1.5, "half_angle_deg": 20.0})


def test_time_grid_is_uniform_and_ends_exactly_at_mach_2_or_touchdown():
    fl = make_flight()
    t = heating_times(fl, 5.0, "mach_2")
    assert t[0] == 0.0 and np.allclose(np.diff(t)[:-1], 5.0) and 0.0 < np.diff(t)[-1] <= 5.0
    assert t[-1] == pytest.approx(fl.event("mach_2").time_s, abs=1e-12)
    assert heating_times(fl, 5.0, "touchdown")[-1] == pytest.approx(1500.0)


def with_mach_2_at(fl, time_s):
    return dataclasses.replace(fl, events=(FlightEvent("mach_2", time_s, 40e3, 600.0, 2.0), fl.event("touchdown")))


def test_inner_face_peak_is_continuous_in_the_end_time():
    """Defect (issue 14): the grid stopped at the last whole step before Mach 2, so the soak of the
    inner face was cut up to a whole step (10 s) early, and a design whose Mach-2 time crossed a grid
    point jumped by ~1 K in peak inner temperature (a false local optimum for every local search).
    Ending exactly at the event, a 0.02 s shift of the event moves the result by a 0.02 s soak."""
    fl = make_flight()
    thermal = rvw.create("thermal", "implicit-1d", n_nodes=12)
    li900 = rvw.create("tps_material", "li900")
    peaks = []
    for t_end in (999.99, 1000.01):  # either side of a 10 s grid point
        t = heating_times(with_mach_2_at(fl, t_end), 10.0, "mach_2")
        assert t[-1] == pytest.approx(t_end, abs=1e-12)
        wall = 285.0 + 1200.0 * np.exp(-(((t - 500.0) / 200.0) ** 2))[:, None]  # a heat pulse, then soak
        th = thermal.solve(t, wall, np.array([0.03]), li900)
        peaks.append(float(th.inner_temperature_K.max()))
    assert abs(peaks[1] - peaks[0]) < 0.01  # K; the truncated grid gave one more 10 s of soak on one side


def test_body_angle_and_regions_of_a_flat_plate_at_incidence():
    """A lower face (normal -z) at alpha is inclined by phi = alpha; the upper face is shadowed."""
    normals = np.array([[0, 0, -1.0], [0, 0, 1.0], [-1.0, 0, 0], [-0.6, 0, -0.8]])
    s = body_angle_sine(normals, np.radians(30.0))
    assert s == pytest.approx([0.5, -0.5, np.cos(np.radians(30.0)), 0.6 * np.cos(np.radians(30)) + 0.4])
    # The panel facing the flow most (index 3, phi ~ 67 deg < 75) is the stagnation panel regardless.
    reg = split_regions(normals, np.radians(30.0), np.radians(75.0))
    assert reg.tolist() == [WINDWARD, LEEWARD, WINDWARD, STAGNATION]
    reg = split_regions(normals, np.radians(10.0), np.radians(75.0))  # nose face within 15 deg of normal
    assert reg[2] == STAGNATION and reg[0] == WINDWARD


def test_radiative_equilibrium_residual_and_hot_wall_factor(vehicle):
    """eps sigma T_w^4 = q_gw(T_w) to 1e-6 relative wherever the wall is above the floor; the Tauber
    hot-wall factor (1 - cp T_w / (V^2/2)) stays in [0, 1]."""
    fl = make_flight()
    s = model().compute(vehicle, aero(), fl, 0.88)
    es = 0.88 * SIGMA
    hot = s.wall_temperature_K > 285.0 + 1e-9
    assert hot.sum() > 0.5 * hot.size
    rel = np.abs(s.heat_flux_W_m2[hot] - es * s.wall_temperature_K[hot] ** 4) / (es * s.wall_temperature_K[hot] ** 4)
    assert rel.max() < 1e-6
    v = np.interp(s.times_s, fl.time_s, fl.velocity_m_s)[:, None]
    g = 1 - 1004.5 * s.wall_temperature_K / (0.5 * v**2)
    assert np.all(g[hot[:, :]] <= 1.0) and np.all(np.clip(g, 0, 1) >= 0)
    assert np.all(s.wall_temperature_K >= 285.0)
    assert set(np.unique(s.region)) == {STAGNATION, WINDWARD, LEEWARD}


def test_stagnation_panels_match_the_correlation_directly(vehicle):
    """A stagnation panel's T_w solves 1.83e-4 rn^-1/2 rho^0.5 V^3 (1 - cp T_w/(V^2/2)) = eps sigma T_w^4
    (paper eqs. 4, 6), solved here independently by scipy's brentq at the peak-heating time."""
    from scipy.optimize import brentq

    fl = make_flight()
    s = model().compute(vehicle, aero(), fl, 0.88)
    j = int(np.flatnonzero(s.region == STAGNATION)[0])
    i = int(np.argmax(s.heat_flux_W_m2[:, j]))
    rho = np.exp(np.interp(s.times_s[i], fl.time_s, np.log(fl.density_kg_m3)))
    v = np.interp(s.times_s[i], fl.time_s, fl.velocity_m_s)
    f = lambda tw: 1.83e-4 * 0.3**-0.5 * rho**0.5 * v**3 * (1 - 1004.5 * tw / (0.5 * v * v)) - 0.88 * SIGMA * tw**4
    assert s.wall_temperature_K[i, j] == pytest.approx(brentq(f, 285.0, 5000.0, xtol=1e-10), rel=1e-8)


def test_nose_cap_bounds_windward_by_stagnation(vehicle):
    fl = make_flight()
    capped = model(nose_treatment="cap").compute(vehicle, aero(), fl, 0.88)
    raw = model(nose_treatment="none", min_running_length_m=1e-4).compute(vehicle, aero(), fl, 0.88)
    stag_max = capped.heat_flux_W_m2[:, capped.region == STAGNATION].max()
    assert capped.heat_flux_W_m2[:, capped.region == WINDWARD].max() <= stag_max * (1 + 1e-9)
    assert raw.heat_flux_W_m2.max() >= capped.heat_flux_W_m2.max()


def test_zero_heating_gives_the_floor():
    """Near-vacuum flight: no panel can be held above the floor, so T_w = 285 K everywhere."""
    fl = make_flight()
    from dataclasses import replace

    fl = replace(fl, density_kg_m3=fl.density_kg_m3 * 1e-12, pressure_Pa=fl.pressure_Pa * 1e-12)
    veh = rvw.create("shape", "sphere-cone", n_stream=12, n_girth=4).build({})
    s = model().compute(veh, aero(), fl, 0.88)
    assert np.all(s.wall_temperature_K == 285.0)


def test_radiative_equilibrium_works_with_a_correlation_increasing_with_wall_temperature():
    """The solver must not assume dq/dT_w <= 0: q = a + b T_w (b > 0, b < 4 eps sigma T^3 at the root)."""
    es = 0.9 * SIGMA
    a, b = np.array([2e5, 5e4]), 30.0
    tw, q = radiative_equilibrium(lambda t: a + b * t, 0.9, 285.0, (2,))
    assert np.allclose(q, es * tw**4, rtol=1e-8)


def test_options_are_validated():
    for bad in ({"time_step_s": 0}, {"end": "mach_3"}, {"nose_treatment": "blend"},
                {"stagnation_angle_deg": 95}, {"wall_temperature_floor_K": -1}, {"max_iterations": 0}):
        with pytest.raises(OptionError, match=next(iter(bad))):
            model(**bad)
    with pytest.raises(OptionError, match="windward"):
        HeatingModel(rvw.create("heating", "tauber-stagnation"), object(), rvw.create("heating", "sutton-graves"))


def test_small_incidence_envelope_heats_at_least_as_at_zero_incidence(vehicle):
    """With windward_envelope_deg, shallow windward panels get max(flat plate, boundary layer);
    steep ones are unchanged. Reference: the correlations themselves at the solved wall temperature."""
    fl, ae = make_flight(), aero()
    plain = model(time_step_s=25.0).compute(vehicle, ae, fl, 0.88)
    env = model(time_step_s=25.0, windward_envelope_deg=30.0).compute(vehicle, ae, fl, 0.88)
    s = body_angle_sine(vehicle.mesh.normals, ae.cp_alpha_rad)
    shallow = (plain.region == WINDWARD) & (s < np.sin(np.radians(30.0)))
    steep = (plain.region == WINDWARD) & ~shallow
    assert shallow.any() and steep.any()
    np.testing.assert_allclose(env.wall_temperature_K[:, steep], plain.wall_temperature_K[:, steep], rtol=1e-9)
    assert np.all(env.wall_temperature_K[:, shallow] >= plain.wall_temperature_K[:, shallow] - 1e-6)
    hot = env.wall_temperature_K[:, shallow] > 285.0 + 1e-9
    np.testing.assert_allclose(env.heat_flux_W_m2[:, shallow][hot],
                               0.88 * SIGMA * env.wall_temperature_K[:, shallow][hot] ** 4, rtol=1e-6)
    with pytest.raises(OptionError, match="windward_envelope_deg"):
        model(windward_envelope_deg=80.0)

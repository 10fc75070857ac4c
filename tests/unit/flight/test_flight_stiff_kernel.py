"""Pieces of the stiff canopy descent of planar-3dof: analytic Jacobian, LU, the option and the
switch time."""
import numpy as np
import pytest

import rvw_framework as rvw
from rvw_framework import AeroTable, MassBreakdown, OptionError
from rvw_plugins.trajectory import dynamics_planar as D
from rvw_plugins.trajectory import integrators as ig
from rvw_plugins.trajectory.parachutes import ChuteSet, full_open_time
from rvw_plugins.trajectory.tables import AeroSpline, atmosphere_table, pchip_coefficients

MACH = np.array([0.0, 0.8, 1.2, 2.0, 5.0, 10.0, 30.0])


def _table(traj, S=40.0):
    sched = traj.alpha_schedule({})
    return AeroTable(mach=MACH, alpha_rad=sched(MACH), CL=np.array([0.6, 0.6, 0.55, 0.5, 0.5, 0.5, 0.5]),
                     CD=np.array([0.15, 0.2, 0.35, 0.45, 0.5, 0.5, 0.5]), Cm=np.zeros(MACH.size), reference_area_m2=S)


def _fly(**opts):
    tr = rvw.create("trajectory", "planar-3dof", **opts)
    return tr.fly(None, MassBreakdown({"vehicle": 7000.0}), _table(tr), rvw.create("atmosphere", "ussa1976"),
                  {"alpha_deg": 40.0, "gamma0_deg": -1.5})


def _params():
    atm = atmosphere_table(rvw.create("atmosphere", "ussa1976"), 120e3)
    mk = MACH[:5]
    clc = pchip_coefficients(mk, np.array([0.6, 0.6, 0.55, 0.5, 0.5]))
    cdc = pchip_coefficients(mk, np.array([0.15, 0.2, 0.35, 0.45, 0.5]))
    ch = ChuteSet(np.array([1930.0]), np.array([4.0]), np.array([1.0]), np.array([0.0]), np.array([0.25]),
                  np.array([0.0]), np.array([np.inf]))
    return D.PlanarParams(7000.0, 40.0, 6371e3, 9.80665, atm, AeroSpline(mk, clc, cdc), ch, 120e3, np.array([2.0]))


@pytest.mark.parametrize("y", [[12.0, -1.5, 7000.0, 1e6], [200.0, -0.3, 15000.0, 1e6], [120.0, -0.8, 3337.0, 2e6],
                               [300.0, -0.1, 24020.0, 3e6]])
def test_jacobian_matches_central_differences(y):
    """Reference: central differences of rhs (step 1e-6 relative): agreement to 1e-6 of the largest entry."""
    y = np.array(y)
    p = _params()
    J = np.empty((4, 4))
    D.planar_jacobian(100.0, y, J, p)
    Jf = np.empty((4, 4))
    for j in range(4):
        e = np.zeros(4)
        e[j] = 1e-6 * max(1.0, abs(y[j]))
        fp, fm = np.empty(4), np.empty(4)
        D.planar_rhs(100.0, y + e, fp, p)
        D.planar_rhs(100.0, y - e, fm, p)
        Jf[:, j] = (fp - fm) / (2 * e[j])
    scale = np.max(np.abs(Jf), axis=1, keepdims=True)
    assert np.max(np.abs(J - Jf) / scale) < 1e-6


def test_lu4_solves_like_numpy():
    """Reference: numpy.linalg.solve, on matrices that need row pivoting."""
    rng = np.random.default_rng(3)
    for _ in range(50):
        A = rng.normal(size=(4, 4))
        A[0, 0] = 1e-14  # forces a pivot
        b = rng.normal(size=4)
        LU, piv, x = A.copy(), np.empty(4, dtype=np.int64), b.copy()
        assert ig.lu_factor(LU, piv)
        ig.lu_solve(LU, piv, x)
        np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-9, atol=1e-12)
    assert not ig.lu_factor(np.zeros((4, 4)), np.empty(4, dtype=np.int64))


def test_full_open_time():
    """deploy + fill (unreefed), deploy + fill + reefed time + fill (reefed); a cut canopy counts to its cut."""
    fill, rf, rt = np.array([2.0, 4.0]), np.array([1.0, 0.1]), np.array([0.0, 4.0])
    assert full_open_time(fill, rf, rt, np.array([100.0, 150.0]), np.array([np.inf, np.inf])) == 162.0
    assert full_open_time(fill, rf, rt, np.array([100.0, 101.0]), np.array([np.inf, np.inf])) == 113.0
    assert full_open_time(fill, rf, rt, np.array([100.0, 101.0]), np.array([101.0, np.inf])) == 113.0
    assert full_open_time(fill[:1], rf[:1], rt[:1], np.array([100.0]), np.array([np.inf])) == 102.0


def test_option_validated_and_stored():
    assert rvw.create("trajectory", "planar-3dof").stiff_descent is True
    assert rvw.create("trajectory", "planar-3dof", stiff_descent=False).options()["stiff_descent"] is False
    with pytest.raises(OptionError, match="stiff_descent"):
        rvw.create("trajectory", "planar-3dof", stiff_descent="yes")


def test_without_parachutes_the_flight_is_unchanged():
    """No canopy, no switch: the whole flight is bit-identical with the option on and off."""
    a, b = _fly(parachutes=[], stiff_descent=False), _fly(parachutes=[], stiff_descent=True)
    assert a.status == b.status == "ok"
    assert np.array_equal(a.time_s, b.time_s) and np.array_equal(a.velocity_m_s, b.velocity_m_s)


def test_released_drogue_and_default_sequence_agree():
    """Soyuz-like sequence with the drogue cut at main deploy: touchdown V, t, s within 1e-6 of Dormand-Prince."""
    a, b = _fly(release_previous_chute=True, stiff_descent=False), _fly(release_previous_chute=True)
    assert a.status == b.status == "ok"
    for x, y in ((a.velocity_m_s[-1], b.velocity_m_s[-1]), (a.time_s[-1], b.time_s[-1]),
                 (a.downrange_m[-1], b.downrange_m[-1])):
        assert y == pytest.approx(x, rel=1e-6)
    assert abs(b.altitude_m[-1]) < 1e-9


def test_pchip_value_and_slope_agree_with_the_held_spline_outside_the_knots():
    """The Jacobian's spline (value, slope) is the right-hand side's spline: held constant (slope 0)
    on both sides of the knots; above the last knot it used to extrapolate the last cubic."""
    from rvw_plugins.trajectory.tables import pchip_eval, pchip_eval_d

    knots = np.array([0.0, 0.8, 1.2, 2.0, 5.0])
    coef = pchip_coefficients(knots, np.array([0.15, 0.2, 0.35, 0.45, 0.5]))
    for x in (-1.0, 0.0, 0.5, 1.0, 3.3, 5.0, 7.5, 40.0):
        v, dv = pchip_eval_d(x, knots, coef)
        assert v == pytest.approx(pchip_eval(x, knots, coef), abs=1e-15)
        if x >= 5.0 or x <= 0.0:
            assert dv == 0.0 and v == pytest.approx(0.5 if x >= 5.0 else 0.15, abs=1e-15)
        else:  # inside: the derivative of the value (central difference)
            h = 1e-6
            fd = (pchip_eval(x + h, knots, coef) - pchip_eval(x - h, knots, coef)) / (2 * h)
            assert dv == pytest.approx(fd, rel=1e-6, abs=1e-9)

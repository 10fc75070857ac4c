"""The compass refinement's model search step (``refine_model_radii`` of ``paper-ga``,
``model_radii`` of ``compass-search``).

Why it is there: on the paper problem the runs that end heavy sit where a coordinated move of two
variables saves mass (the TPS knee station down with the knee thickness up) but each variable
alone breaks the inner-face limit, so every coordinate poll fails (README, "Constraint handling").
The problems below have that trap, and the kink of a constraint that is a maximum over panels, in
miniature; the expected answers follow from the linear programs by hand.
"""
from __future__ import annotations

import numpy as np
import pytest

from rvw_plugins.optimisers.paper_ga import PaperGA
from rvw_plugins.optimisers.refinement import CompassSearch, CompassSearchOptimiser


def _f(p: np.ndarray) -> float:
    return float(-p[0] + 0.5 * p[1])


def _g(p: np.ndarray) -> float:
    """x may grow only with y: the lighter designs lie along the diagonal, away from every axis."""
    return float(p[0] - p[1])


def test_the_coordinate_poll_alone_is_stuck_on_the_diagonal(drive):
    """From (0.3, 0.3): x up or y down breaks g <= 0, x down or y up costs mass; every poll fails."""
    x, n = drive(CompassSearch(np.zeros(2), np.ones(2), step=0.25), [0.3, 0.3], _f, _g, 400)
    assert x == pytest.approx([0.3, 0.3], abs=0.0)
    assert n < 100  # it converged (step below min_step), not out of budget


def test_the_model_step_moves_both_variables_along_the_limit(drive):
    """One-sided slopes at (0.3, 0.3): f +-1 in x, +-0.5 in y; g +-1 in x, -+1 in y. The LP in the
    box of radius r: x + r, y + r (f falls by 0.5 r, g stays 0). Repeated (and the pattern point),
    it walks up the diagonal to the corner (1, 1): f = -0.5, the problem's optimum."""
    s = CompassSearch(np.zeros(2), np.ones(2), step=0.25, model_radii=(1.0,))
    x, _ = drive(s, [0.3, 0.3], _f, _g, 400)
    assert _g(x) <= 0.0
    assert x == pytest.approx([1.0, 1.0], abs=1e-9)
    assert _f(x) == pytest.approx(-0.5, abs=1e-9)
    assert s.model_successes >= 1


def test_model_points_are_the_lp_answers_for_each_radius():
    s = CompassSearch(np.zeros(2), np.ones(2), step=0.1, model_radii=(0.5, 1.0))
    u0 = np.array([0.3, 0.3])
    s.start(u0[None], np.array([[_f(u0)]]), np.array([[_g(u0)]]))
    X = s.propose()  # the 4 coordinate neighbours at step 0.1, all worse or infeasible
    s.update(X, np.array([[_f(x)] for x in X]), np.array([[_g(x)] for x in X]))
    assert s.step == pytest.approx(0.05)  # the poll failed: step halved, radii 0.025 and 0.05
    P = s.model_points
    assert P == pytest.approx(np.array([[0.325, 0.325], [0.35, 0.35]]), abs=1e-12)


def test_a_kinked_limit_blocks_the_model_both_ways():
    """g = |x - 0.3| (a maximum of two panels' limits) at x = 0.3: a central difference sees slope 0
    and would step x up for free; the one-sided slopes are +1 both ways, so the LP finds no move."""
    s = CompassSearch(np.zeros(2), np.ones(2), step=0.1, model_radii=(1.0,))
    f = lambda p: float(-p[0])  # noqa: E731
    g = lambda p: float(abs(p[0] - 0.3))  # noqa: E731
    u0 = np.array([0.3, 0.5])
    s.start(u0[None], np.array([[f(u0)]]), np.array([[g(u0)]]))
    X = s.propose()
    s.update(X, np.array([[f(x)] for x in X]), np.array([[g(x)] for x in X]))
    assert s.model_points.shape == (0, 2)


def test_the_model_points_join_the_next_batch_within_the_bounds():
    """The diagonal trap on a box that is not the unit square, near its upper corner: the poll at
    step 0.1 fails, and the radius 100 x 0.05 would leave the box, so its point stops on the
    corner (1, 4); both model points are in the next batch."""
    xl, xu = np.array([-1.0, 0.0]), np.array([1.0, 4.0])
    norm = lambda x: (np.asarray(x) - xl) / (xu - xl)  # noqa: E731
    f = lambda x: _f(norm(x))  # noqa: E731
    g = lambda x: _g(norm(x))  # noqa: E731
    s = CompassSearch(xl, xu, step=0.1, model_radii=(1.0, 100.0))
    x0 = xl + 0.9 * (xu - xl)
    s.start(x0[None], np.array([[f(x0)]]), np.array([[g(x0)]]))
    X = s.propose()
    s.update(X, np.array([[f(x)] for x in X]), np.array([[g(x)] for x in X]))
    assert s.x == pytest.approx(x0)  # the poll failed
    assert s.model_points == pytest.approx(np.array([[0.95, 0.95], [1.0, 1.0]]), abs=1e-12)
    X2 = s.propose()
    assert np.all(X2 >= xl) and np.all(X2 <= xu)
    for p in ([0.9, 3.8], [1.0, 4.0]):  # the two model points in design units
        assert np.any(np.all(np.isclose(X2, p), axis=1))


def test_without_radii_the_search_is_unchanged(drive):
    a = CompassSearch(np.zeros(2), np.ones(2), step=0.25)
    b = CompassSearch(np.zeros(2), np.ones(2), step=0.25, model_radii=())
    assert np.array_equal(drive(a, [0.1, 0.7], _f, _g, 400)[0], drive(b, [0.1, 0.7], _f, _g, 400)[0])


@pytest.mark.parametrize("bad", [[0.0], [-1.0], ["two"], 2.0])
def test_bad_radii_name_the_field(bad):
    with pytest.raises(ValueError, match="refine_model_radii"):
        PaperGA(refine_evaluations=100, refine_model_radii=bad)
    with pytest.raises(ValueError, match="model_radii"):
        CompassSearchOptimiser(model_radii=bad)


def test_radii_without_a_refinement_are_accepted_and_idle():
    """``--set optimiser.refine_evaluations=0`` on a study with radii (the README's short run of
    quick.yaml) must not need the radii cleared too: the GA has no compass for them to act in."""
    ga = PaperGA(generations=2, refine_model_radii=[1.0])
    assert ga.refine_model_radii == (1.0,)
    assert ga.refine_evaluations == 0


def test_without_constraints_the_model_adds_nothing_to_the_poll(drive):
    """No G (e.g. eq. (11)'s penalty folds the constraints into F): after a failed poll every
    one-sided slope is >= 0, and after a successful one the only slope is back to the worse point,
    so the separable model never predicts a gain and the search is the plain compass (README)."""
    f = lambda p: float((p[0] - 0.3) ** 2 + (p[1] - 0.6) ** 2 + p[0] * p[1])  # noqa: E731
    a = CompassSearch(np.zeros(2), np.ones(2), step=0.25, model_radii=(0.5, 1.0, 4.0))
    b = CompassSearch(np.zeros(2), np.ones(2), step=0.25)
    update = a.update

    def update_and_check(*args):
        moved = update(*args)
        assert a.model_points.shape[0] == 0
        return moved

    a.update = update_and_check
    for s in (a, b):
        drive(s, [0.9, 0.1], f, None, 400)
    assert np.array_equal(a.x, b.x)
    assert a.model_successes == 0


def test_a_failed_neighbour_blocks_its_direction():
    """A design that fails to evaluate comes back with the problem's FAILED_F / FAILED_G (large,
    finite): its one-sided slopes are huge, so the LP keeps away from that direction and solves
    without error; the other direction of the diagonal move is still found."""
    from rvw_framework.optimisation.problem import FAILED_F, FAILED_G

    s = CompassSearch(np.zeros(2), np.ones(2), step=0.1, model_radii=(1.0,))
    u0 = np.array([0.3, 0.3])
    s.start(u0[None], np.array([[_f(u0)]]), np.array([[_g(u0)]]))
    X = s.propose()
    F = np.array([[_f(x)] for x in X])
    G = np.array([[_g(x)] for x in X])
    up_y = np.flatnonzero(np.isclose(X[:, 1], 0.4))  # (0.3, 0.4) "fails"
    F[up_y], G[up_y] = FAILED_F, FAILED_G
    s.update(X, F, G)
    assert s.model_points.shape == (0, 2)  # x up alone breaks g; y up is blocked: no predicted gain

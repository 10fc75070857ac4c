"""Epsilon-level comparisons in the compass refinement (``refine_epsilon`` of ``paper-ga``).

Why they are there: on the paper problem a feasibility-first compass restores feasibility by the
least violating poll point whatever it costs in mass (seed 7: l2 to its upper bound, +180 kg) and
then crawls along the temperature limits. Counting small violations as feasible, with the level
shrinking to 0, keeps the search on the light side while it closes in (README, "Constraint
handling"). The two-variable problem below has the same trap in miniature.
"""
from __future__ import annotations

import numpy as np
import pytest

from rvw_plugins.optimisers.paper_ga import PaperGA
from rvw_plugins.optimisers.refinement import CompassSearch


def _f(p: np.ndarray) -> float:
    return float(p[0] + 0.2 * p[1])


def _g(p: np.ndarray) -> float:
    """Feasible (<= 0) in a band 0.6 <= y <= 0.8 at any x (light: f from 0.12), or for x >= 0.95
    at any y (heavy: f from 0.95). From (0.1, 0.1) the bound x = 1 is feasible at once, the band
    is 0.5 away in y."""
    light = (abs(p[1] - 0.7) - 0.1) / 0.1
    heavy = (0.95 - p[0]) / 0.1
    return min(light, heavy)


@pytest.fixture
def run(drive):
    """``run(epsilon)``: the trap from (0.1, 0.1), first poll on the bounds: (final x, evaluations)."""
    def trap(epsilon: float, budget: int = 300, fraction: float = 0.5) -> tuple[np.ndarray, int]:
        s = CompassSearch(np.zeros(2), np.ones(2), step=1.0, epsilon=epsilon, epsilon_evaluations=int(fraction * budget))
        return drive(s, [0.1, 0.1], _f, _g, budget)
    return trap


def test_deb_restores_by_the_heavy_bound_and_stays_there(run):
    x, _ = run(0.0)
    assert _g(x) <= 0.0
    assert _f(x) == pytest.approx(0.95, abs=1e-3)  # x on 0.95, y on 0: the heavy branch's best


def test_epsilon_keeps_the_light_side_and_ends_feasible(run):
    """The start's normalised violation is 1 (the scale is its own violation), so eps0 = 1 counts it
    and the band's neighbourhood as feasible; the search ends in the band at its best point."""
    x, _ = run(1.0)
    assert _g(x) <= 0.0
    assert _f(x) == pytest.approx(0.12, abs=1e-3)  # x = 0, y = 0.6
    assert x == pytest.approx([0.0, 0.6], abs=1e-3)


def test_schedule_starts_at_epsilon_and_reaches_zero():
    s = CompassSearch(np.zeros(1), np.ones(1), epsilon=0.02, epsilon_evaluations=100)
    levels = []
    for n in (0, 50, 99, 100, 400):
        s.n_evaluated = n
        levels.append(s.epsilon())
    assert levels[0] == pytest.approx(0.02)
    assert levels[1] == pytest.approx(0.02 * 0.25)  # (1 - 1/2)^2
    assert levels[2] > 0.0
    assert levels[3] == 0.0 and levels[4] == 0.0


def test_a_search_converged_under_epsilon_restarts_under_debs_rules(run):
    """A relaxed search whose step collapses (here: eps so wide that the infeasible corner (0, 0)
    looks feasible and optimal) must not stop there: it ends the relaxation and polls again from
    the base step, so it never ends on a point that only the relaxation called feasible."""
    x, n = run(3.0)
    assert n < 300  # converged after the restart, within the budget
    assert _g(x) <= 0.0
    assert _f(x) == pytest.approx(0.95, abs=1e-3)  # from (0, 0) Deb's rules take the heavy bound


def test_zero_epsilon_is_debs_rules_exactly(run, drive):
    x_eps0, n_eps0 = run(0.0)
    x, n = drive(CompassSearch(np.zeros(2), np.ones(2), step=1.0), [0.1, 0.1], _f, _g, 300)  # no epsilon arguments at all
    assert np.array_equal(x_eps0, x) and n_eps0 == n


@pytest.mark.parametrize("kwargs, field", [
    ({"refine_epsilon": -0.01}, "refine_epsilon"),
    ({"refine_epsilon": "a lot"}, "refine_epsilon"),
    ({"refine_epsilon": 0.02, "refine_epsilon_fraction": 0.0}, "refine_epsilon_fraction"),
    ({"refine_epsilon": 0.02, "refine_epsilon_fraction": 1.5}, "refine_epsilon_fraction"),
])
def test_bad_epsilon_options_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        PaperGA(refine_evaluations=100, **kwargs)


def test_epsilon_without_a_refinement_is_accepted_and_idle():
    """``rvw run studies/paper.yaml --set optimiser.refine_evaluations=0`` (the GA alone) must not
    need the epsilon level cleared too; as with ``refine_model_radii``, it has nothing to act on."""
    ga = PaperGA(refine_evaluations=0, refine_epsilon=0.02)
    assert ga.refine_epsilon == 0.02 and ga.refine_evaluations == 0


def test_compass_search_optimiser_passes_its_epsilon_on():
    from rvw_plugins.optimisers.refinement import CompassSearchOptimiser

    class _Box:
        n_var, xl, xu = 2, np.zeros(2), np.ones(2)

    opt = CompassSearchOptimiser(x0={"x1": 0.1, "x2": 0.1}, max_evaluations=300, step=1.0, epsilon=1.0,
                                 epsilon_fraction=0.5)
    alg = opt.algorithm(_Box())
    alg._setup(_Box())
    assert alg.search.epsilon() == 1.0 and alg.search.epsilon_evaluations == 150
    with pytest.raises(ValueError, match="epsilon_fraction"):
        CompassSearchOptimiser(epsilon=0.1, epsilon_fraction=0.0)
    with pytest.raises(ValueError, match="epsilon"):
        CompassSearchOptimiser(epsilon=-1.0)


def test_the_paper_study_runs_its_ga_alone_with_one_override():
    from pathlib import Path

    from rvw_framework.evaluation.study import load_study

    root = Path(__file__).resolve().parents[3]
    study = load_study(root / "studies" / "paper.yaml", overrides=("optimiser.refine_evaluations=0",))
    assert study.config["optimiser"]["refine_evaluations"] == 0

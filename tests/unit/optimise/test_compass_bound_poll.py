"""The compass refinement's first poll at step 1 tries every bound (the paper study's refinement).

Why it matters: at the paper problem's GA optimum many variables sit on bounds, and the basins the
GA ends in differ by variables on opposite bounds (README, "Constraint handling"). A poll that only
moves 5 % of a range cannot cross the ridge between them; one at the full range can.
"""
from __future__ import annotations

import numpy as np
import pytest

from rvw_plugins.optimisers.refinement import CompassSearch


def _search(step: float) -> CompassSearch:
    s = CompassSearch(np.array([0.0, 10.0]), np.array([2.0, 20.0]), step=step)
    s.start(np.array([[1.5, 12.0]]), np.array([[0.0]]), np.zeros((1, 1)))
    return s


def test_step_one_polls_every_bound():
    """From an interior point, the 2n poll points at step 1 are the point with one coordinate on
    its lower or its upper bound, and nothing else."""
    X = _search(1.0).propose()
    expected = {(0.0, 12.0), (2.0, 12.0), (1.5, 10.0), (1.5, 20.0)}
    assert {tuple(np.round(x, 12)) for x in X} == expected


def _double_well(x: np.ndarray) -> float:
    """f on [0, 1]: a local minimum at 0.8 (f = 0.1) and the global one on the bound x = 0 (f = 0),
    with a ridge (f = 0.5 at 0.4) between them."""
    return float(np.interp(x, [0.0, 0.4, 0.8, 1.0], [0.0, 0.5, 0.1, 0.3]))


def _run(step: float, x0: float = 0.7, budget: int = 200) -> float:
    s = CompassSearch(np.array([0.0]), np.array([1.0]), step=step)
    s.start(np.array([[x0]]), np.array([[_double_well(x0)]]), np.zeros((1, 1)))
    n = 0
    while n < budget:
        X = s.propose()
        if len(X) == 0:
            break
        s.update(X, np.array([[_double_well(x[0])] for x in X]), np.zeros((len(X), 1)))
        n += len(X)
    return float(s.x[0])


def test_wide_first_poll_crosses_a_ridge_a_narrow_one_cannot():
    assert _run(0.05) == pytest.approx(0.8, abs=1e-3)   # stuck in the basin it starts in
    assert _run(1.0) == pytest.approx(0.0, abs=1e-9)    # the bound poll finds the other basin


def test_refine_step_accepts_one_and_rejects_above():
    from rvw_plugins.optimisers.paper_ga import PaperGA

    assert PaperGA(refine_evaluations=100, refine_step=1.0).refine_step == 1.0
    with pytest.raises(ValueError, match="refine_step"):
        PaperGA(refine_evaluations=100, refine_step=1.5)


def test_first_step_falls_back_to_the_base_step_after_a_failed_wide_poll():
    """refine_first_step 1 with step 0.05: after a wide poll that fails, the next poll is at 0.05,
    not at 0.5 (the halving would spend four more polls before reaching the scale that matters)."""
    s = CompassSearch(np.array([0.0]), np.array([1.0]), step=0.05, first_step=1.0)
    s.start(np.array([[0.8]]), np.array([[_double_well(0.8)]]), np.zeros((1, 1)))
    X = s.propose()
    assert sorted(X[:, 0]) == [0.0, 1.0]
    s.update(X, np.array([[10.0], [10.0]]), np.zeros((2, 1)))  # both bounds worse
    assert s.step == 0.05
    assert sorted(np.round(s.propose()[:, 0], 12)) == [0.75, 0.85]


def test_a_first_step_not_above_the_step_is_refused():
    """refine_first_step at or below refine_step would silently do nothing (equal) or replace the
    base step for the whole search (below: the step only halves from there), so it is an error
    naming both values."""
    from rvw_plugins.optimisers.paper_ga import PaperGA

    assert PaperGA(refine_evaluations=100, refine_step=0.05, refine_first_step=1.0).refine_first_step == 1.0
    for first in (0.05, 0.02):
        with pytest.raises(ValueError, match=r"refine_first_step.*above refine_step \(0\.05\)"):
            PaperGA(refine_evaluations=100, refine_step=0.05, refine_first_step=first)

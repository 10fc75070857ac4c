"""pymoo's constrained evolution strategies and direct searches as optimiser components:
``sres``, ``isres``, ``pattern-search`` and ``nelder-mead``.

Why these: the study's feasible set is a thin sliver bounded by temperature and load limits.
SRES / ISRES (T. P. Runarsson, X. Yao, "Stochastic ranking for constrained evolutionary
optimization", IEEE TEC 4 (2000) 284-294; "Search biases in constrained evolutionary
optimization", IEEE TSMC-C 35 (2005) 233-243) rank by stochastic ranking on pymoo's G, a
(mu, lambda) strategy with self-adaptive step sizes; ISRES adds a differential variation of the
elite. Hooke-Jeeves pattern search and Nelder-Mead are local direct searches that compare points
feasibility first (pymoo's ``is_better`` on CV, then F), useful to polish a design and as a
baseline a global method must beat.

All four take their budget as ``max_evaluations`` (pymoo ignores a termination given to an
algorithm's constructor, so the driver passes it to ``setup``). The local searches start from the
design-space defaults unless ``x0_random`` is set (then from the best of ``n_sample_points``
Latin-hypercube samples drawn from the study seed). The local searches evaluate one design per
generation (the algorithm's next point depends on the last), so they gain nothing from workers.
"""
from __future__ import annotations

import numpy as np
from pymoo.algorithms.soo.nonconvex.nelder import NelderMead, initialize_simplex
from pymoo.core.population import Population, pop_from_array_or_individual

from rvw_framework import Component, Configurable, hookimpl, require


def _check_budget(max_evaluations) -> None:
    require(isinstance(max_evaluations, int) and not isinstance(max_evaluations, bool) and max_evaluations >= 1,
            "max_evaluations", max_evaluations, "an integer >= 1")


class _Budgeted(Configurable):
    max_evaluations: int

    def termination(self):
        return ("n_evals", self.max_evaluations)


class PymooSRES(_Budgeted):
    """pymoo SRES: (mu, lambda) evolution strategy ranked by stochastic ranking (``PF``: the
    probability of comparing two infeasible neighbours by objective). ``pop_size`` = mu parents,
    ``n_offsprings`` = lambda (at least 2 mu)."""

    def __init__(self, pop_size: int = 15, n_offsprings: int = 100, PF: float = 0.45, max_evaluations: int = 4000):
        require(isinstance(pop_size, int) and pop_size >= 2, "pop_size", pop_size, "an integer >= 2")
        require(isinstance(n_offsprings, int) and n_offsprings >= 2 * pop_size, "n_offsprings", n_offsprings,
                f"an integer >= 2 * pop_size ({2 * pop_size if isinstance(pop_size, int) else '2 mu'})")
        require(0.0 <= PF <= 1.0, "PF", PF, "a probability in [0, 1]")
        _check_budget(max_evaluations)
        self.pop_size, self.n_offsprings, self.PF, self.max_evaluations = pop_size, n_offsprings, PF, max_evaluations

    def algorithm(self, problem):
        from pymoo.algorithms.soo.nonconvex.sres import SRES

        return SRES(pop_size=self.pop_size, n_offsprings=self.n_offsprings, PF=self.PF)


class PymooISRES(PymooSRES):
    """pymoo ISRES: SRES with a differential variation of the elite (weight ``gamma``) and
    exponential smoothing of the step sizes (``alpha``)."""

    def __init__(self, pop_size: int = 15, n_offsprings: int = 100, PF: float = 0.45, gamma: float = 0.85,
                 alpha: float = 0.2, max_evaluations: int = 4000):
        super().__init__(pop_size=pop_size, n_offsprings=n_offsprings, PF=PF, max_evaluations=max_evaluations)
        require(0.0 < gamma <= 2.0, "gamma", gamma, "a differential weight in (0, 2]")
        require(0.0 < alpha < 1.0, "alpha", alpha, "a smoothing factor in (0, 1)")
        self.gamma, self.alpha = gamma, alpha

    def algorithm(self, problem):
        from pymoo.algorithms.soo.nonconvex.isres import ISRES

        return ISRES(pop_size=self.pop_size, n_offsprings=self.n_offsprings, PF=self.PF, gamma=self.gamma,
                     alpha=self.alpha)


class _LocalSearch(_Budgeted):
    x0_random: bool
    n_sample_points: int

    def _start(self, problem) -> dict:
        """The ``x0`` keyword for pymoo's LocalSearch: the study's default design (clipped to the
        bounds), or nothing so that pymoo samples ``n_sample_points`` and starts from the best."""
        if self.x0_random:
            return {"n_sample_points": self.n_sample_points}
        study = getattr(problem, "study", None)
        x0 = study.design_space.to_vector({}) if study is not None else 0.5 * (problem.xl + problem.xu)
        return {"x0": np.clip(np.asarray(x0, dtype=float), problem.xl, problem.xu)}


def _check_start(x0_random, n_sample_points) -> None:
    require(isinstance(x0_random, bool), "x0_random", x0_random, "true or false")
    require(isinstance(n_sample_points, int) and n_sample_points >= 1, "n_sample_points", n_sample_points,
            "an integer >= 1")


class PymooPatternSearch(_LocalSearch):
    """pymoo Hooke-Jeeves pattern search: exploratory moves of ``init_delta`` times each variable's
    range, contracted by ``init_rho`` after each failure; pattern moves scaled by ``step_size``."""

    def __init__(self, init_delta: float = 0.25, init_rho: float = 0.5, step_size: float = 1.0,
                 max_evaluations: int = 2000, x0_random: bool = False, n_sample_points: int = 20):
        require(0.0 < init_delta <= 1.0, "init_delta", init_delta, "a fraction of the range in (0, 1]")
        require(0.0 < init_rho < 1.0, "init_rho", init_rho, "a contraction factor in (0, 1)")
        require(step_size > 0.0, "step_size", step_size, "a positive factor")
        _check_budget(max_evaluations)
        _check_start(x0_random, n_sample_points)
        self.init_delta, self.init_rho, self.step_size = init_delta, init_rho, step_size
        self.max_evaluations, self.x0_random, self.n_sample_points = max_evaluations, x0_random, n_sample_points

    def algorithm(self, problem):
        from pymoo.algorithms.soo.nonconvex.pattern import PatternSearch

        return PatternSearch(init_delta=self.init_delta, init_rho=self.init_rho, step_size=self.step_size,
                             **self._start(problem))


class ScaledNelderMead(NelderMead):
    """pymoo's NelderMead with its ``init_simplex_scale`` honoured (pymoo 0.6.2 builds the starting
    simplex with a fixed 0.05 whatever the option says)."""

    def _initialize_simplex(self):
        X = initialize_simplex(self.problem, self.x0.X, scale=self.init_simplex_scale)
        return Population.merge(self.x0, pop_from_array_or_individual(X))


class PymooNelderMead(_LocalSearch):
    """pymoo Nelder-Mead with bound-aware reflection and expansion (adaptive coefficients for the
    dimension); ``init_simplex_scale`` is the starting simplex edge as a fraction of each range."""

    def __init__(self, init_simplex_scale: float = 0.05, max_evaluations: int = 2000, x0_random: bool = False,
                 n_sample_points: int = 20):
        require(0.0 < init_simplex_scale <= 0.5, "init_simplex_scale", init_simplex_scale,
                "a fraction of the range in (0, 0.5]")
        _check_budget(max_evaluations)
        _check_start(x0_random, n_sample_points)
        self.init_simplex_scale, self.max_evaluations = init_simplex_scale, max_evaluations
        self.x0_random, self.n_sample_points = x0_random, n_sample_points

    def algorithm(self, problem):
        return ScaledNelderMead(init_simplex_scale=self.init_simplex_scale, **self._start(problem))


@hookimpl
def rvw_optimisers():
    yield Component("sres", PymooSRES, "pymoo SRES: evolution strategy with stochastic ranking (constrained)")
    yield Component("isres", PymooISRES, "pymoo ISRES: improved SRES, differential variation of the elite")
    yield Component("pattern-search", PymooPatternSearch, "pymoo Hooke-Jeeves pattern search (local)",
                    aliases=("hooke-jeeves",))
    yield Component("nelder-mead", PymooNelderMead, "pymoo Nelder-Mead simplex (local)")

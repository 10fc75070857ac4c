"""A final local refinement: batch compass search (pattern search) under Deb's feasibility rules.

Generating-set search on the coordinate directions (T. G. Kolda, R. M. Lewis, V. Torczon,
"Optimization by direct search: new perspectives on some classical and modern methods", SIAM
Review 45 (2003) 385-482), with the Hooke-Jeeves pattern move: every poll evaluates, as one batch
(one generation for the driver, so a process pool runs it in parallel), the incumbent's 2n
neighbours x +- step e_i in the normalised design space (those outside the bounds are pulled onto
them; those that do not move are dropped), plus, after a successful poll, the pattern point
x + (x - x_previous). The best point under Deb's rules (feasible first, then mass; infeasible by
normalised violation) replaces the incumbent if it beats it; an unsuccessful poll halves the step.

With ``epsilon`` > 0 the comparisons are epsilon-level ones (T. Takahama, S. Sakai, "Constrained
optimization by applying the alpha constrained method to the nonlinear simplex method with
mutations", IEEE Trans. Evol. Comput. 9 (2005) 437-451; the same idea as the progressive barrier of
C. Audet, J. E. Dennis, SIAM J. Optim. 20 (2009) 445-472): a design whose normalised violation is at
most eps(n) counts as feasible, with eps(n) = epsilon (1 - n / epsilon_evaluations)^2 after n
evaluations and 0 from ``epsilon_evaluations`` on, when the search is plain Deb's rules again. Why:
at a design on both temperature limits almost every coordinate move that saves mass breaks one of
them, so a feasibility-first compass crawls along the limits with ever smaller steps, or restores
feasibility at a large cost in mass. Counting slight violations as feasible lets it walk to lighter
designs over the slightly infeasible side, and the shrinking eps brings it back onto the limits
(evidence in the README).

Why: the GAs locate the feasible sliver but scatter inside it (the paper GA's decaying mutation
stalls a few per cent above the sliver's best point; see FEAS evidence in the README). A compass
search from the GA's best walks along the active bounds and down to the active temperature limits.

Used two ways: ``refine_evaluations`` of ``paper-ga`` (the last evaluations of its budget) and the
``compass-search`` optimiser (a whole run from a given design, e.g. to establish the best-known
optimum from a GA's best).
"""
from __future__ import annotations

from typing import Mapping

import numpy as np
from pymoo.core.algorithm import Algorithm
from pymoo.core.population import Population

from rvw_framework import Component, Configurable, hookimpl, is_number, require
from rvw_framework.optimisation.constraint_handling import DebHandling, Handling, deb_order, population_G


def require_epsilon(epsilon: float, fraction: float, names: tuple[str, str], budget: str) -> None:
    """Check an epsilon level and the share of ``budget`` over which it shrinks to 0; a ValueError
    naming the field otherwise (``names``: the two options' names in the caller)."""
    require(is_number(epsilon) and epsilon >= 0.0, names[0], epsilon,
            "a normalised violation >= 0 that the search first counts as feasible (0: Deb's rules)")
    require(is_number(fraction) and 0.0 < fraction <= 1.0, names[1], fraction,
            f"the fraction of {budget} in (0, 1] after which the epsilon level is 0")


class CompassSearch:
    """The state of one compass search in the unit cube of the design space (see the module docstring)."""

    def __init__(self, xl: np.ndarray, xu: np.ndarray, handling: Handling | None = None, step: float = 0.05,
                 min_step: float = 1e-5, first_step: float | None = None, epsilon: float = 0.0,
                 epsilon_evaluations: int = 0):
        self.xl, self.xu = np.asarray(xl, dtype=float), np.asarray(xu, dtype=float)
        self.span = np.where(self.xu > self.xl, self.xu - self.xl, 1.0)
        self.handling = handling if handling is not None else DebHandling()
        self.step, self.min_step = float(step), float(min_step)
        self.u: np.ndarray | None = None  # incumbent, normalised
        self.f = np.inf
        self.G: np.ndarray | None = None
        self.move: np.ndarray | None = None  # last successful move (for the pattern point)
        # first_step: a wider first poll (1: every bound), repeated while it succeeds, then ``step``
        self.base_step = self.step
        self.epsilon0, self.epsilon_evaluations = float(epsilon), int(epsilon_evaluations)
        self.n_evaluated = 0  # poll points taken by update(), for the epsilon schedule
        if first_step is not None:
            self.step = float(first_step)

    def start(self, X: np.ndarray, F: np.ndarray, G: np.ndarray) -> None:
        """Take the best of (X, F, G) under Deb's rules as the incumbent."""
        i = int(deb_order(F, self.handling.violation(G))[0])
        self.u = (np.asarray(X[i], dtype=float) - self.xl) / self.span
        self.f = float(np.asarray(F).reshape(len(F), -1)[i, 0])
        self.G = np.atleast_2d(G)[i].copy()

    @property
    def x(self) -> np.ndarray:
        return self.xl + self.u * self.span

    def propose(self) -> np.ndarray:
        """The next poll (design vectors, (K, n)); empty once the step is below ``min_step``."""
        if self.step < self.min_step and self.epsilon() > 0.0:
            # converged while slight violations still counted as feasible: the incumbent may
            # break a limit, so the relaxation ends here and a search under Deb's rules restarts
            self.epsilon_evaluations = self.n_evaluated
            self.step, self.move = self.base_step, None
        if self.step < self.min_step:
            return np.zeros((0, self.u.size))
        pts = []
        if self.move is not None:
            pts.append(np.clip(self.u + self.move, 0.0, 1.0))
        for i in range(self.u.size):
            for s in (1.0, -1.0):
                p = self.u.copy()
                p[i] = min(max(p[i] + s * self.step, 0.0), 1.0)
                pts.append(p)
        U = np.unique(np.array(pts), axis=0)
        U = U[np.any(np.abs(U - self.u) > 0.0, axis=1)]
        return self.xl + U * self.span

    def epsilon(self) -> float:
        """The normalised violation that still counts as feasible now (0: Deb's rules)."""
        if self.epsilon0 <= 0.0 or self.n_evaluated >= self.epsilon_evaluations:
            return 0.0
        return self.epsilon0 * (1.0 - self.n_evaluated / self.epsilon_evaluations) ** 2

    def update(self, X: np.ndarray, F: np.ndarray, G: np.ndarray) -> bool:
        """Take the poll's results; True when the incumbent moved."""
        eps = self.epsilon()  # the level this poll was proposed under
        self.n_evaluated += len(X)
        F = np.asarray(F, dtype=float).reshape(len(X), -1)
        G = np.atleast_2d(np.asarray(G, dtype=float)).reshape(len(X), -1)
        allF = np.concatenate([[[self.f]], F])
        allG = np.concatenate([self.G[None, :], G])
        v = self.handling.violation(allG)
        if eps > 0.0:
            v = np.where(v <= eps, 0.0, v)
        best = int(deb_order(allF, v)[0])  # ties keep the incumbent (index 0)
        if best == 0:
            self.step = self.base_step if self.step > self.base_step else 0.5 * self.step
            self.move = None
            return False
        u_new = (np.asarray(X[best - 1], dtype=float) - self.xl) / self.span
        self.move = u_new - self.u
        self.u, self.f, self.G = u_new, float(allF[best, 0]), allG[best].copy()
        return True


class CompassSearchAlgorithm(Algorithm):
    """pymoo Algorithm running a :class:`CompassSearch` from ``x0`` (design vector) until its termination."""

    def __init__(self, x0: np.ndarray, step: float = 0.05, min_step: float = 1e-5, epsilon: float = 0.0,
                 epsilon_evaluations: int = 0, **kwargs):
        super().__init__(**kwargs)
        self.x0 = np.asarray(x0, dtype=float)
        self.step0, self.min_step = step, min_step
        self.epsilon, self.epsilon_evaluations = epsilon, epsilon_evaluations
        self.search: CompassSearch | None = None

    def _setup(self, problem, **kwargs):
        from rvw_framework.optimisation.constraint_handling import handling_of

        self.search = CompassSearch(problem.xl, problem.xu, handling_of(problem), self.step0, self.min_step,
                                    epsilon=self.epsilon, epsilon_evaluations=self.epsilon_evaluations)

    def _initialize_infill(self):
        return Population.new(X=np.clip(self.x0, self.problem.xl, self.problem.xu)[None, :])

    def _initialize_advance(self, infills=None, **kwargs):
        self.pop = infills
        self.search.start(infills.get("X"), infills.get("F"), population_G(infills))

    def _infill(self):
        X = self.search.propose()
        if len(X) == 0:
            self.termination.force_termination = True
            return None
        return Population.new(X=X)

    def _advance(self, infills=None, **kwargs):
        if infills is None or len(infills) == 0:
            return
        self.search.update(infills.get("X"), infills.get("F"), population_G(infills))
        self.pop = Population.merge(self.pop, infills)
        order = deb_order(self.pop.get("F"), self.search.handling.violation(population_G(self.pop)))
        self.pop = self.pop[order[:1]]

    def _set_optimum(self):
        self.opt = self.pop


class CompassSearchOptimiser(Configurable):
    """Compass search from ``x0`` (design variable values by name; missing names take the study's
    defaults), for ``max_evaluations``. ``step``: initial step, a fraction of each variable's range.
    ``epsilon`` / ``epsilon_fraction``: epsilon-level comparisons over the first ``epsilon_fraction``
    of the evaluations (see the module docstring; 0: Deb's rules throughout)."""

    def __init__(self, x0: Mapping[str, float] | None = None, max_evaluations: int = 2000, step: float = 0.05,
                 min_step: float = 1e-5, epsilon: float = 0.0, epsilon_fraction: float = 0.5):
        require(x0 is None or isinstance(x0, Mapping), "x0", x0, "a mapping of design variable names to values")
        require(isinstance(max_evaluations, int) and max_evaluations >= 1, "max_evaluations", max_evaluations,
                "an integer >= 1")
        require(0.0 < step <= 1.0, "step", step, "a fraction of the variable range in (0, 1] (1: the first poll tries every bound)")
        require(0.0 < min_step < step, "min_step", min_step, "a positive fraction below step")
        require_epsilon(epsilon, epsilon_fraction, ("epsilon", "epsilon_fraction"), "max_evaluations")
        self.x0 = dict(x0) if x0 is not None else None
        self.max_evaluations, self.step, self.min_step = max_evaluations, step, min_step
        self.epsilon, self.epsilon_fraction = epsilon, epsilon_fraction

    def algorithm(self, problem) -> CompassSearchAlgorithm:
        study = getattr(problem, "study", None)
        if study is not None:
            x0 = study.design_space.to_vector(self.x0 or {})
        else:
            x0 = np.array([self.x0[f"x{i + 1}"] for i in range(problem.n_var)]) if self.x0 else \
                0.5 * (problem.xl + problem.xu)
        return CompassSearchAlgorithm(x0, self.step, self.min_step, epsilon=self.epsilon,
                                      epsilon_evaluations=round(self.epsilon_fraction * self.max_evaluations))

    def termination(self):
        return ("n_evals", self.max_evaluations)


@hookimpl
def rvw_optimisers():
    yield Component("compass-search", CompassSearchOptimiser,
                    "compass (pattern) search under Deb's rules from a given design (local refinement)")

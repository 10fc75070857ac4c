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

With ``model_radii`` (multiples of the step, e.g. ``(0.5, 1, 2, 4, 8)``) every batch also holds
the points of a *search step* in the sense of the search-and-poll framework (A. J. Booker, J. E.
Dennis, P. D. Frank, D. B. Serafini, V. Torczon, M. W. Trosset, "A rigorous framework for
optimization of expensive functions by surrogates", Struct. Optim. 17 (1999) 1-13: any finite set
of trial points may precede the poll; convergence rests on the poll alone). They come from the
previous batch: every point of it that differs from the incumbent in one coordinate gives a
one-sided slope of the objective and of each constraint's G, up and down separately, and the
separable piecewise-linear model built from them (a move d = p - m, p, m >= 0, predicts
f + s+ . p + s- . m) is minimised subject to predicted G <= 0 by a linear program in the box of
each radius r x step (within the bounds). Why one-sided: the temperature constraints are maxima
over panels, with a kink at a design on its limit (a coordinate move either way can heat some
panel), which a smooth (least-squares or central-difference) linear model averages away; its
steps then break the limit they were meant to hold. The separable model is what allows a
coordinated move of several variables, each of which alone breaks a limit (the TPS knee station
down with the knee thickness up, README).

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


def require_model_radii(radii: object, name: str) -> tuple[float, ...]:
    """The search step's radii as a tuple of positive numbers (empty: no search step); a ValueError
    naming the field otherwise."""
    ok = isinstance(radii, (list, tuple)) and all(is_number(r) and r > 0.0 for r in radii)
    require(ok, name, radii, "a list of positive multiples of the compass step ([] for no model search step)")
    return tuple(float(r) for r in radii)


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
                 epsilon_evaluations: int = 0, model_radii: tuple[float, ...] = ()):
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
        self.model_radii = tuple(float(r) for r in model_radii)
        self.model_points = np.zeros((0, self.xl.size))  # the next batch's search-step points (normalised)
        self.model_successes = 0  # batches whose best point was a search-step point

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
        pts = list(self.model_points)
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
        allU = np.concatenate([self.u[None, :], (np.asarray(X, dtype=float) - self.xl) / self.span])
        moved = best > 0
        if moved:
            if self.model_points.size and np.any(np.all(np.abs(self.model_points - allU[best]) <= 1e-12, axis=1)):
                self.model_successes += 1
            self.move = allU[best] - self.u
            self.u, self.f, self.G = allU[best].copy(), float(allF[best, 0]), allG[best].copy()
        else:
            self.step = self.base_step if self.step > self.base_step else 0.5 * self.step
            self.move = None
        if self.model_radii:
            self.model_points = self._model_points(allU, allF, allG)
        return moved

    def _model_points(self, U: np.ndarray, F: np.ndarray, G: np.ndarray) -> np.ndarray:
        """The search step's points (normalised, (K, n)) around the incumbent, from the batch
        ``U`` (the previous incumbent first) with its objective ``F (K, 1)`` and ``G (K, m)``: the
        minimiser of the separable one-sided-slope model for each radius (see the module)."""
        from scipy.optimize import linprog

        n = self.u.size
        D = U - self.u
        Y = np.column_stack([F[:, 0] - self.f, G - self.G])
        one = (np.count_nonzero(D, axis=1) == 1) & np.all(np.isfinite(Y), axis=1)
        up = np.full((n, Y.shape[1]), np.nan)  # slopes per unit move up / down, [f, G...]
        down = np.full((n, Y.shape[1]), np.nan)
        rows = np.flatnonzero(one)
        var = np.argmax(D[rows] != 0.0, axis=1)
        h = D[rows, var]
        up[var[h > 0]] = Y[rows[h > 0]] / h[h > 0, None]
        down[var[h < 0]] = Y[rows[h < 0]] / -h[h < 0, None]
        has_up, has_down = ~np.isnan(up[:, 0]), ~np.isnan(down[:, 0])
        if not (has_up.any() or has_down.any()):
            return np.zeros((0, n))
        up[~has_up], down[~has_down] = 0.0, 0.0
        cost = np.concatenate([up[:, 0], down[:, 0]])
        A = np.hstack([up[:, 1:].T, down[:, 1:].T]) if Y.shape[1] > 1 else None
        b = -self.G if A is not None else None
        pts = []
        for c in self.model_radii:
            r = min(c * self.step, 1.0)
            hi = np.concatenate([np.where(has_up, np.minimum(r, 1.0 - self.u), 0.0),
                                 np.where(has_down, np.minimum(r, self.u), 0.0)])
            res = linprog(cost, A_ub=A, b_ub=b, bounds=np.column_stack([np.zeros(2 * n), hi]), method="highs")
            if res.status != 0 or not res.fun < -1e-9 * max(abs(self.f), 1.0):
                continue  # no predicted gain (or the model cannot meet the limits within r)
            pts.append(np.clip(self.u + res.x[:n] - res.x[n:], 0.0, 1.0))
        return np.unique(np.array(pts), axis=0) if pts else np.zeros((0, n))


class CompassSearchAlgorithm(Algorithm):
    """pymoo Algorithm running a :class:`CompassSearch` from ``x0`` (design vector) until its termination."""

    def __init__(self, x0: np.ndarray, step: float = 0.05, min_step: float = 1e-5, epsilon: float = 0.0,
                 epsilon_evaluations: int = 0, model_radii: tuple[float, ...] = (), **kwargs):
        super().__init__(**kwargs)
        self.model_radii = tuple(model_radii)
        self.x0 = np.asarray(x0, dtype=float)
        self.step0, self.min_step = step, min_step
        self.epsilon, self.epsilon_evaluations = epsilon, epsilon_evaluations
        self.search: CompassSearch | None = None

    def _setup(self, problem, **kwargs):
        from rvw_framework.optimisation.constraint_handling import handling_of

        self.search = CompassSearch(problem.xl, problem.xu, handling_of(problem), self.step0, self.min_step,
                                    epsilon=self.epsilon, epsilon_evaluations=self.epsilon_evaluations,
                                    model_radii=self.model_radii)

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
    of the evaluations (see the module docstring; 0: Deb's rules throughout). ``model_radii``: the
    model search step's radii as multiples of the step ([]: none)."""

    def __init__(self, x0: Mapping[str, float] | None = None, max_evaluations: int = 2000, step: float = 0.05,
                 min_step: float = 1e-5, epsilon: float = 0.0, epsilon_fraction: float = 0.5,
                 model_radii: list[float] | tuple[float, ...] = ()):
        require(x0 is None or isinstance(x0, Mapping), "x0", x0, "a mapping of design variable names to values")
        require(isinstance(max_evaluations, int) and max_evaluations >= 1, "max_evaluations", max_evaluations,
                "an integer >= 1")
        require(0.0 < step <= 1.0, "step", step, "a fraction of the variable range in (0, 1] (1: the first poll tries every bound)")
        require(0.0 < min_step < step, "min_step", min_step, "a positive fraction below step")
        require_epsilon(epsilon, epsilon_fraction, ("epsilon", "epsilon_fraction"), "max_evaluations")
        self.x0 = dict(x0) if x0 is not None else None
        self.max_evaluations, self.step, self.min_step = max_evaluations, step, min_step
        self.epsilon, self.epsilon_fraction = epsilon, epsilon_fraction
        self.model_radii = require_model_radii(model_radii, "model_radii")

    def algorithm(self, problem) -> CompassSearchAlgorithm:
        study = getattr(problem, "study", None)
        if study is not None:
            x0 = study.design_space.to_vector(self.x0 or {})
        else:
            x0 = np.array([self.x0[f"x{i + 1}"] for i in range(problem.n_var)]) if self.x0 else \
                0.5 * (problem.xl + problem.xu)
        return CompassSearchAlgorithm(x0, self.step, self.min_step, epsilon=self.epsilon,
                                      epsilon_evaluations=round(self.epsilon_fraction * self.max_evaluations),
                                      model_radii=self.model_radii)

    def termination(self):
        return ("n_evals", self.max_evaluations)


@hookimpl
def rvw_optimisers():
    yield Component("compass-search", CompassSearchOptimiser,
                    "compass (pattern) search under Deb's rules from a given design (local refinement)")

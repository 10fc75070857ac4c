"""Reliability quantities: constraints and objectives on the dispersed behaviour of a design.

Both are evaluated on the study's fixed common-random-number sample (``dispersions.crn_samples``
draws, K, the same for every design; see :mod:`rvw_framework.uncertainty.reliability`), so a GA
compares designs on identical draws. A design costs about K extra trajectory + heating + thermal
runs.

- ``dispersed_quantile`` (options ``of``: a scalar or per-panel quantity, its peak for per-panel
  ones; ``quantile`` in (0, 1), default 0.99; ``estimator``: ``normal`` (default) = mean + z_q s
  over the K draws, smooth in the design, standard error s sqrt(1/K + z_q^2 / (2 (K - 1))), exact
  for a normal response; ``empirical`` = the interpolated order statistic, distribution-free but
  stepwise and, for q beyond (K - 1)/K, just the largest draw). Use as a constraint, e.g. the 99th
  percentile of the peak wall temperature at most 1760 K.
- ``probability_of_success``: the fraction of the K draws meeting every ordinary constraint of the
  study (a failed draw meets none); standard error sqrt(p (1 - p) / K), resolution 1/K. Use as a
  constraint with ``bound: lower`` (e.g. at least 0.9) or as an objective to maximise.

The full, accurate picture of the chosen design is ``rvw montecarlo``.
"""
from __future__ import annotations

import math

import numpy as np

from rvw_framework import Component, hookimpl, require
from rvw_framework.evaluation.quantities import Quantity, StageResults


def _dispersed(results: StageResults):
    if results.dispersed is None:
        raise ValueError("a reliability quantity is computed from the CRN draws of a nominal evaluation (the study's "
                         "'dispersions' section), not within one dispersed sample")
    return results.dispersed


class DispersedQuantile(Quantity):
    """A quantile over the CRN draws of another quantity (its peak for per-panel ones), in its unit."""

    needs_dispersions = True
    description = ("quantile of a quantity over the dispersions' fixed CRN sample (options of, quantile, estimator; "
                   "normal estimator's standard error s sqrt(1/K + z^2/(2(K-1))))")

    def __init__(self, of: str = "max_wall_temperature", quantile: float = 0.99, estimator: str = "normal"):
        from rvw_framework.plugin.registry import create

        require(isinstance(quantile, (int, float)) and 0.0 < quantile < 1.0, "quantile", quantile, "a number in (0, 1)")
        require(estimator in ("normal", "empirical"), "estimator", estimator, "normal or empirical")
        require(isinstance(of, str) and of.replace("-", "_") not in ("dispersed_quantile", "probability_of_success"),
                "of", of, "the name of an ordinary quantity (e.g. max_wall_temperature, tps_outer_temperature)")
        self.of, self.quantile, self.estimator = of, float(quantile), estimator
        self.model = create("quantity", of)
        self.unit = self.model.unit
        self.needs = tuple(self.model.needs)
        self.sense = self.model.sense

    def options(self) -> dict:
        return {"of": self.of, "quantile": self.quantile, "estimator": self.estimator}

    def values(self, results: StageResults) -> np.ndarray:
        """The quantity on every CRN draw (K,)."""
        out = []
        for r in _dispersed(results).ok():
            v = self.model.value(r)
            out.append(float(np.max(v)) if getattr(self.model, "per_panel", False) else float(v))
        return np.array(out)

    def value(self, results: StageResults) -> float:
        v = self.values(results)
        if self.estimator == "empirical":
            return float(np.quantile(v, self.quantile))
        from scipy.stats import norm

        return float(np.mean(v) + norm.ppf(self.quantile) * np.std(v, ddof=1))

    def standard_error(self, results: StageResults) -> float:
        """The sampling standard error of the normal estimator (unit of the quantity)."""
        from scipy.stats import norm

        v = self.values(results)
        k, z = v.size, norm.ppf(self.quantile)
        return float(np.std(v, ddof=1) * math.sqrt(1.0 / k + z * z / (2.0 * (k - 1))))


class ProbabilityOfSuccess(Quantity):
    """The fraction of the CRN draws that meet every ordinary constraint of the study, -."""

    unit, needs, sense = "-", ("flight",), "max"
    needs_dispersions = True
    description = ("fraction of the dispersions' fixed CRN draws meeting every ordinary constraint "
                   "(standard error sqrt(p(1-p)/K))")

    def value(self, results: StageResults) -> float:
        return float(np.mean(_dispersed(results).feasible))

    def standard_error(self, results: StageResults) -> float:
        p, k = self.value(results), _dispersed(results).n
        return math.sqrt(p * (1.0 - p) / k)


@hookimpl
def rvw_quantities():
    yield Component("dispersed_quantile", DispersedQuantile, DispersedQuantile.description)
    yield Component("probability_of_success", ProbabilityOfSuccess, ProbabilityOfSuccess.description)

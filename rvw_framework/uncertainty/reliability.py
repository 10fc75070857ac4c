"""Reliability quantities inside an optimisation: every design is re-run on one fixed sample of the
study's dispersions (``dispersions.crn_samples`` draws, the study's seed and method), the same
sample for every design (common random numbers), so the GA compares designs on the same draws
and the quantity is a deterministic, smooth-ish function of the design.

Only the stages downstream of the perturbations are re-run per draw (trajectory, heating,
thermal); the shape, the TPS layout, the mass estimate and the aero table are computed once and
shared, the mass and aero hooks applied to them. The cost of a design is therefore about
``1 + K * (trajectory + heating + thermal) / (whole evaluation)`` evaluations.

Sampling error (stated by the quantities and ``docs/uncertainty.md``): a probability p estimated
from K draws has standard error sqrt(p (1 - p) / K) (0.075 at p = 0.9, K = 16); a normal-estimator
quantile mean + z_q s has standard error s sqrt(1/K + z_q^2 / (2 (K - 1))) (0.77 s at q = 0.99,
K = 16). Common random numbers make the *differences* between designs much more accurate than
that, which is what a search needs; check the chosen design with a full ``rvw montecarlo``.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from rvw_framework.evaluation.quantities import StageResults, evaluate_constraints

if TYPE_CHECKING:  # pragma: no cover
    from rvw_framework.evaluation.study import Study
    from rvw_framework.uncertainty.perturbation import Perturbation


@dataclass(frozen=True)
class DispersedResults:
    """A design's results on the CRN sample: per draw the stage results (None: that draw failed,
    its status says why) and whether it met every ordinary (non-reliability) constraint."""

    samples: tuple[StageResults | None, ...]
    statuses: tuple[str, ...]
    feasible: np.ndarray  # (K,) bool; a failed draw is not feasible

    @property
    def n(self) -> int:
        return len(self.samples)

    def ok(self) -> list[StageResults]:
        """The stage results of the draws that evaluated; raises ValueError naming the first
        failure when any draw failed (a quantile of the survivors would flatter the design)."""
        bad = [s for s in self.statuses if s != "ok"]
        if bad:
            raise ValueError(f"{len(bad)} of {self.n} dispersed draws failed ({bad[0]})")
        return [s for s in self.samples if s is not None]


_CRN_CACHE: dict[str, list["Perturbation"]] = {}


def crn_perturbations(study: "Study") -> list["Perturbation"]:
    """The study's fixed CRN sample as perturbations (cached per dispersions section and seed)."""
    d = study.dispersions
    key = json.dumps([study.config.get("dispersions"), study.seed])
    if key not in _CRN_CACHE:
        X = d.sample(d.crn_samples, study.seed)
        cols = d.columns
        _CRN_CACHE[key] = [d.perturbation(dict(zip(cols, row))) for row in X]
    return _CRN_CACHE[key]


def dispersed_results(study: "Study", run: Callable[[Any], StageResults]) -> DispersedResults:
    """Re-run the design on every CRN draw (``run(perturbation)`` -> StageResults) and check the
    study's ordinary constraints on each."""
    ordinary = [c for c in study.constraints if not getattr(c.model, "needs_dispersions", False)]
    samples: list[StageResults | None] = []
    statuses: list[str] = []
    feasible = []
    for p in crn_perturbations(study):
        try:
            r = run(p)
            values = evaluate_constraints(ordinary, r)
        except Exception as exc:  # a failed draw is data: it counts as not meeting the constraints
            samples.append(None)
            statuses.append(f"failed: {exc}")
            feasible.append(False)
            continue
        samples.append(r)
        statuses.append("ok")
        feasible.append(all(np.isfinite(v.margin) and v.margin >= 0.0 for v in values.values()))
    return DispersedResults(tuple(samples), tuple(statuses), np.array(feasible, dtype=bool))

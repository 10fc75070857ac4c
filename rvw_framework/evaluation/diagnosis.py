"""Feasibility diagnosis: which constraints a design violates, by how much and where, which design
bounds it sits on, and for a run, why nothing (or what) was feasible; in plain words.

Temperatures are reported as temperatures (the peak, in K) beside the count of panels over the
limit; the eq. (10) summed excess is labelled as what it is, a sum of excesses over panels (K).
Everything here is plain data (dicts and strings) so the terminal, the JSON output and the HTML
report show the same figures.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from rvw_framework.design_space import DesignSpace
from rvw_framework.evaluation.quantities import ConstraintSpec, StageResults
from rvw_framework.model import HEATING_REGIONS, Evaluation

#: A design variable within this fraction of its range from a bound counts as on the bound.
ACTIVE_BOUND_FRACTION = 1e-3


@dataclass(frozen=True)
class ConstraintDiagnosis:
    """One constraint of one design. value/limit in ``unit``; for per-panel constraints ``peak`` (unit)
    and ``count_over`` of ``count`` panels, and the worst panels as (index, value, heating region)."""

    name: str
    value: float
    limit: float
    unit: str
    margin: float
    satisfied: bool
    aggregate: str | None = None
    peak: float | None = None
    count_over: int | None = None
    count: int | None = None
    worst_panels: tuple[tuple[int, float, str], ...] = ()

    @property
    def excess_fraction(self) -> float:
        """How far past the limit, as a fraction of it (the peak for per-panel constraints); <= 0 met."""
        shown = self.peak if self.peak is not None else self.value
        return (shown - self.limit) / self.limit if self.limit else float("nan")

    def describe(self) -> str:
        """One line in plain words, e.g. 'peak 2121.9 K vs limit 1760 K (+20.6 %), 36 of 1920 panels over'."""
        if self.peak is not None:
            where = ""
            if self.worst_panels:
                regions = sorted({r for _, _, r in self.worst_panels if r})
                where = f" (hottest: panel {self.worst_panels[0][0]}" + (f", {'/'.join(regions)}" if regions else "") + ")"
            words = (f"peak {self.peak:.6g} {self.unit} vs limit {self.limit:.6g} {self.unit} "
                     f"({100 * self.excess_fraction:+.1f} %), {self.count_over} of {self.count} panels over{where}")
            if self.aggregate == "sum":
                words += f"; eq. (10) summed excess {self.value:.6g} {self.unit} over panels"
            return words
        return f"{self.value:.6g} {self.unit} vs limit {self.limit:.6g} {self.unit} ({100 * self.excess_fraction:+.1f} %)"

    def as_dict(self) -> dict[str, Any]:
        return {"name": self.name, "value": self.value, "limit": self.limit, "unit": self.unit,
                "margin": self.margin, "satisfied": self.satisfied, "aggregate": self.aggregate, "peak": self.peak,
                "count_over": self.count_over, "count": self.count,
                "worst_panels": [list(p) for p in self.worst_panels], "describe": self.describe()}


@dataclass(frozen=True)
class ActiveBound:
    """A design variable at (within :data:`ACTIVE_BOUND_FRACTION` of its range of) a bound."""

    name: str
    value: float
    bound: str  # "lower" or "upper"
    unit: str = ""

    def describe(self) -> str:
        return f"{self.name} = {self.value:.6g} {self.unit}".rstrip() + f" ({self.bound} bound)"


@dataclass(frozen=True)
class DesignDiagnosis:
    """The feasibility of one design, constraint by constraint, and the bounds it sits on."""

    status: str
    feasible: bool
    constraints: tuple[ConstraintDiagnosis, ...] = ()
    active_bounds: tuple[ActiveBound, ...] = ()

    @property
    def violated(self) -> list[ConstraintDiagnosis]:
        return [c for c in self.constraints if not c.satisfied]

    def verdict(self) -> str:
        """A sentence or two: feasible or not, and why."""
        if self.status != "ok":
            return f"The design could not be evaluated ({self.status})."
        if self.feasible:
            tight = min(self.constraints, key=lambda c: c.margin, default=None)
            out = "Feasible: every constraint is met."
            if tight is not None:
                out += f" Tightest: {tight.name}, {tight.describe()}."
            return out
        parts = [f"{c.name}: {c.describe()}" for c in self.violated]
        return f"Infeasible: {len(parts)} constraint(s) violated. " + "; ".join(parts) + "."

    def as_dict(self) -> dict[str, Any]:
        return {"status": self.status, "feasible": self.feasible, "verdict": self.verdict(),
                "constraints": [c.as_dict() for c in self.constraints],
                "active_bounds": [{"name": b.name, "value": b.value, "bound": b.bound, "unit": b.unit}
                                  for b in self.active_bounds]}


def percent_against(value: float, reference: float) -> float:
    """``value`` against ``reference`` in per cent (e.g. a run's mass against a reference design's);
    NaN where the reference is not a positive number (a toy study, a failed evaluation)."""
    return 100.0 * (value / reference - 1.0) if reference > 0.0 else float("nan")


def active_bounds(design: Mapping[str, float], space: DesignSpace,
                  fraction: float = ACTIVE_BOUND_FRACTION) -> list[ActiveBound]:
    """The free variables of ``design`` at a bound of ``space`` (fixed variables are not listed)."""
    out = []
    for v in space.free:
        x = float(design.get(v.name, v.default))
        tol = fraction * (v.upper - v.lower)
        if x <= v.lower + tol:
            out.append(ActiveBound(v.name, x, "lower", v.unit))
        elif x >= v.upper - tol:
            out.append(ActiveBound(v.name, x, "upper", v.unit))
    return out


def _worst_panels(spec: ConstraintSpec, results: StageResults, n: int) -> tuple[tuple[int, float, str], ...]:
    per = np.asarray(spec.model.value(results), dtype=float)
    limit = spec.limit
    if limit == "material":  # every panel against its own material's limit: rank by the ratio
        per = per / np.asarray(spec.model.material_limit_K(results), dtype=float)
        limit = 1.0
    order = np.argsort(-per, kind="stable")[:n]
    region = getattr(results.heating, "region", None)
    name = (lambda i: HEATING_REGIONS[int(region[i])]) if region is not None else (lambda i: "")
    return tuple((int(i), float(per[i]), name(i)) for i in order if per[i] > limit)


def diagnose(evaluation: Evaluation, specs: Sequence[ConstraintSpec], space: DesignSpace | None = None,
             worst: int = 5) -> DesignDiagnosis:
    """Diagnose one evaluation: each constraint's value, limit, margin, and for per-panel constraints
    the peak, the count over the limit and the ``worst`` panels over it."""
    results = StageResults.of(evaluation)
    rows = []
    for spec in specs:
        c = evaluation.constraints.get(spec.name)
        if c is None:
            continue
        panels: tuple[tuple[int, float, str], ...] = ()
        if c.peak is not None and c.count_over:
            panels = _worst_panels(spec, results, worst)
        rows.append(ConstraintDiagnosis(spec.name, c.value, c.limit, c.unit, c.margin, c.satisfied, c.aggregate,
                                        c.peak, c.count_over, c.count, panels))
    bounds = tuple(active_bounds(evaluation.design, space)) if space is not None else ()
    return DesignDiagnosis(evaluation.status, evaluation.feasible, tuple(rows), bounds)


@dataclass
class RunDiagnosis:
    """What a run's archive says about feasibility: how many designs were evaluated, failed, feasible;
    per constraint, the share of evaluated designs that met it and the best value any reached."""

    n_evaluated: int
    n_failed: int
    n_feasible: int
    per_constraint: dict[str, dict[str, Any]] = field(default_factory=dict)
    failure_reasons: dict[str, int] = field(default_factory=dict)

    def verdict(self) -> str:
        if self.n_evaluated == 0:
            return "No design was evaluated."
        ok = self.n_evaluated - self.n_failed
        head = (f"{self.n_feasible} of {self.n_evaluated} designs feasible" if self.n_feasible
                else f"No feasible design in {self.n_evaluated} evaluations")
        if self.n_failed:
            top = ", ".join(f"{r} ({n})" for r, n in list(self.failure_reasons.items())[:3])
            head += f"; {self.n_failed} failed to evaluate: {top}"
        if self.n_feasible or ok == 0:
            return head + "."
        never = [n for n, s in self.per_constraint.items() if s["met"] == 0]
        parts = []
        for name in never or [n for n, s in self.per_constraint.items() if s["met"] < ok]:
            s = self.per_constraint[name]
            best = s["best_peak"] if s["best_peak"] is not None else s["best_value"]
            label = "lowest peak" if s["best_peak"] is not None else "best value"
            parts.append(f"{name} was met by {s['met']} of {ok} designs ({label} {best:.6g} {s['unit']} vs "
                         f"limit {s['limit']:.6g} {s['unit']})")
        return head + ". " + "; ".join(parts) + "."

    def as_dict(self) -> dict[str, Any]:
        return {"n_evaluated": self.n_evaluated, "n_failed": self.n_failed, "n_feasible": self.n_feasible,
                "per_constraint": self.per_constraint, "failure_reasons": self.failure_reasons,
                "verdict": self.verdict()}


def diagnose_records(records: Sequence[Mapping[str, Any]]) -> RunDiagnosis:
    """Diagnose a run from its archived records (``constraints``: name -> value, limit, margin, unit,
    and peak for per-panel constraints; ``status``; ``feasible``)."""
    failed = [r for r in records if r.get("status") != "ok"]
    ok = [r for r in records if r.get("status") == "ok"]
    reasons: dict[str, int] = {}
    for r in failed:
        reason = str(r.get("status", "")).removeprefix("failed:").strip().split(":")[0] or "unknown"
        reasons[reason] = reasons.get(reason, 0) + 1
    per: dict[str, dict[str, Any]] = {}
    for r in ok:
        for name, c in (r.get("constraints") or {}).items():
            s = per.setdefault(name, {"met": 0, "unit": c.get("unit", ""), "limit": c.get("limit"),
                                      "best_value": None, "best_peak": None})
            margin = c.get("margin")
            if margin is not None and margin >= 0:
                s["met"] += 1
            v, peak = c.get("value"), c.get("peak")
            bound_lower = c.get("bound") == "lower"
            if v is not None and (s["best_value"] is None or (v > s["best_value"] if bound_lower else v < s["best_value"])):
                s["best_value"] = float(v)
            if peak is not None and (s["best_peak"] is None or peak < s["best_peak"]):
                s["best_peak"] = float(peak)
    return RunDiagnosis(len(records), len(failed), sum(1 for r in ok if r.get("feasible")), per,
                        dict(sorted(reasons.items(), key=lambda kv: -kv[1])))

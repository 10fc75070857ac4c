"""Measures of one benchmark cell (one optimiser, constraint handling and seed), read from its run archive.

Definitions (every count is of evaluations the optimiser *requested*, its budget count, unless
said otherwise; the archive keeps each distinct design once):

feasibility rate
    feasible distinct designs / distinct designs evaluated (0..1).
evaluations to first feasible
    the request count at which the first feasible design was asked for: the evaluations of the
    generations before it plus its position in its generation's batch (None: never).
best feasible objective
    the best value of the study's first objective over the feasible designs (its own unit: kg for
    ``mass``; the best is the smallest, or the largest for an objective of sense ``max``).
least violation
    the smallest total normalised constraint violation seen so far, sum_j max(0, g_j - 1)
    (dimensionless, eq. (10)'s g; 0 once a design is feasible, inf while every design failed).
anytime curve
    per completed generation: evaluations so far, best feasible objective so far, least violation
    so far, that generation's feasible share, and for multi-objective runs the feasible
    objective vectors (for the hypervolume, which needs a reference shared by all cells:
    :func:`add_hypervolume`).
"""
from __future__ import annotations

import json
import math
import sqlite3
from contextlib import closing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pandas as pd

from rvw_framework.optimisation.run_folder import ARCHIVE_NAME

#: Columns of a cell's per-generation curve (:attr:`CellMeasures.curve`).
CURVE_COLUMNS = ("generation", "n_evals", "best_feasible_objective", "best_feasible_mass_kg", "least_violation",
                 "feasible_fraction", "n_feasible", "hypervolume", "wall_time_s")


@dataclass
class CellMeasures:
    """The measures of one (optimiser, handling, seed) cell; see the module docstring for definitions."""

    optimiser: str
    handling: str
    seed: int
    run_dir: Path
    status: str                       # the archive's run status: finished, running, interrupted, failed
    objective_names: list[str]
    objective_senses: list[str]       # "min" / "max" per objective
    n_evals: int                      # evaluations requested (the budget count)
    n_evaluated: int                  # distinct designs evaluated (archive rows)
    n_feasible: int                   # distinct feasible designs
    evals_to_first_feasible: int | None
    best_feasible_objective: float | None   # first objective, its own unit
    least_violation: float            # dimensionless; 0 when a feasible design was found
    curve: pd.DataFrame               # one row per completed generation, columns CURVE_COLUMNS
    feasible_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))  # (k, n_obj) objective values
    feasible_generation: np.ndarray = field(default_factory=lambda: np.zeros(0, int))  # generation of each point

    @property
    def objective(self) -> str:
        return self.objective_names[0] if self.objective_names else "mass"

    @property
    def sense(self) -> str:
        return self.objective_senses[0] if self.objective_senses else "min"

    @property
    def feasibility_rate(self) -> float:
        return self.n_feasible / self.n_evaluated if self.n_evaluated else 0.0

    @property
    def label(self) -> str:
        return f"{self.optimiser} ({self.handling})"

    def summary(self) -> dict[str, Any]:
        """The cell's scalar measures as plain data (one row of ``cells.csv``)."""
        last = self.curve.iloc[-1] if len(self.curve) else None
        return {
            "optimiser": self.optimiser, "handling": self.handling, "seed": self.seed, "status": self.status,
            "objective": self.objective, "n_evals": self.n_evals, "n_evaluated": self.n_evaluated,
            "n_feasible": self.n_feasible, "feasibility_rate": self.feasibility_rate,
            "evals_to_first_feasible": self.evals_to_first_feasible,
            "best_feasible_objective": self.best_feasible_objective,
            "least_violation": self.least_violation,
            "final_hypervolume": None if last is None or not np.isfinite(last["hypervolume"]) else float(last["hypervolume"]),
            "wall_time_s": None if last is None or not np.isfinite(last["wall_time_s"]) else float(last["wall_time_s"]),
            "run_dir": str(self.run_dir),
        }


def violation(g: Sequence[float | None] | None, status: str) -> float:
    """Total normalised violation sum_j max(0, g_j - 1) of one record; inf for a failed one."""
    if not str(status).startswith("ok") or g is None or any(v is None for v in g):
        return math.inf
    return float(sum(max(0.0, float(v) - 1.0) for v in g))


def _json(text: str | None, default: Any = None) -> Any:
    if text is None or text == "":
        return default
    try:
        return json.loads(text)
    except ValueError:
        return default


def _senses(meta: dict[str, str], names: list[str]) -> list[str]:
    """Objective senses: stored by the run (rvw >= this version), else from the study configuration
    (a mapping entry's ``sense``), else "min"."""
    stored = _json(meta.get("objective_senses"))
    if isinstance(stored, list) and len(stored) == len(names):
        return [str(s) for s in stored]
    cfg = _json(meta.get("config_json"), {}) or {}
    obj = cfg.get("objective") if isinstance(cfg, dict) else None
    if isinstance(obj, dict):
        return [str((obj.get(n) or {}).get("sense") or "min") for n in names]
    return ["min"] * len(names)


def read_cell(run_dir: str | Path) -> CellMeasures:
    """The measures of the run in ``run_dir`` (its ``archive.sqlite``, opened read-only so a live
    run can be read). Generations not yet completed (a killed run) are left out of the curve."""
    run_dir = Path(run_dir)
    path = run_dir / ARCHIVE_NAME
    if not path.is_file():
        raise FileNotFoundError(f"{run_dir} holds no {ARCHIVE_NAME}: not a run folder (or the run never started)")
    with closing(sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=30.0)) as db:
        meta = dict(db.execute("SELECT key, value FROM run").fetchall())
        gens = db.execute("SELECT generation, n_evals, best_feasible_mass_kg, feasible_fraction, wall_time_s "
                          "FROM generations ORDER BY generation").fetchall()
        rows = db.execute("SELECT generation, batch_index, objectives_json, g_json, feasible, status, mass_kg "
                          "FROM evaluations ORDER BY generation, batch_index, id").fetchall()
    names = [str(n) for n in (_json(meta.get("objective_names")) or [])]
    if not names:
        names = sorted({k for r in rows for k in (_json(r[2], {}) or {})})[:1] or ["mass"]
    senses = _senses(meta, names)
    sign0 = -1.0 if senses[0] == "max" else 1.0
    cfg = _json(meta.get("config_json"), {}) or {}
    handling = meta.get("constraint_handling") or ((cfg.get("optimiser") or {}).get("constraint_handling") if
                                                   isinstance(cfg, dict) else None) or "penalty"

    # per generation: the rows first evaluated in it (the archive keeps a design under the
    # generation that first asked for it, which is what a best-so-far curve needs)
    by_gen: dict[int, list[tuple]] = {}
    for r in rows:
        by_gen.setdefault(int(r[0]), []).append(r)
    if not gens:  # a run killed in its first generation, or an archive without generation rows
        n = 0
        gens = []
        for g in sorted(by_gen):
            n += len(by_gen[g])
            gens.append((g, n, None, float(np.mean([bool(x[4]) for x in by_gen[g]])), math.nan))

    best = math.inf       # sign0 * first objective (minimised)
    best_mass = math.inf
    least = math.inf
    n_feas = 0
    first_feasible: int | None = None
    prev_evals = 0
    points: list[list[float]] = []
    point_gen: list[int] = []
    curve = []
    done = {int(g[0]) for g in gens}
    for g, n_evals, _, frac, wall in gens:
        g = int(g)
        for _, batch_index, obj_text, g_text, feasible, status, mass in by_gen.get(g, []):
            v = violation(_json(g_text, []), status)
            if bool(feasible):
                v = 0.0
                n_feas += 1
                obj = _json(obj_text, {}) or {}
                if first_feasible is None:
                    first_feasible = min(prev_evals + int(batch_index) + 1, int(n_evals))
                vals = [obj.get(k) for k in names]
                if all(isinstance(x, (int, float)) and np.isfinite(x) for x in vals):
                    best = min(best, sign0 * float(vals[0]))
                    points.append([float(x) for x in vals])
                    point_gen.append(g)
                if mass is not None and np.isfinite(mass):
                    best_mass = min(best_mass, float(mass))
            least = min(least, v)
        curve.append({
            "generation": g, "n_evals": int(n_evals),
            "best_feasible_objective": sign0 * best if np.isfinite(best) else math.nan,
            "best_feasible_mass_kg": best_mass if np.isfinite(best_mass) else math.nan,
            "least_violation": least, "feasible_fraction": float(frac) if frac is not None else math.nan,
            "n_feasible": n_feas, "hypervolume": math.nan,
            "wall_time_s": float(wall) if wall is not None else math.nan,
        })
        prev_evals = int(n_evals)
    n_evaluated = sum(len(v) for g, v in by_gen.items() if g in done)
    return CellMeasures(
        optimiser=str(meta.get("optimiser") or (cfg.get("optimiser") or {}).get("use", "?")),
        handling=str(handling), seed=int(meta.get("seed") or cfg.get("seed") or 0), run_dir=run_dir,
        status=str(meta.get("status", "?")), objective_names=names, objective_senses=senses,
        n_evals=prev_evals, n_evaluated=n_evaluated, n_feasible=n_feas, evals_to_first_feasible=first_feasible,
        best_feasible_objective=sign0 * best if np.isfinite(best) else None, least_violation=least,
        curve=pd.DataFrame(curve, columns=list(CURVE_COLUMNS)),
        feasible_points=np.array(points, dtype=float).reshape(-1, len(names)),
        feasible_generation=np.array(point_gen, dtype=int),
    )


def non_dominated(F: np.ndarray) -> np.ndarray:
    """The rows of ``F`` (minimised objectives) that no other row dominates (duplicates kept once)."""
    F = np.unique(np.asarray(F, dtype=float).reshape(len(F), -1), axis=0) if len(F) else np.asarray(F, float)
    if len(F) <= 1:
        return F
    keep = np.ones(len(F), dtype=bool)
    for i in range(len(F)):
        dominated = np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1)
        keep[i] = not dominated.any()
    return F[keep]


def hypervolume_frame(cells: Sequence[CellMeasures]) -> tuple[np.ndarray, np.ndarray] | None:
    """(ideal, nadir) of the feasible objective vectors of all ``cells``, minimised form (sign
    applied); the hypervolume normalises each objective to [0, 1] between them and uses the
    reference point 1.1 on every axis. None for single-objective cells or nothing feasible."""
    multi = [c for c in cells if len(c.objective_names) > 1 and len(c.feasible_points)]
    if not multi:
        return None
    signs = np.array([-1.0 if s == "max" else 1.0 for s in multi[0].objective_senses])
    allF = np.concatenate([c.feasible_points * signs for c in multi])
    ideal, nadir = allF.min(axis=0), allF.max(axis=0)
    return ideal, np.where(nadir > ideal, nadir, ideal + 1.0)


def add_hypervolume(cells: Sequence[CellMeasures]) -> tuple[np.ndarray, np.ndarray] | None:
    """Fill the ``hypervolume`` column of every multi-objective cell's curve: pymoo's HV of the
    feasible non-dominated set found so far, objectives normalised by :func:`hypervolume_frame`
    (dimensionless; the largest possible value is 1.1^m). Returns that frame."""
    frame = hypervolume_frame(cells)
    if frame is None:
        return None
    from pymoo.indicators.hv import HV

    ideal, nadir = frame
    m = len(ideal)
    hv = HV(ref_point=np.full(m, 1.1))
    for c in cells:
        if len(c.objective_names) != m:
            continue
        signs = np.array([-1.0 if s == "max" else 1.0 for s in c.objective_senses])
        F = (c.feasible_points * signs - ideal) / (nadir - ideal) if len(c.feasible_points) else np.zeros((0, m))
        values = []
        front = np.zeros((0, m))
        for g in c.curve["generation"]:
            new = F[c.feasible_generation == g]
            if len(new):
                front = non_dominated(np.concatenate([front, new]))
            values.append(float(hv(front)) if len(front) else 0.0)
        c.curve["hypervolume"] = values
    return frame


def pareto_front(cell: CellMeasures) -> np.ndarray:
    """The cell's feasible non-dominated objective vectors in their own units, sorted by the first."""
    if not len(cell.feasible_points):
        return cell.feasible_points
    signs = np.array([-1.0 if s == "max" else 1.0 for s in cell.objective_senses])
    front = non_dominated(cell.feasible_points * signs) * signs
    return front[np.argsort(front[:, 0])]

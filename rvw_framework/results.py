"""Reading rvw's results into pandas: a run folder (``rvw run``) or a benchmark folder (``rvw benchmark``).

In the manner of Optuna's ``trials_dataframe()``::

    from rvw_framework.results import read_run, read_benchmark

    run = read_run("runs/paper")
    run.evaluations          # DataFrame, one row per evaluated design
    run.history              # DataFrame, one row per generation
    run.best                 # dict: the best feasible design (or the least violating one)
    run.pareto               # DataFrame: the feasible non-dominated designs (all objectives)

    bench = read_benchmark("runs/paper/benchmark")
    bench.table              # tidy DataFrame, one row per optimiser, handling, seed and generation
    bench.cells              # one row per (optimiser, handling, seed) cell
    bench.summary            # one row per optimiser (and handling)
    bench.verdicts           # the rank tests in plain words

Columns of ``evaluations`` (all SI; names carry their unit where they have one):
``id`` (completion order), ``generation``, ``batch_index``, ``status`` ("ok" or "failed: <stage>:
<reason>"), ``feasible`` (bool: ok and every constraint met), ``violation`` (sum_j max(0, g_j - 1),
dimensionless; inf for a failed design), ``mass_kg``, ``wall_time_s``, then ``design.<name>`` for
every design variable (its own unit: m, deg, ...), ``objective.<name>`` for every objective (kg
for mass, m for downrange), and per constraint ``constraint.<name>.value`` / ``.limit`` (the
constraint's unit: Pa, K, -), ``.margin`` (1 - value / limit for an upper bound; >= 0 is met) and
``g.<name>`` (normalised, feasible when <= 1).

The archive is opened read-only, so a live run can be read.
"""
from __future__ import annotations

import json
import math
import sqlite3
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from rvw_framework.optimisation.run_folder import ARCHIVE_NAME, BEST_NAME


def _json(text: Any, default: Any = None) -> Any:
    if text is None or text == "":
        return default
    try:
        return json.loads(text)
    except (TypeError, ValueError):
        return default


@dataclass
class RunResults:
    """A run folder read into pandas (see the module docstring for the columns)."""

    path: Path
    meta: dict[str, Any]
    evaluations: pd.DataFrame
    history: pd.DataFrame
    best: dict[str, Any] | None

    @property
    def design_names(self) -> list[str]:
        return [str(n) for n in self.meta.get("design_names") or []]

    @property
    def objective_names(self) -> list[str]:
        return [str(n) for n in self.meta.get("objective_names") or []]

    @property
    def objective_senses(self) -> list[str]:
        senses = self.meta.get("objective_senses")
        return [str(s) for s in senses] if isinstance(senses, list) else ["min"] * len(self.objective_names)

    @property
    def feasible(self) -> pd.DataFrame:
        """The feasible evaluations."""
        return self.evaluations[self.evaluations["feasible"]]

    @property
    def pareto(self) -> pd.DataFrame:
        """The feasible designs no other feasible design dominates on every objective (the single
        best for a single-objective run), sorted by the first objective."""
        from rvw_framework.benchmark.measures import non_dominated

        cols = [f"objective.{n}" for n in self.objective_names]
        feas = self.feasible.dropna(subset=cols)
        if feas.empty or not cols:
            return feas
        signs = np.array([-1.0 if s == "max" else 1.0 for s in self.objective_senses])
        F = feas[cols].to_numpy(float) * signs
        front = non_dominated(F)
        keep = np.array([any(np.array_equal(f, p) for p in front) for f in F])
        out = feas[keep].drop_duplicates(subset=cols)
        return out.sort_values(cols[0], ascending=self.objective_senses[0] != "max")


def read_run(path: str | Path) -> RunResults:
    """Read the run folder ``path`` (its ``archive.sqlite`` and ``best.json``)."""
    path = Path(path)
    arch = path / ARCHIVE_NAME
    if not arch.is_file():
        raise FileNotFoundError(f"{path} holds no {ARCHIVE_NAME}: not an rvw run folder (rvw run STUDY --out {path})")
    with closing(sqlite3.connect(f"file:{arch}?mode=ro", uri=True, timeout=30.0)) as db:
        meta_raw = dict(db.execute("SELECT key, value FROM run").fetchall())
        rows = db.execute("SELECT id, generation, batch_index, status, feasible, mass_kg, wall_time_s, design_json, "
                          "objectives_json, constraints_json, g_json FROM evaluations "
                          "ORDER BY generation, batch_index, id").fetchall()
        history = pd.read_sql_query("SELECT * FROM generations ORDER BY generation", db)
    meta = {k: (_json(v, v) if k.endswith(("_names", "_senses")) else v) for k, v in meta_raw.items()}
    constraint_names = [str(n) for n in meta.get("constraint_names") or []]
    records = []
    for rid, gen, bi, status, feas, mass, wall, d, o, c, g in rows:
        rec: dict[str, Any] = {"id": rid, "generation": gen, "batch_index": bi, "status": status,
                               "feasible": bool(feas), "mass_kg": math.nan if mass is None else float(mass),
                               "wall_time_s": math.nan if wall is None else float(wall)}
        gv = _json(g, []) or []
        ok = str(status).startswith("ok") and gv and all(v is not None for v in gv)
        rec["violation"] = float(sum(max(0.0, float(v) - 1.0) for v in gv)) if ok else math.inf
        for k, v in (_json(d, {}) or {}).items():
            rec[f"design.{k}"] = v
        for k, v in (_json(o, {}) or {}).items():
            rec[f"objective.{k}"] = v
        for k, cv in (_json(c, {}) or {}).items():
            for field in ("value", "limit", "margin"):
                rec[f"constraint.{k}.{field}"] = (cv or {}).get(field)
        for k, v in zip(constraint_names, gv):
            rec[f"g.{k}"] = v
        records.append(rec)
    evaluations = pd.DataFrame(records)
    if evaluations.empty:
        evaluations = pd.DataFrame(columns=["id", "generation", "batch_index", "status", "feasible", "mass_kg",
                                            "wall_time_s", "violation"])
    for col in ("best_design_json", "best_objectives_json"):
        if col in history:
            parsed = history.pop(col).map(lambda t: _json(t, None) or {})
            prefix = "best_design." if col == "best_design_json" else "best_objective."
            expanded = pd.DataFrame(list(parsed), index=history.index).add_prefix(prefix)
            history = pd.concat([history, expanded], axis=1)
    best = None
    if (path / BEST_NAME).is_file():
        best = _json((path / BEST_NAME).read_text())
    return RunResults(path, meta, evaluations, history, best)


@dataclass
class BenchmarkTables:
    """A benchmark folder read into pandas."""

    path: Path
    table: pd.DataFrame       # tidy: optimiser, handling, seed, objective, generation, n_evals, ...
    cells: pd.DataFrame       # one row per cell: feasibility rate, evaluations to first feasible, best, ...
    summary: pd.DataFrame     # one row per optimiser (and handling)
    tests: pd.DataFrame       # the pairwise rank tests (measure, a, b, p_value, p_holm, better, verdict)

    @property
    def verdicts(self) -> list[str]:
        return list(self.tests["verdict"]) if "verdict" in self.tests else []

    def run(self, optimiser: str, seed: int, handling: str | None = None) -> RunResults:
        """The run folder of one cell, read with :func:`read_run`."""
        rows = self.cells[(self.cells["optimiser"] == optimiser) & (self.cells["seed"] == seed)]
        if handling is not None:
            rows = rows[rows["handling"] == handling]
        if rows.empty:
            raise KeyError(f"no cell optimiser={optimiser!r} seed={seed} handling={handling!r} in {self.path}; "
                           f"cells: {sorted(set(zip(self.cells['optimiser'], self.cells['seed'])))}")
        return read_run(rows["run_dir"].iloc[0])


def read_benchmark(path: str | Path) -> BenchmarkTables:
    """Read the benchmark folder ``path``: every cell's archive below ``path/runs`` is measured
    afresh (so a benchmark still running, or killed, can be read; see
    :mod:`rvw_framework.benchmark.measures` for the definitions)."""
    from rvw_framework.benchmark.analysis import load_benchmark

    res = load_benchmark(path)
    if not res.cells:
        raise FileNotFoundError(f"{path} holds no benchmark cells (no run archives below it)")
    tests = pd.DataFrame([{**t.__dict__, "verdict": t.verdict()} for t in res.tests])
    return BenchmarkTables(Path(path), res.tidy(), res.cells_frame(), pd.DataFrame(res.summary()), tests)

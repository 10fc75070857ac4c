"""Reading a run folder written by ``rvw run`` (schema: :mod:`rvw_framework.optimisation.archive`).

The archive is opened read-only (``mode=ro``), so a report can be written while the run is still
going. Without an archive the per-generation rows come from ``history.csv``.
"""
from __future__ import annotations

import csv
import json
import math
import sqlite3
from contextlib import closing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from rvw_framework.optimisation.run_folder import ARCHIVE_NAME as ARCHIVE
from rvw_framework.optimisation.run_folder import BEST_NAME as BEST
from rvw_framework.optimisation.run_folder import HISTORY_NAME as HISTORY
from rvw_framework.optimisation.run_folder import STUDY_NAME as STUDY

_GEN_COLUMNS = {"generation", "n_evals", "n_new", "best_feasible_mass_kg", "feasible_fraction",
                "best_design_json", "best_objectives_json", "wall_time_s", "completed", "best_is_feasible"}


@dataclass
class Generation:
    """One generation's summary: cumulative evaluations, best feasible mass so far (NaN: none yet),
    feasible share of the generation, and the design of the best so far (None: none recorded)."""

    generation: int
    n_evals: int
    best_feasible_mass_kg: float
    feasible_fraction: float
    best_design: dict[str, float] | None
    wall_time_s: float = float("nan")
    lightest_kg: float = float("nan")     # lightest design evaluated in this generation, any constraint state


@dataclass
class RunData:
    """What a report needs from a run folder."""

    run_dir: Path
    meta: dict[str, Any] = field(default_factory=dict)
    generations: list[Generation] = field(default_factory=list)
    best: dict[str, Any] | None = None
    n_evaluations: int = 0
    n_feasible: int = 0
    n_failed: int = 0

    @property
    def study_path(self) -> Path:
        return self.run_dir / STUDY

    @property
    def design_names(self) -> list[str]:
        names = self.meta.get("design_names")
        if isinstance(names, list):
            return [str(n) for n in names]
        for g in self.generations:
            if g.best_design:
                return list(g.best_design)
        return list(self.optimum_design() or {})

    def generation(self, g: int) -> Generation | None:
        for row in self.generations:
            if row.generation == g:
                return row
        return None

    def optimum_design(self) -> dict[str, float] | None:
        """The best design of the run: ``best.json``'s design, else the last generation's best."""
        if self.best:
            d = self.best.get("design")
            if not isinstance(d, dict) and isinstance(self.best.get("summary"), dict):
                d = self.best["summary"].get("design")
            if isinstance(d, dict) and d:
                return {k: float(v) for k, v in d.items() if v is not None}
        for row in reversed(self.generations):
            if row.best_design:
                return dict(row.best_design)
        return None

    def optimum_generation(self) -> int | None:
        """First generation whose best-so-far design is the optimum (the paper's 'found at gen. 77')."""
        opt = self.optimum_design()
        if opt is None:
            return None
        for row in self.generations:
            if row.best_design and all(math.isclose(row.best_design.get(k, math.nan), v, rel_tol=1e-12, abs_tol=1e-15)
                                       for k, v in opt.items() if k in row.best_design):
                return row.generation
        return None


def _f(v: Any) -> float:
    try:
        return float("nan") if v is None or v == "" else float(v)
    except (TypeError, ValueError):
        return float("nan")


def _json(v: Any) -> Any:
    if v is None or v == "":
        return None
    try:
        return json.loads(v)
    except (TypeError, ValueError):
        return None


def _open_ro(path: Path) -> sqlite3.Connection:
    return sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=30.0)


def least_violating(db: sqlite3.Connection, generation: int) -> dict[str, float] | None:
    """The design of ``generation`` with the smallest worst normalised constraint value g
    (a stand-in for 'best' before any design is feasible); None when nothing was archived."""
    rows = db.execute("SELECT design_json, g_json, status FROM evaluations WHERE generation = ?", (generation,)).fetchall()
    best, best_g = None, math.inf
    for d, g, status in rows:
        gs = [x for x in (_json(g) or []) if x is not None]
        worst = max(gs) if gs else math.inf
        if str(status).startswith("failed"):
            worst = math.inf
        if worst < best_g or best is None:
            best, best_g = _json(d), worst
    return None if best is None else {k: float(v) for k, v in best.items() if v is not None}


def read_run(run_dir: str | Path) -> RunData:
    """Read the metadata, the per-generation rows and ``best.json`` of a run folder."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"run folder {run_dir} does not exist")
    data = RunData(run_dir)
    best_path = run_dir / BEST
    if best_path.exists():
        try:
            data.best = json.loads(best_path.read_text())
        except ValueError:
            data.best = None
    arch = run_dir / ARCHIVE
    if arch.exists():
        db = _open_ro(arch)
        try:
            meta = dict(db.execute("SELECT key, value FROM run").fetchall())
            data.meta = {k: (_json(v) if k.endswith("_names") else v) for k, v in meta.items()}
            cur = db.execute("SELECT * FROM generations ORDER BY generation")
            cols = [c[0] for c in cur.description]
            for row in cur.fetchall():
                r = dict(zip(cols, row))
                design = _json(r.get("best_design_json"))
                gen = int(r["generation"])
                if not design:
                    design = least_violating(db, gen)
                data.generations.append(Generation(gen, int(r.get("n_evals") or 0), _f(r.get("best_feasible_mass_kg")),
                                                   _f(r.get("feasible_fraction")), design, _f(r.get("wall_time_s"))))
            lightest = dict(db.execute(
                "SELECT generation, MIN(mass_kg) FROM evaluations WHERE status = 'ok' GROUP BY generation").fetchall())
            for row in data.generations:
                row.lightest_kg = _f(lightest.get(row.generation))
            n, nf, nfail = db.execute(
                "SELECT COUNT(*), COALESCE(SUM(feasible), 0), COALESCE(SUM(status LIKE 'failed%'), 0) FROM evaluations"
            ).fetchone()
            data.n_evaluations, data.n_feasible, data.n_failed = int(n), int(nf), int(nfail)
        finally:
            db.close()
    elif (run_dir / HISTORY).exists():
        data.generations = _read_history_csv(run_dir / HISTORY)
        if data.generations:
            data.n_evaluations = data.generations[-1].n_evals
    return data


def _read_history_csv(path: Path) -> list[Generation]:
    """Generations from ``history.csv``: the known columns, every other column a design variable
    (a ``best_design.`` or ``best_`` prefix is dropped)."""
    out = []
    with path.open(newline="") as fh:
        for r in csv.DictReader(fh):
            design: dict[str, float] = {}
            if r.get("best_design_json"):
                design = {k: float(v) for k, v in (_json(r["best_design_json"]) or {}).items() if v is not None}
            for k, v in r.items():
                if k in _GEN_COLUMNS or k is None:
                    continue
                name = k.split(".", 1)[1] if k.startswith("best_design.") else k
                if np.isfinite(_f(v)):
                    design.setdefault(name, _f(v))
            out.append(Generation(int(float(r["generation"])), int(_f(r.get("n_evals")) if np.isfinite(_f(r.get("n_evals"))) else 0),
                                  _f(r.get("best_feasible_mass_kg")), _f(r.get("feasible_fraction")), design or None,
                                  _f(r.get("wall_time_s"))))
    return out


def is_run_dir(path: Path) -> bool:
    return (path / ARCHIVE).exists() or (path / HISTORY).exists()


def find_runs(folder: str | Path) -> list[Path]:
    """Run folders at or below ``folder`` (a benchmark folder holds one per optimiser and seed)."""
    folder = Path(folder)
    found = sorted({p.parent for pat in (ARCHIVE, HISTORY) for p in folder.rglob(pat)})
    return found


def read_records(run_dir: str | Path) -> list[dict[str, Any]]:
    """Every completed evaluation of a run as a small record (status, feasible, design, mass_kg,
    constraints), for diagnosis; empty when the folder has no archive."""
    path = Path(run_dir) / ARCHIVE
    if not path.exists():
        return []
    with closing(_open_ro(path)) as db:
        rows = db.execute("SELECT status, feasible, design_json, mass_kg, constraints_json FROM evaluations "
                          "WHERE completed IS NOT NULL").fetchall()
    return [{"status": s, "feasible": bool(f), "design": _json(d) or {}, "mass_kg": _f(m),
             "constraints": _json(c) or {}} for s, f, d, m, c in rows]

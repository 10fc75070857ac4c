"""The run archive: every evaluation of an optimisation run in one SQLite file, written as it completes.

Files in a run folder (``rvw run STUDY --out DIR``)::

    archive.sqlite   this archive (WAL journal, so readers never block the running optimiser)
    best.json        the best feasible design found (or the least-violating one), its summary
    history.csv      one row per generation (the ``generations`` table below, design flattened)
    study.yaml       the study configuration exactly as run

Schema (all floats SI; JSON columns hold plain JSON, NaN written as ``null``)::

    run(key TEXT PRIMARY KEY, value TEXT)          -- run metadata, one row per key:
        config_json      the study configuration (plain data, ``Study.config``) as JSON
        study_yaml       the same configuration as YAML
        seed             the study seed
        optimiser        the optimiser's registered name (``optimiser.use``)
        constraint_handling   "penalty" | "native"
        design_names     JSON list: the free design variables, in design-vector order
        constraint_names JSON list: the constraints, in the order of the ``g_json`` vectors
        objective_names  JSON list: the objectives, in the order pymoo sees them
        objective_senses JSON list: "min" or "max" for each objective, in the same order
        started, finished  ISO-8601 UTC times (``finished`` absent while running or after a kill)
        status           "running" | "finished" | "interrupted"
        resumed          number of times the run was resumed

    evaluations(                                     -- one row per design evaluated
        id INTEGER PRIMARY KEY,                      -- completion order
        generation INTEGER,                          -- 0 = starting population
        batch_index INTEGER,                         -- position in the generation's batch
        x_key TEXT UNIQUE,                           -- hex of the float64 design vector (lookup key)
        design_json TEXT,                            -- {name: value} of every variable (fixed ones too)
        mass_kg REAL,                                -- NULL when the mass stage did not run
        objectives_json TEXT,                        -- {name: physical value} (kg, m, W/m^2, ...)
        constraints_json TEXT,                       -- {name: {value, limit, margin, unit}}
        g_json TEXT,                                 -- normalised constraint values g (feasible g <= 1)
        feasible INTEGER,                            -- 0/1: status ok and every margin >= 0
        status TEXT,                                 -- "ok" | "failed: <stage>: <reason>"
        stage_times_json TEXT,                       -- {stage: wall seconds}
        wall_time_s REAL,                            -- wall time of the whole evaluation (worker side)
        worker TEXT,                                 -- "serial", "pid:<n>" or the Dask worker address
        summary_json TEXT,                           -- Evaluation.summary() (geometry, flight, ...)
        completed TEXT,                              -- ISO-8601 UTC time it was archived
        checksum TEXT)                               -- BLAKE2b of every column above (see row_checksum)

    generations(                                     -- one row per completed generation
        generation INTEGER PRIMARY KEY,
        n_evals INTEGER,                             -- cumulative designs requested by the optimiser
        n_new INTEGER,                               -- designs actually evaluated this generation
        best_feasible_mass_kg REAL,                  -- best feasible mass so far (NULL: none yet)
        feasible_fraction REAL,                      -- feasible share of this generation's designs
        best_design_json TEXT,                       -- design of the best feasible so far
        best_objectives_json TEXT,                   -- objectives of that design
        wall_time_s REAL,                            -- since the run (or the resumed run) started
        completed TEXT)

Integrity: every evaluation row carries a checksum of its content. Resume verifies every row and
stops, naming the file and the damaged rows, when one does not match (a flipped bit in a stored
mass would otherwise steer the resumed optimiser silently); a file that is not a readable SQLite
archive (truncated, overwritten) is reported the same way. :func:`salvage_archive` (``rvw run
--resume --salvage``) keeps the damaged file aside as ``archive.damaged-<time>.sqlite`` and
rebuilds the archive from the rows that verify; the resumed run evaluates the others again. Rows of
archives written before checksums existed (NULL checksum) are accepted when their JSON reads.

Resume works by *deterministic replay*: the optimiser is rebuilt from the study seed and run from
the start, and every design it asks for is looked up by its exact design vector (``x_key``) before
anything is evaluated. Archived designs are never evaluated again, and because the optimiser sees
bit-identical values (SQLite REAL and Python's JSON floats round-trip exactly) it retraces the same
path and ends with the same result as an uninterrupted run. This also works after ``kill -9`` in
the middle of a generation and for optimisers that cannot be pickled or checkpointed (CMA-ES).
"""
from __future__ import annotations

import datetime as _dt
import hashlib
import json
import math
import sqlite3
from pathlib import Path
from typing import Any, Iterable, Mapping

import numpy as np

from rvw_framework.optimisation.run_folder import ARCHIVE_NAME
from rvw_framework.errors import RvwError
from rvw_framework.jsonsafe import json_safe


_SCHEMA = """
CREATE TABLE IF NOT EXISTS run (key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE IF NOT EXISTS evaluations (
    id INTEGER PRIMARY KEY,
    generation INTEGER,
    batch_index INTEGER,
    x_key TEXT UNIQUE,
    design_json TEXT,
    mass_kg REAL,
    objectives_json TEXT,
    constraints_json TEXT,
    g_json TEXT,
    feasible INTEGER,
    status TEXT,
    stage_times_json TEXT,
    wall_time_s REAL,
    worker TEXT,
    summary_json TEXT,
    completed TEXT,
    checksum TEXT
);
CREATE INDEX IF NOT EXISTS evaluations_generation ON evaluations (generation, batch_index);
CREATE TABLE IF NOT EXISTS generations (
    generation INTEGER PRIMARY KEY,
    n_evals INTEGER,
    n_new INTEGER,
    best_feasible_mass_kg REAL,
    feasible_fraction REAL,
    best_design_json TEXT,
    best_objectives_json TEXT,
    wall_time_s REAL,
    completed TEXT
);
"""

_EVAL_COLUMNS = (
    "generation", "batch_index", "x_key", "design_json", "mass_kg", "objectives_json", "constraints_json",
    "g_json", "feasible", "status", "stage_times_json", "wall_time_s", "worker", "summary_json", "completed",
)



#: Keys of ``Evaluation.summary()`` renamed since archives began storing it (old -> new); archives
#: keep what they were written with, so a reader of ``summary_json`` upgrades it with
#: :func:`upgrade_summary`.
RENAMED_SUMMARY_KEYS: dict[str, dict[str, str]] = {
    "flight": {"time_of_max_dynamic_pressure_Pa_s": "time_of_max_dynamic_pressure_s"},
}


def upgrade_summary(summary: Mapping[str, Any] | None) -> dict[str, Any]:
    """An archived ``summary_json`` (decoded) with its keys renamed to the current names
    (:data:`RENAMED_SUMMARY_KEYS`); a current summary comes back unchanged."""
    out = dict(summary or {})
    for section, renames in RENAMED_SUMMARY_KEYS.items():
        part = out.get(section)
        if isinstance(part, dict):
            out[section] = {renames.get(k, k): v for k, v in part.items()}
    return out

class ArchiveDamaged(RvwError):
    """The archive file cannot be trusted: unreadable, or rows whose checksum does not match."""

    def __init__(self, path: Path, problem: str, damaged_ids: Iterable[int] = ()):
        self.path, self.problem, self.damaged_ids = Path(path), problem, list(damaged_ids)
        super().__init__(f"the run archive {path} is damaged: {problem}. Nothing was evaluated. Resume from the "
                         "intact rows with `rvw run STUDY --out DIR --resume --salvage` (the damaged file is kept "
                         "as archive.damaged-<time>.sqlite), or move the folder away and start again")


def row_checksum(values: Iterable[Any]) -> str:
    """The checksum of one evaluation row: BLAKE2b-128 of its ``_EVAL_COLUMNS`` values as JSON
    (floats written exactly, so any changed bit changes it)."""
    text = json.dumps([None if isinstance(v, float) and not math.isfinite(v) else v for v in values])
    return hashlib.blake2b(text.encode(), digest_size=16).hexdigest()


def now_iso() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def x_key(x: Iterable[float]) -> str:
    """The lookup key of a design vector: the hex of its exact float64 bytes."""
    return np.ascontiguousarray(np.asarray(x, dtype=np.float64).ravel()).tobytes().hex()


def dumps(v: Any) -> str:
    """JSON text of ``v`` with NaN/inf as null and numpy values as numbers (see :func:`json_safe`)."""
    try:  # plain data, the usual record: no copy needed
        return json.dumps(v, allow_nan=False)
    except (TypeError, ValueError):
        return json.dumps(json_safe(v), allow_nan=False)


def _loads(s: str | None, default: Any = None) -> Any:
    return default if s is None else json.loads(s)


class Archive:
    """An open run archive (one SQLite connection, used from the driving process only)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self.db = sqlite3.connect(str(self.path), isolation_level=None, timeout=30.0)
            self.db.execute("PRAGMA journal_mode=WAL")
            # NORMAL in WAL mode: a committed row survives a killed process (only an OS crash can lose
            # the last transactions), at a fraction of FULL's cost per evaluation.
            self.db.execute("PRAGMA synchronous=NORMAL")
            self.db.executescript(_SCHEMA)
            cols = {row[1] for row in self.db.execute("PRAGMA table_info(evaluations)")}
            if "checksum" not in cols:  # an archive of an older rvw: its rows stay unverified
                self.db.execute("ALTER TABLE evaluations ADD COLUMN checksum TEXT")
        except sqlite3.DatabaseError as exc:
            raise ArchiveDamaged(self.path, f"not a readable SQLite archive ({exc})") from None

    # -- metadata ----------------------------------------------------------------------------
    def set_meta(self, **items: Any) -> None:
        with self.db:
            for k, v in items.items():
                self.db.execute("INSERT OR REPLACE INTO run (key, value) VALUES (?, ?)",
                                (k, v if isinstance(v, str) else dumps(v)))

    def meta(self) -> dict[str, str]:
        try:
            return dict(self.db.execute("SELECT key, value FROM run").fetchall())
        except sqlite3.DatabaseError as exc:
            raise ArchiveDamaged(self.path, f"the run table cannot be read ({exc})") from None

    # -- evaluations -------------------------------------------------------------------------
    def add_evaluation(self, generation: int, batch_index: int, x: Iterable[float], record: Mapping[str, Any]) -> dict[str, Any]:
        """Archive one evaluation record (see :func:`rvw_framework.optimisation.execution.evaluate_record`) at once;
        returns it as :meth:`records` will read it back (:func:`as_archived`)."""
        return self.add_evaluations([(generation, batch_index, x, record)])[0]

    def add_evaluations(self, items: Iterable[tuple[int, int, Iterable[float], Mapping[str, Any]]]) -> list[dict[str, Any]]:
        """Archive several ``(generation, batch_index, x, record)`` in one transaction (one commit:
        many times the rows/s of one commit per row); returns them as :meth:`records` reads them."""
        rows, out = [], []
        for generation, batch_index, x, record in items:
            text = _archived_text(record)
            row = (
                int(generation), int(batch_index), x_key(x), text["design"], _finite_or_none(record.get("mass_kg")),
                text["objectives"], text["constraints"], text["g"], int(bool(record.get("feasible"))),
                str(record.get("status", "")), text["stage_times_s"], _finite_or_none(record.get("wall_time_s")),
                str(record.get("worker", "")), dumps(record.get("summary", {})), now_iso(),
            )
            rows.append(row + (row_checksum(row),))
            out.append(_archived_from_text(record, text))
        self._insert(rows)
        return out

    def _insert(self, rows: Iterable[tuple]) -> None:
        cols = (*_EVAL_COLUMNS, "checksum")
        with self.db:
            self.db.executemany(
                f"INSERT OR IGNORE INTO evaluations ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})", rows)

    def discard(self, where: str) -> int:
        """Delete the evaluations matching the SQL condition ``where`` (so a resumed run evaluates
        them again); returns how many."""
        with self.db:
            return self.db.execute(f"DELETE FROM evaluations WHERE {where}").rowcount

    def check(self) -> list[tuple[int, str]]:
        """(row id, what is wrong) of every evaluation row that fails its checksum or does not read."""
        bad = []
        try:
            for row_id, *values, checksum in self.db.execute(
                    f"SELECT id, {', '.join(_EVAL_COLUMNS)}, checksum FROM evaluations ORDER BY id"):
                problem = _row_problem(values, checksum)
                if problem:
                    bad.append((int(row_id), problem))
        except sqlite3.DatabaseError as exc:
            raise ArchiveDamaged(self.path, f"the evaluations table cannot be read ({exc})") from None
        return bad

    def verify(self) -> None:
        """Raise ArchiveDamaged naming the damaged rows (generation, batch index, what) if any."""
        bad = self.check()
        if not bad:
            return
        where = {}
        try:
            q = f"SELECT id, generation, batch_index FROM evaluations WHERE id IN ({', '.join('?' * len(bad))})"
            where = {i: (g, b) for i, g, b in self.db.execute(q, [i for i, _ in bad])}
        except sqlite3.DatabaseError:
            pass
        shown = "; ".join(f"row {i} (generation {where.get(i, ('?', '?'))[0]}, index {where.get(i, ('?', '?'))[1]}): "
                          f"{what}" for i, what in bad[:5])
        more = f"; and {len(bad) - 5} more" if len(bad) > 5 else ""
        raise ArchiveDamaged(self.path, f"{len(bad)} of {self.n_evaluations()} evaluation rows do not verify: "
                                        f"{shown}{more}", [i for i, _ in bad])

    def records(self) -> dict[str, dict[str, Any]]:
        """Every archived evaluation as a record keyed by ``x_key`` (what resume looks designs up in)."""
        try:
            cur = self.db.execute(
                "SELECT x_key, design_json, mass_kg, objectives_json, constraints_json, g_json, feasible, status, "
                "stage_times_json, wall_time_s, worker FROM evaluations"
            )
            out = {}
            for key, d, m, o, c, g, f, s, t, w, wk in cur:
                out[key] = {
                    "design": _loads(d, {}), "mass_kg": float("nan") if m is None else float(m),
                    "objectives": _loads(o, {}), "constraints": _loads(c, {}), "g": _loads(g, []),
                    "feasible": bool(f), "status": s, "stage_times_s": _loads(t, {}),
                    "wall_time_s": float("nan") if w is None else float(w), "worker": wk,
                }
        except (sqlite3.DatabaseError, ValueError) as exc:
            raise ArchiveDamaged(self.path, f"the evaluations cannot be read ({type(exc).__name__}: {exc})") from None
        return out

    def n_evaluations(self) -> int:
        return int(self.db.execute("SELECT COUNT(*) FROM evaluations").fetchone()[0])

    def evaluations_frame(self):
        """All evaluations as a pandas DataFrame (JSON columns left as text)."""
        import pandas as pd

        return pd.read_sql_query("SELECT * FROM evaluations ORDER BY generation, batch_index", self.db)

    # -- generations -------------------------------------------------------------------------
    def add_generation(self, generation: int, n_evals: int, n_new: int, best_mass_kg: float | None,
                       feasible_fraction: float, best_design: Mapping[str, float] | None,
                       best_objectives: Mapping[str, float] | None, wall_time_s: float) -> None:
        with self.db:
            self.db.execute(
                "INSERT OR REPLACE INTO generations VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (int(generation), int(n_evals), int(n_new), _finite_or_none(best_mass_kg),
                 _finite_or_none(feasible_fraction), dumps(best_design) if best_design is not None else None,
                 dumps(best_objectives) if best_objectives is not None else None, float(wall_time_s), now_iso()),
            )

    def generations(self) -> list[dict[str, Any]]:
        cur = self.db.execute("SELECT * FROM generations ORDER BY generation")
        cols = [c[0] for c in cur.description]
        return [dict(zip(cols, row)) for row in cur]

    def close(self) -> None:
        self.db.close()

    def __enter__(self) -> "Archive":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def _finite_or_none(v: Any) -> float | None:
    if v is None:
        return None
    f = float(v)
    return f if math.isfinite(f) else None


_JSON_FIELDS = (("design", {}), ("objectives", {}), ("constraints", {}), ("g", []), ("stage_times_s", {}))


def _archived_text(record: Mapping[str, Any]) -> dict[str, str]:
    return {name: dumps(record.get(name, default)) for name, default in _JSON_FIELDS}


def _archived_from_text(record: Mapping[str, Any], text: Mapping[str, str]) -> dict[str, Any]:
    m = _finite_or_none(record.get("mass_kg"))
    w = _finite_or_none(record.get("wall_time_s"))
    out = {name: json.loads(text[name]) for name, _ in _JSON_FIELDS}
    out.update({
        "mass_kg": float("nan") if m is None else m,
        "feasible": bool(record.get("feasible")),
        "status": str(record.get("status", "")),
        "wall_time_s": float("nan") if w is None else w,
        "worker": str(record.get("worker", "")),
    })
    return out


def as_archived(record: Mapping[str, Any]) -> dict[str, Any]:
    """The record exactly as :meth:`Archive.records` will read it back (so a live run and a resumed
    run hand the optimiser bit-identical values)."""
    return _archived_from_text(record, _archived_text(record))


def _row_problem(values: list[Any], checksum: str | None) -> str | None:
    """What is wrong with one evaluation row (``_EVAL_COLUMNS`` values), or None."""
    if checksum is not None:
        return None if row_checksum(values) == checksum else "checksum mismatch (the stored values changed)"
    for name, v in zip(_EVAL_COLUMNS, values):  # an unverified row of an older archive: it must at least read
        if name.endswith("_json") and v is not None:
            try:
                json.loads(v)
            except (TypeError, ValueError):
                return f"{name} is not JSON"
    return None


def _read_salvageable(path: Path) -> tuple[dict[str, str], list[tuple], list[tuple], int]:
    """(meta, verified rows with checksum, generation rows, rows lost) of a damaged archive, reading
    as much as SQLite still can (row by row where a table scan fails)."""
    meta: dict[str, str] = {}
    rows: list[tuple] = []
    gens: list[tuple] = []
    lost = 0
    try:
        db = sqlite3.connect(str(path), timeout=30.0)
    except sqlite3.DatabaseError:
        return meta, rows, gens, lost
    try:
        try:
            meta = dict(db.execute("SELECT key, value FROM run").fetchall())
        except sqlite3.DatabaseError:
            meta = {}
        cols = f"{', '.join(_EVAL_COLUMNS)}, checksum"
        try:
            raw = db.execute(f"SELECT {cols} FROM evaluations ORDER BY id").fetchall()
        except sqlite3.DatabaseError:
            raw = []
            try:
                top = int(db.execute("SELECT MAX(id) FROM evaluations").fetchone()[0] or 0)
            except (sqlite3.DatabaseError, TypeError):
                top = 0
            for i in range(1, top + 1):
                try:
                    r = db.execute(f"SELECT {cols} FROM evaluations WHERE id = ?", (i,)).fetchone()
                except sqlite3.DatabaseError:
                    lost += 1
                    continue
                if r is not None:
                    raw.append(r)
        for r in raw:
            values, checksum = list(r[:-1]), r[-1]
            if _row_problem(values, checksum) is None:
                rows.append(tuple(values) + (checksum if checksum is not None else row_checksum(values),))
            else:
                lost += 1
        try:
            gens = db.execute("SELECT * FROM generations ORDER BY generation").fetchall()
        except sqlite3.DatabaseError:
            gens = []
    finally:
        db.close()
    return meta, rows, gens, lost


def salvage_archive(path: str | Path) -> dict[str, Any]:
    """Rebuild the archive at ``path`` from its rows that verify; the damaged file is kept beside it
    as ``archive.damaged-<UTC time>.sqlite`` (with its -wal/-shm). Returns {"kept", "lost",
    "damaged_copy", "meta_kept"}. The run metadata is kept when it reads (else the resumed run
    writes it anew)."""
    path = Path(path)
    meta, rows, gens, lost = _read_salvageable(path)
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%S")
    copy = path.with_name(f"archive.damaged-{stamp}.sqlite")
    for suffix in ("", "-wal", "-shm"):
        src = Path(str(path) + suffix)
        if src.exists():
            src.replace(Path(str(copy) + suffix))
    arch = Archive(path)
    try:
        if meta:
            arch.set_meta(**meta)
        arch._insert(rows)
        if gens:
            with arch.db:
                arch.db.executemany("INSERT OR REPLACE INTO generations VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)", gens)
    finally:
        arch.close()
    return {"kept": len(rows), "lost": lost, "damaged_copy": copy, "meta_kept": bool(meta)}


def open_archive(run_dir: str | Path) -> Archive:
    """Open (or create) ``run_dir/archive.sqlite``."""
    return Archive(Path(run_dir) / ARCHIVE_NAME)

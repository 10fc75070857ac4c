"""``rvw montecarlo``: one design evaluated on N dispersed samples, through the optimiser's backends
(in-process, process pool, Dask) and its archive.

Run folder (``--out``, default the study's output + ``-montecarlo``)::

    archive.sqlite            every sample as an evaluation row (generation 0, batch_index = sample
                              index, x_key = the index), committed in transactions of up to 64 rows,
                              at most FLUSH_S = 2 s after it completes; design_json holds the design
                              and the sample's inputs as "dispersion:<column>" keys
    study.yaml                the study as run (with its dispersions section)
    montecarlo.csv            tidy: one row per sample (inputs, each constraint's value and margin, met)
    montecarlo_summary.csv    tidy: one row per (constraint, statistic): estimate and 95 % interval
    montecarlo_convergence.csv  the estimates at growing N
    montecarlo_sensitivity.csv  Spearman rank correlation of every constraint with every input
    montecarlo.json           the same summary as JSON
    montecarlo.html           the report page (rvw_framework.uncertainty.report)

Resume (``--resume``) after any stop, ``kill -9`` included: the samples are drawn again from the
seed, every archived row is checked to hold exactly the inputs of its index (so a changed
dispersion, method or, for a Latin hypercube, N is refused), and only the missing indices are
evaluated (those a kill caught uncommitted are evaluated again: the same numbers). The statistics are computed from the archived records in index order, so a resumed run
gives the same numbers, bit for bit, as an uninterrupted one.
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from rvw_framework.errors import RvwError
from rvw_framework.optimisation.archive import ARCHIVE_NAME, Archive, as_archived, now_iso
from rvw_framework.optimisation.run_lifecycle import mark_stopped, release
from rvw_framework.optimisation.run_folder import LOCK_NAME, STUDY_NAME, RunFolder
from rvw_framework.uncertainty.dispersions import METHODS, SAMPLE_PREFIX

MC_TABLE = "montecarlo.csv"
MC_SUMMARY = "montecarlo_summary.csv"
MC_CONVERGENCE = "montecarlo_convergence.csv"
MC_SENSITIVITY = "montecarlo_sensitivity.csv"
MC_JSON = "montecarlo.json"
MC_REPORT = "montecarlo.html"
MC_FILES = (ARCHIVE_NAME, f"{ARCHIVE_NAME}-wal", f"{ARCHIVE_NAME}-shm", STUDY_NAME, LOCK_NAME, MC_TABLE, MC_SUMMARY,
            MC_CONVERGENCE, MC_SENSITIVITY, MC_JSON, MC_REPORT)
#: samples submitted to the backend at a time (bounds the work in flight a kill can lose)
DEFAULT_BATCH = 1000
#: the longest a completed sample waits before it is committed to the archive (s)
FLUSH_S = 2.0


@dataclass
class MonteCarloResult:
    """The outcome of :func:`run_montecarlo`: records in sample order and the sample matrix."""

    out_dir: Path | None
    design: dict[str, float]
    method: str
    columns: list[str]
    X: np.ndarray  # (N, d) inputs, YAML units
    records: list[dict[str, Any]]
    n_new: int
    wall_time_s: float
    backend: str = "serial"
    workers: int = 1
    meta: dict[str, Any] = field(default_factory=dict)
    #: (name, limit, unit) of the constraints each sample was checked against
    constraints: list[tuple[str, float, str]] = field(default_factory=list)


def with_dispersions(study: Any, dispersions: Mapping[str, Any] | None, source: str | None = None) -> Any:
    """The study with its ``dispersions`` section replaced by ``dispersions`` (a ``--dispersions``
    file's content, named ``source``); validated like a study file (StudyError names the field)."""
    if dispersions is None:
        return study
    from rvw_framework.errors import StudyError
    from rvw_framework.evaluation.study import Study

    config = dict(study.config)
    config["dispersions"] = dict(dispersions)
    try:
        return Study.from_config(config, source=study.source)
    except StudyError as exc:
        raise StudyError(exc.problems, f"{study.source} with --dispersions {source}" if source else exc.source) from None


def constraint_limits(study: Any) -> list[tuple[str, float, str]]:
    """(name, limit, unit) of every constraint (``limit: material``: 1, a ratio)."""
    return [(c.name, float(c.limit) if not isinstance(c.limit, str) else 1.0, c.unit if not isinstance(c.limit, str) else "-")
            for c in study.constraints]


def sample_study(study: Any) -> Any:
    """The study a dispersed sample is evaluated with: without its reliability constraints and
    objectives (they describe a design over the CRN draws, not one draw; a reliability objective
    becomes the mass)."""
    from rvw_framework.evaluation.study import Study

    if not study.uses_dispersions:
        return study
    config = dict(study.config)
    config["constraints"] = {c.name: study.config["constraints"][c.name] for c in study.constraints
                             if not getattr(c.model, "needs_dispersions", False)}
    kept = {n: o for n, o in study.objectives.items() if not getattr(o.model, "needs_dispersions", False)}
    config["objective"] = {n: {"quantity": o.quantity, "sense": o.sense} for n, o in kept.items()} or "mass"
    return Study.from_config(config, source=study.source)


def load_dispersions_file(path: str | Path) -> dict[str, Any]:
    """A dispersions file: the ``dispersions:`` mapping itself, or a mapping with that key."""
    from rvw_framework.errors import StudyError
    from rvw_framework.evaluation.safe_yaml import InputRefused, parse_yaml, read_text

    try:
        data = parse_yaml(read_text(Path(path)))
    except OSError as exc:
        raise StudyError([("<file>", f"cannot read {path}: {exc.strerror or exc}")], str(path)) from None
    except InputRefused as exc:
        raise StudyError([("<yaml>", str(exc))], str(path)) from None
    if isinstance(data, dict) and isinstance(data.get("dispersions"), dict):
        data = data["dispersions"]
    if not isinstance(data, dict):
        raise StudyError([("dispersions", "a dispersions file is a mapping with 'inputs' (or {dispersions: ...})")], str(path))
    return data


def sample_designs(study: Any, design: Mapping[str, float], X: np.ndarray) -> list[dict[str, float]]:
    """The design mapping of every sample: the design plus ``dispersion:<column>`` keys."""
    cols = [SAMPLE_PREFIX + c for c in study.dispersions.columns]
    return [{**design, **dict(zip(cols, (float(v) for v in row)))} for row in X]


def check_request(study: Any, samples: Any, method: str | None) -> str:
    """The sampling method a Monte Carlo run of ``study`` with these options uses, or an RvwError
    naming the bad option (no dispersions section, ``samples`` < 1, an unknown ``method``)."""
    if study.dispersions is None:
        raise RvwError("the study has no 'dispersions' section: add one (see docs/uncertainty.md) or give "
                       "--dispersions FILE")
    if not (isinstance(samples, int) and samples >= 1):
        raise RvwError(f"--samples {samples!r}: the number of samples must be an integer >= 1")
    method = method or study.dispersions.method
    if method not in METHODS:
        raise RvwError(f"--method {method!r} is not allowed: one of {', '.join(METHODS)}")
    return method


def run_montecarlo(study: Any, design: Mapping[str, float] | None, samples: int, method: str | None = None,
                   out_dir: str | Path | None = None, workers: int | None = None, dask: str | bool | None = None,
                   resume: bool = False, batch: int = DEFAULT_BATCH, extra_plugins: Sequence[str] = (),
                   on_evaluation: Callable[[int, int], None] | None = None, write_files: bool = True,
                   flush_every: int = 64) -> MonteCarloResult:
    """Evaluate ``design`` on ``samples`` draws of the study's dispersions; every record archived.

    method: mc | lhs | sobol (default the section's ``method``). workers/dask: as ``rvw run``.
    on_evaluation(done, total) after each completed sample. ``write_files=False`` runs without a
    folder (nothing archived; for tests and the Python API). flush_every: records per archive
    transaction (also committed at least every FLUSH_S seconds and at the end of each batch)."""
    from rvw_framework.optimisation.execution import align_g, make_backend

    method = check_request(study, samples, method)
    study = sample_study(study)
    t0 = time.perf_counter()
    full = study.design_space.complete(study.design_space.check(design))
    X = study.dispersions.sample(samples, study.seed, method)
    designs = sample_designs(study, full, X)
    names = [c.name for c in study.constraints]
    meta = {"samples": samples, "method": method, "design": full, "columns": study.dispersions.columns,
            "seed": study.seed}
    run_dir = Path(out_dir) if out_dir is not None else (Path(f"{study.output_dir}-montecarlo") if write_files else None)
    folder = archive = None
    done: dict[int, dict[str, Any]] = {}
    if run_dir is not None:
        folder, archive, done = _open(run_dir, study, meta, designs, resume)
    backend = None
    n_new = 0
    # records wait here until a transaction of several is committed (an archive commit per row caps a
    # run at a few hundred rows/s); a kill loses at most these, which --resume evaluates again
    pending: list[tuple[int, dict[str, Any]]] = []
    last_flush = [time.perf_counter()]
    flush_rows = max(1, int(flush_every))

    def flush() -> None:
        if pending and archive is not None:
            for (i, _), rec in zip(pending, archive.add_evaluations([(0, i, [float(i)], r) for i, r in pending])):
                done[i] = rec
            pending.clear()
        last_flush[0] = time.perf_counter()

    try:
        todo = [i for i in range(samples) if i not in done]
        if todo:
            backend = make_backend(study, workers, dask, extra_plugins)
            for start in range(0, len(todo), max(1, int(batch))):
                chunk = todo[start:start + max(1, int(batch))]

                def on_result(j: int, rec: dict[str, Any], chunk: list[int] = chunk) -> None:
                    nonlocal n_new
                    i = chunk[j]
                    rec = align_g(rec, names)
                    rec = {**rec, "design": designs[i]}  # the design as sent: the sample's inputs included
                    if archive is not None:
                        pending.append((i, rec))
                        if len(pending) >= flush_rows or time.perf_counter() - last_flush[0] > FLUSH_S:
                            flush()
                    else:
                        done[i] = as_archived(rec)
                    n_new += 1
                    if on_evaluation is not None:
                        on_evaluation(len(done) + len(pending), samples)

                backend.map([designs[i] for i in chunk], on_result)
                flush()
            backend.close()
            backend_name, n_workers = backend.name, backend.workers
        else:
            backend_name, n_workers = "none", 0
        if archive is not None:
            archive.set_meta(status="finished", finished=now_iso())
    except BaseException as exc:
        # what completed is kept (a kill -9 cannot, and resume re-evaluates it)
        mark_stopped(archive, exc, before=flush)
        if backend is not None:
            backend.close()
        raise
    finally:
        release(archive, folder)
    return MonteCarloResult(run_dir, full, method, list(study.dispersions.columns), X,
                            [done[i] for i in range(samples)], n_new, time.perf_counter() - t0,
                            backend_name, n_workers, meta, constraint_limits(study))


def _open(run_dir: Path, study: Any, meta: Mapping[str, Any], designs: list[dict[str, float]],
          resume: bool) -> tuple[RunFolder, Archive, dict[int, dict[str, Any]]]:
    """Lock the folder, open the archive, and (resume) the archived samples that match this run."""
    from rvw_framework.optimisation.execution import study_config_json

    if resume and not (run_dir / ARCHIVE_NAME).is_file():
        raise RvwError(f"nothing to resume in {run_dir}: it holds no {ARCHIVE_NAME}; start without --resume")
    folder = RunFolder(run_dir, "montecarlo")
    folder.lock()
    try:
        folder.check_writable(MC_FILES, "this Monte Carlo run")
        archive = Archive(run_dir / ARCHIVE_NAME)
        folder.record([ARCHIVE_NAME, f"{ARCHIVE_NAME}-wal", f"{ARCHIVE_NAME}-shm"])
        try:
            old = archive.meta()
            if not resume and archive.n_evaluations() > 0:
                raise RvwError(f"{run_dir} already holds a run; continue it with --resume or choose another --out")
            done: dict[int, dict[str, Any]] = {}
            if resume:
                archive.verify()
                if old.get("config_json") and json.loads(old["config_json"]) != study.config:
                    raise RvwError(f"the study (or its dispersions) differs from the one run in {run_dir}; a resumed "
                                   "run must use the same study")
                was = json.loads(old.get("montecarlo", "{}") or "{}")
                if was and (was.get("design") != meta["design"] or was.get("method") != meta["method"]):
                    raise RvwError(f"{run_dir} holds a Monte Carlo run of another design or method "
                                   f"({was.get('method')}); resume with the same --design and --method")
                archive.discard("status LIKE 'failed: worker:%'")  # cut short by the infrastructure
                done = _archived_samples(archive, designs, run_dir)
            archive.set_meta(config_json=study_config_json(study), study_yaml=study.to_yaml(), seed=study.seed,
                             optimiser="montecarlo", design_names=list(study.design_space.free_names),
                             constraint_names=[c.name for c in study.constraints],
                             objective_names=list(study.objectives), montecarlo=json.dumps(meta),
                             status="running", resumed=int(old.get("resumed", "0")) + (1 if resume and old else 0),
                             **({} if old.get("started") else {"started": now_iso()}))
            folder.write_text(STUDY_NAME, study.to_yaml())
        except BaseException:
            archive.close()
            raise
    except BaseException:
        folder.unlock()
        raise
    return folder, archive, done


def _archived_samples(archive: Archive, designs: list[dict[str, float]], run_dir: Path) -> dict[int, dict[str, Any]]:
    """The archived records by sample index, each checked to hold exactly that index's inputs."""
    from rvw_framework.optimisation.archive import x_key

    records = archive.records()
    out: dict[int, dict[str, Any]] = {}
    for i, d in enumerate(designs):
        rec = records.get(x_key([float(i)]))
        if rec is None:
            continue
        if rec["design"] != d:
            raise RvwError(f"sample {i} archived in {run_dir} has other inputs than the sample drawn now (another "
                           "seed, dispersion or, for a Latin hypercube, another --samples); start a new run")
        out[i] = rec
    return out


def read_montecarlo(run_dir: str | Path) -> MonteCarloResult:
    """A finished (or partial) run folder read back: the archived samples in index order."""
    run_dir = Path(run_dir)
    with Archive(run_dir / ARCHIVE_NAME) as archive:
        meta = json.loads(archive.meta().get("montecarlo", "{}") or "{}")
        if not meta:
            raise RvwError(f"{run_dir} holds no Monte Carlo run")
        frame = archive.db.execute("SELECT batch_index, x_key FROM evaluations").fetchall()
        records = archive.records()
    cols = meta["columns"]
    rows = sorted((int(b), records[k]) for b, k in frame)
    X = np.array([[r["design"][SAMPLE_PREFIX + c] for c in cols] for _, r in rows], dtype=float).reshape(len(rows), len(cols))
    return MonteCarloResult(run_dir, meta["design"], meta["method"], cols, X, [r for _, r in rows], 0, 0.0, meta=meta)

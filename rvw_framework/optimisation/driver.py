"""Running a study's optimisation (``run_study``); the optimiser benchmark is :mod:`rvw_framework.benchmark`.

The driver steps the pymoo algorithm generation by generation (``setup`` with the study seed, then
``next()`` until the termination); the vectorised :class:`~rvw_framework.optimisation.problem.StudyProblem` hands
each generation's designs to an archive-backed evaluator, which looks every design up in the run's
archive first, evaluates the rest on the chosen backend and archives each record the moment it
completes. Resume is a deterministic replay (see :mod:`rvw_framework.optimisation.archive`).
"""
from __future__ import annotations

import csv
import io
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Mapping, Sequence

import numpy as np

from rvw_framework.optimisation.archive import (
    ARCHIVE_NAME, Archive, ArchiveDamaged, as_archived, dumps, now_iso, salvage_archive, x_key,
)
from rvw_framework.optimisation.run_lifecycle import mark_stopped, release
from rvw_framework.optimisation.run_folder import BEST_NAME, HISTORY_NAME, RUN_FILES, STUDY_NAME, RunFolder
from rvw_framework.errors import RvwError
from rvw_framework.optimisation.execution import align_g, study_config_json

if TYPE_CHECKING:  # pragma: no cover
    from rvw_framework.evaluation.study import Study


@dataclass
class GenerationStats:
    """What the progress display and ``history.csv`` show after each generation."""

    generation: int
    n_evals: int
    n_new: int
    best_feasible_mass_kg: float | None
    feasible_fraction: float
    best_design: dict[str, float] | None
    best_objectives: dict[str, float] | None
    wall_time_s: float
    evals_per_s: float
    progress: float  # 0..1 of the termination
    #: the least-violating design so far (smallest sum of constraint excesses), while nothing is feasible
    least_violating_design: dict[str, float] | None = None


@dataclass
class RunResult:
    """The outcome of :func:`run_study`."""

    out_dir: Path | None
    best: dict[str, Any] | None  # record of the best feasible design (or the least violating one)
    best_feasible: bool
    n_evals: int  # designs requested by the optimiser
    n_new: int  # designs evaluated by this call (the rest came from the archive)
    n_generations: int
    wall_time_s: float
    history: list[GenerationStats] = field(default_factory=list)
    pareto: list[dict[str, Any]] = field(default_factory=list)  # feasible non-dominated (multi-objective)
    algorithm: Any = None

    @property
    def best_mass_kg(self) -> float | None:
        return None if self.best is None else self.best.get("mass_kg")

    @property
    def best_design(self) -> dict[str, float] | None:
        return None if self.best is None else dict(self.best["design"])


def _violation(rec: Mapping[str, Any]) -> float:
    g = rec.get("g") or []
    if rec.get("status") != "ok" or any(v is None for v in g):
        return math.inf
    return float(sum(max(0.0, v - 1.0) for v in g))


class ArchivedEvaluator:
    """Evaluate a batch of design vectors: archive lookup first, then the backend; archive as completed."""

    def __init__(self, study: "Study", archive: Archive | None, backend: Any, cache: dict[str, dict[str, Any]],
                 on_evaluation: Callable[[int], None] | None = None):
        self.study, self.archive, self.backend, self.cache = study, archive, backend, cache
        self.on_evaluation = on_evaluation
        self.generation = 0
        self.n_new = 0
        self.n_requested = 0
        self.last_batch: list[dict[str, Any]] = []
        self.constraint_names = [c.name for c in study.constraints]
        self.sense = next(iter(study.objectives.values())).sense if study.objectives else "min"
        self.first_objective = next(iter(study.objectives), None)
        self.best: dict[str, Any] | None = None  # best feasible so far (this run, in request order)
        self.least_violating: dict[str, Any] | None = None

    def __call__(self, X: np.ndarray) -> list[dict[str, Any]]:
        keys = [x_key(x) for x in X]
        todo: dict[str, int] = {}
        for i, k in enumerate(keys):
            if k not in self.cache and k not in todo:
                todo[k] = i
        if todo:
            space = self.study.design_space
            order = list(todo.items())
            designs = [space.to_dict(X[i]) for _, i in order]

            def on_result(j: int, rec: dict[str, Any]) -> None:
                k, i = order[j]
                rec = align_g(rec, self.constraint_names)
                self.cache[k] = (self.archive.add_evaluation(self.generation, i, X[i], rec)
                                 if self.archive is not None else as_archived(rec))
                self.n_new += 1
                if self.on_evaluation is not None:
                    self.on_evaluation(self.n_new)

            self.backend.map(designs, on_result)
        batch = [self.cache[k] for k in keys]
        self.n_requested += len(batch)
        self.last_batch = batch
        for rec in batch:
            self._track(rec)
        return batch

    def _score(self, rec: Mapping[str, Any]) -> float:
        v = rec["objectives"].get(self.first_objective, rec["mass_kg"]) if self.first_objective else rec["mass_kg"]
        return -v if self.sense == "max" else v

    def _track(self, rec: dict[str, Any]) -> None:
        if rec.get("feasible") and np.isfinite(rec.get("mass_kg", np.nan)):
            if self.best is None or self._score(rec) < self._score(self.best):
                self.best = rec
        v = _violation(rec)
        if np.isfinite(v) and (self.least_violating is None or v < _violation(self.least_violating)):
            self.least_violating = rec


def _same_study(meta: Mapping[str, str], study: "Study") -> bool:
    """Whether the archive's run is ``study``: the same configuration and the same constraint order
    (archives of older versions stored the configuration with sorted keys)."""
    try:
        same = json.loads(meta["config_json"]) == study.config
        names = json.loads(meta["constraint_names"]) if meta.get("constraint_names") else None
    except ValueError:
        return False
    return same and (names is None or names == [c.name for c in study.constraints])


def _termination(term: Any):
    from pymoo.termination import get_termination

    if isinstance(term, (tuple, list)):
        return get_termination(*term)
    if isinstance(term, str):
        return get_termination(term)
    return term


def run_study(study: "Study", out_dir: str | Path | None = None, resume: bool = False, workers: int | None = None,
              dask: str | bool | None = None, extra_plugins: Sequence[str] = (),
              progress: Callable[[GenerationStats], None] | None = None,
              on_evaluation: Callable[[int], None] | None = None, write_files: bool = True,
              salvage: bool = False, live: bool = False, live_report: str | None = None) -> RunResult:
    """Optimise ``study`` with its optimiser and seed; every evaluation archived in ``out_dir``.

    out_dir: run folder (default ``study.output_dir``); None with ``write_files=False`` runs without
    an archive. resume: continue the run in ``out_dir`` without re-evaluating archived designs
    (the same result as an uninterrupted run). workers: 1 in-process, N a local process pool,
    0 all cores; dask: a scheduler address, or True for a local cluster (see
    :func:`rvw_framework.optimisation.execution.make_backend`). extra_plugins: plugin modules or .py files that
    workers register before rebuilding the study. progress: called after every generation;
    on_evaluation: called with the count of new evaluations as each completes. salvage (with
    resume): a damaged archive is rebuilt from its rows that verify instead of stopping the run.
    live: rewrite ``RUN/live.html`` after every generation (:mod:`rvw_framework.report.live`); its
    last version links ``live_report`` (a file name in the run folder) when given.

    The run holds an exclusive lock on ``out_dir`` and writes only files it lists in the folder's
    manifest (:mod:`rvw_framework.optimisation.run_folder`).
    """
    from rvw_framework.optimisation.execution import make_backend
    from rvw_framework.optimisation.problem import StudyProblem

    if study.optimiser is None:
        from rvw_framework.plugin.registry import get_registry

        optimiser = get_registry().create("optimiser", "paper-ga")
        opt_name = "paper-ga"
    else:
        optimiser = study.optimiser
        opt_name = study.spec.optimiser.use
    t_start = time.perf_counter()
    run_dir = Path(out_dir) if out_dir is not None else (study.output_dir if write_files else None)
    archive: Archive | None = None
    folder: RunFolder | None = None
    cache: dict[str, dict[str, Any]] = {}
    config_json = study_config_json(study)
    if run_dir is not None and write_files:
        folder, archive, cache = _open_run(run_dir, study, resume, salvage)
        try:
            problem_probe = StudyProblem(study)
            meta = archive.meta()
            archive.set_meta(
                config_json=config_json, study_yaml=study.to_yaml(), seed=study.seed, optimiser=opt_name,
                constraint_handling=problem_probe.mode, design_names=problem_probe.design_names,
                constraint_names=problem_probe.constraint_names, objective_names=problem_probe.objective_names,
                objective_senses=[e.sense for e in study.objectives.values()],
                status="running", resumed=int(meta.get("resumed", "0")) + (1 if resume and meta else 0),
                **({} if meta.get("started") else {"started": now_iso()}),
            )
            folder.write_text(STUDY_NAME, study.to_yaml())
        except BaseException:
            archive.close()
            folder.unlock()
            raise

    backend = None
    history: list[GenerationStats] = []
    gen = 0
    evaluator: ArchivedEvaluator | None = None
    started = now_iso()

    def write_live(status: str) -> None:
        """The live page of the run so far (best feasible record, else the least violating)."""
        if not live or folder is None:
            return
        from rvw_framework.optimisation.run_folder import LIVE_NAME
        from rvw_framework.report.live import live_page

        record = None if evaluator is None else (evaluator.best or evaluator.least_violating)
        try:
            folder.write_text(LIVE_NAME, live_page(study.name, history, record, status, study.design_space,
                                                   report_name=live_report, started=started))
        except OSError:  # a page that cannot be written must not stop the run
            pass

    try:
        backend = make_backend(study, workers, dask, extra_plugins)
        evaluator = ArchivedEvaluator(study, archive, backend, cache, on_evaluation)
        problem = StudyProblem(study, evaluate_batch=evaluator)
        algorithm = optimiser.algorithm(problem)
        warm = study.spec.optimiser.warm_start if study.spec.optimiser is not None else None
        if warm:
            from rvw_framework.optimisation.warm_start import seed_population

            seed_population(algorithm, warm, study.design_space, opt_name)
        algorithm.setup(problem, termination=_termination(optimiser.termination()), seed=study.seed, verbose=False)
        while algorithm.has_next():
            evaluator.generation = gen
            n_before = evaluator.n_requested
            algorithm.next()
            batch = evaluator.last_batch if evaluator.n_requested > n_before else []
            stats = _stats(gen, evaluator, batch, t_start, algorithm)
            if gen == 0:
                _refuse_if_nothing_evaluates(batch)
            history.append(stats)
            if archive is not None:
                archive.add_generation(gen, stats.n_evals, stats.n_new, stats.best_feasible_mass_kg,
                                       stats.feasible_fraction, stats.best_design, stats.best_objectives,
                                       stats.wall_time_s)
            write_live("running")
            if progress is not None:
                progress(stats)
            gen += 1
        backend.close()
        best = evaluator.best or evaluator.least_violating
        pareto = _pareto(algorithm, study) if len(study.objectives) > 1 else []
        result = RunResult(run_dir, best, evaluator.best is not None, evaluator.n_requested, evaluator.n_new, gen,
                           time.perf_counter() - t_start, history, pareto, algorithm)
        if archive is not None and folder is not None:
            _write_outputs(folder, result, study, opt_name)
            archive.set_meta(status="finished", finished=now_iso())
        write_live("finished")
    except BaseException as exc:
        write_live("failed" if isinstance(exc, RvwError) else "interrupted")
        mark_stopped(archive, exc)
        if backend is not None:
            backend.close()
        raise
    finally:
        release(archive, folder)
    return result


def _open_run(run_dir: Path, study: "Study", resume: bool, salvage: bool
              ) -> tuple[RunFolder, Archive, dict[str, dict[str, Any]]]:
    """Lock ``run_dir`` and open its archive for a new or a resumed run: (folder, archive, records
    to replay). Refuses a folder held by another run, a resume of nothing, foreign files, a folder
    that holds another run, and a damaged archive (unless ``salvage``)."""
    if resume and not (run_dir / ARCHIVE_NAME).is_file():
        raise RvwError(f"nothing to resume in {run_dir}: it holds no {ARCHIVE_NAME} "
                       f"({'the folder does not exist' if not run_dir.exists() else 'no run was started there'}); "
                       "start a new run without --resume")
    folder = RunFolder(run_dir, "run")
    folder.lock()  # before any check, so two runs starting together cannot both pass them
    try:
        folder.check_writable(RUN_FILES, "this run")
        salvaged = None
        try:
            archive = Archive(run_dir / ARCHIVE_NAME)
            folder.record([ARCHIVE_NAME, f"{ARCHIVE_NAME}-wal", f"{ARCHIVE_NAME}-shm"])
            if resume:
                archive.verify()
        except ArchiveDamaged:
            if not (resume and salvage):
                raise
            try:
                archive.close()
            except (NameError, UnboundLocalError, Exception):
                pass
            salvaged = salvage_archive(run_dir / ARCHIVE_NAME)
            folder.record([salvaged["damaged_copy"].name, f"{salvaged['damaged_copy'].name}-wal",
                           f"{salvaged['damaged_copy'].name}-shm"])
            archive = Archive(run_dir / ARCHIVE_NAME)
        try:
            meta = archive.meta()
            if not resume and archive.n_evaluations() > 0:
                raise RvwError(f"{run_dir} already holds a run; continue it with --resume or choose another --out")
            if resume and meta.get("config_json") and not _same_study(meta, study):
                raise RvwError(f"the study differs from the one run in {run_dir}; a resumed run must use the same study")
            cache: dict[str, dict[str, Any]] = {}
            if resume:
                # designs whose evaluation the infrastructure cut short (a lost worker or scheduler)
                # were never properly evaluated: evaluate them again
                archive.discard("status LIKE 'failed: worker:%'")
                cache = archive.records()
            if salvaged is not None:
                archive.set_meta(salvaged=dumps({"kept": salvaged["kept"], "lost": salvaged["lost"],
                                                 "damaged_copy": salvaged["damaged_copy"].name, "at": now_iso()}))
        except BaseException:
            archive.close()
            raise
    except BaseException:
        folder.unlock()
        raise
    return folder, archive, cache


def _refuse_if_nothing_evaluates(batch: Sequence[Mapping[str, Any]]) -> None:
    """Stop a run whose whole first generation failed for one reason (a study that cannot be
    evaluated as configured, e.g. a missing file), rather than search on failures to the end."""
    if not batch or any(r.get("status") == "ok" for r in batch):
        return
    reasons = {str(r.get("status", "")) for r in batch}
    if len(reasons) == 1:
        raise RvwError(f"every evaluation of the first generation ({len(batch)} designs) failed for the same "
                       f"reason, so the study cannot be evaluated as configured: {reasons.pop()}")


def _stats(gen: int, ev: ArchivedEvaluator, batch: list[dict[str, Any]], t_start: float, algorithm: Any) -> GenerationStats:
    wall = time.perf_counter() - t_start
    feas = float(np.mean([bool(r.get("feasible")) for r in batch])) if batch else 0.0
    best = ev.best
    try:
        perc = float(algorithm.termination.perc)
    except Exception:
        perc = 0.0
    return GenerationStats(
        generation=gen, n_evals=ev.n_requested, n_new=ev.n_new,
        best_feasible_mass_kg=None if best is None else float(best["mass_kg"]), feasible_fraction=feas,
        best_design=None if best is None else dict(best["design"]),
        best_objectives=None if best is None else dict(best["objectives"]),
        wall_time_s=wall, evals_per_s=ev.n_new / wall if wall > 0 else 0.0, progress=min(max(perc, 0.0), 1.0),
        least_violating_design=None if best is not None or ev.least_violating is None
        else dict(ev.least_violating["design"]),
    )


def _pareto(algorithm: Any, study: "Study") -> list[dict[str, Any]]:
    opt = algorithm.opt
    if opt is None or len(opt) == 0:
        return []
    space = study.design_space
    out = []
    for ind in opt:
        if not bool(ind.get("study_feasible")):
            continue
        x = ind.X
        out.append({"design": space.to_dict(x), "mass_kg": float(ind.get("mass_kg"))})
    return out


def _write_outputs(folder: RunFolder, result: RunResult, study: "Study", opt_name: str) -> None:
    best = result.best
    payload = {
        "study": study.name, "seed": study.seed, "optimiser": opt_name, "feasible": result.best_feasible,
        "mass_kg": None if best is None else best["mass_kg"],
        "design": None if best is None else best["design"],
        "objectives": None if best is None else best["objectives"],
        "constraints": None if best is None else best["constraints"],
        "status": None if best is None else best["status"],
        "n_evals": result.n_evals, "n_generations": result.n_generations,
    }
    if result.pareto:
        payload["pareto"] = result.pareto
    folder.write_text(BEST_NAME, dumps(payload) + "\n")
    names = study.design_space.names
    fh = io.StringIO(newline="")
    w = csv.writer(fh)
    # best_is_feasible: 1 when the row's design is the best feasible so far, 0 when nothing is feasible
    # yet and it is the least-violating design so far (its columns are never left blank for that)
    w.writerow(["generation", "n_evals", "n_new", "best_feasible_mass_kg", "feasible_fraction", "wall_time_s",
                "best_is_feasible", *names])
    for s in result.history:
        d = s.best_design or s.least_violating_design or {}
        w.writerow([s.generation, s.n_evals, s.n_new, "" if s.best_feasible_mass_kg is None else repr(s.best_feasible_mass_kg),
                    f"{s.feasible_fraction:.6g}", f"{s.wall_time_s:.4f}", int(s.best_design is not None),
                    *[repr(d[n]) if n in d else "" for n in names]])
    folder.write_text(HISTORY_NAME, fh.getvalue())

"""Running a benchmark: every (optimiser, constraint handling, seed) cell at an equal budget, each
in its own run folder ``OUT/runs/<optimiser>-<handling>-seed<n>/`` with its own SQLite archive.

Resumable: running the same benchmark again with the same ``out_dir`` skips the cells that
finished, resumes the ones a kill cut short (the archive's deterministic replay, so the cell ends
exactly as an uninterrupted one) and starts the others. A cell folder holding a run of another
configuration (another budget, study or seed) is refused unless ``restart`` is given, which
starts every cell again.

Parallel: ``workers`` cells at a time on a local process pool (each cell evaluates serially, the
cheapest way to fill the cores: no per-generation synchronisation); or, with ``dask``, the cells
one after another with their evaluations on a Dask cluster (the run's own Dask backend; ``True``
starts one local cluster for the whole benchmark).
"""
from __future__ import annotations

import json
import os
import shutil
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Sequence

from rvw_framework.benchmark.analysis import BenchmarkResults, analyse, cell_folder_name
from rvw_framework.benchmark.measures import read_cell
from rvw_framework.errors import RvwError
from rvw_framework.optimisation.run_folder import ARCHIVE_NAME, BENCHMARK_FILES, RunFolder, folder_kind

if TYPE_CHECKING:  # pragma: no cover
    from rvw_framework.evaluation.study import Study

#: The files a benchmark writes in its folder (besides the cells' run folders).
BENCHMARK_OUTPUTS = BENCHMARK_FILES


@dataclass
class Cell:
    """One benchmark cell: its study configuration (plain data) and its run folder."""

    optimiser: str
    handling: str
    seed: int
    config: dict[str, Any]
    run_dir: Path | None = None

    @property
    def name(self) -> str:
        return cell_folder_name(self.optimiser, self.handling, self.seed)


def benchmark_configs(study: "Study", optimisers: Sequence[str], seeds: int | Sequence[int], budget: int,
                      handlings: Sequence[str] = ("penalty",)) -> list[dict[str, Any]]:
    """One study configuration (plain data) per (optimiser, constraint handling, seed), each with ``budget`` evaluations."""
    seed_list = list(range(1, seeds + 1)) if isinstance(seeds, int) else list(seeds)
    base = json.loads(json.dumps(study.config))
    base_opt = base.get("optimiser") or {}
    out = []
    for name in optimisers:
        for handling in handlings:
            for seed in seed_list:
                cfg = json.loads(json.dumps(base))
                opt = {"use": name, "constraint_handling": handling, "max_evaluations": int(budget)}
                if "m_teo_kg" in base_opt:
                    opt["m_teo_kg"] = base_opt["m_teo_kg"]
                if base_opt.get("use") == name:  # keep the study's own options for its optimiser
                    opt = {**{k: v for k, v in base_opt.items() if k not in ("generations",)}, **opt}
                cfg["optimiser"] = opt
                cfg["seed"] = int(seed)
                cfg["parallel"] = {"backend": "serial"}
                out.append(cfg)
    return out


def plan_cells(study: "Study", optimisers: Sequence[str], seeds: int | Sequence[int], budget: int,
               handlings: Sequence[str] = ("penalty",), extra_plugins: Sequence[str] = ()) -> list[Cell]:
    """The cells of a benchmark, each configuration checked (unknown optimiser names and bad
    options fail here, before anything runs, naming the optimiser)."""
    from rvw_framework.errors import StudyError
    from rvw_framework.evaluation.study import Study
    from rvw_framework.optimisation.execution import registry_with

    if not optimisers:
        raise RvwError("--optimisers is empty; give at least one optimiser name (rvw plugins --kind optimiser)")
    if isinstance(seeds, int) and seeds < 1:
        raise RvwError(f"--seeds must be >= 1; got {seeds}")
    if not isinstance(budget, int) or budget < 1:
        raise RvwError(f"--budget must be an integer >= 1 evaluations; got {budget}")
    registry = registry_with(tuple(extra_plugins))
    from rvw_framework.plugin.component import normalise_name

    known = registry.components("optimiser")  # names and aliases
    bad = [o for o in optimisers if normalise_name(o) not in known]
    if bad:
        raise RvwError(f"--optimisers: unknown optimiser {', '.join(repr(b) for b in bad)}; "
                       f"available: {', '.join(registry.names('optimiser'))}")
    cells = []
    for cfg in benchmark_configs(study, optimisers, seeds, budget, handlings):
        opt = cfg["optimiser"]
        try:
            Study.from_config(cfg, source="<benchmark>", registry=registry)
        except StudyError as exc:
            raise RvwError(f"optimiser {opt['use']!r} ({opt['constraint_handling']}) cannot run this study with a "
                           f"budget of {budget}: {exc}") from None
        cells.append(Cell(opt["use"], opt["constraint_handling"], int(cfg["seed"]), cfg))
    return cells


def cell_state(run_dir: Path, config: dict[str, Any]) -> str:
    """``new`` (nothing archived), ``partial`` (killed or still to finish) or ``finished``; raises
    RvwError when the folder holds a run of another configuration."""
    import sqlite3
    from contextlib import closing

    path = Path(run_dir) / ARCHIVE_NAME
    if not path.is_file():
        return "new"
    try:
        with closing(sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=30.0)) as db:
            meta = dict(db.execute("SELECT key, value FROM run").fetchall())
            n = int(db.execute("SELECT COUNT(*) FROM evaluations").fetchone()[0])
    except sqlite3.DatabaseError:
        return "partial"  # the resume reports the damage with its own message
    if n == 0:
        return "new"
    stored = json.loads(meta["config_json"]) if meta.get("config_json") else None
    if stored is not None and stored != config:
        diff = sorted(k for k in set(stored) | set(config) if stored.get(k) != config.get(k))
        raise RvwError(f"{run_dir} holds a run of another configuration (differs in: {', '.join(diff)}); "
                       "re-run the benchmark with its original options, choose another --out, or give --restart "
                       "to start every cell again")
    return "finished" if meta.get("status") == "finished" else "partial"


def run_cell(config: dict[str, Any], run_dir: str, extra_plugins: Sequence[str] = (),
             dask: str | None = None) -> dict[str, Any]:
    """Run (or resume, or skip when finished) one cell in ``run_dir``; module level so a process
    pool can run it. Returns {"run_dir", "state" (before the call), "wall_time_s"}."""
    from rvw_framework.evaluation.study import Study
    from rvw_framework.optimisation.driver import run_study
    from rvw_framework.optimisation.execution import registry_with

    t0 = time.perf_counter()
    state = cell_state(Path(run_dir), config)
    if state != "finished":
        study = Study.from_config(config, source="<benchmark>", registry=registry_with(tuple(extra_plugins)))
        run_study(study, out_dir=run_dir, resume=state == "partial", workers=1 if dask is None else None,
                  dask=dask, extra_plugins=tuple(extra_plugins))
    return {"run_dir": run_dir, "state": state, "wall_time_s": time.perf_counter() - t0}


def _pool_init() -> None:
    from rvw_framework.optimisation.execution import die_with_parent

    die_with_parent()  # a killed benchmark leaves no cell running (it would hold the cell's lock)


def run_benchmark(study: "Study", optimisers: Sequence[str], seeds: int | Sequence[int], budget: int,
                  out_dir: str | Path, handlings: Sequence[str] = ("penalty",), workers: int | None = None,
                  dask: str | bool | None = None, extra_plugins: Sequence[str] = (), restart: bool = False,
                  on_cell: Callable[[Cell, dict[str, Any]], None] | None = None, report: bool = True,
                  alpha: float = 0.05) -> BenchmarkResults:
    """Run every cell (see the module docstring) and write the benchmark's files in ``out_dir``:
    ``benchmark.csv`` (tidy: one row per optimiser, handling, seed and generation), ``cells.csv``,
    ``summary.csv``, ``benchmark.json`` (summary, cells, rank tests and verdicts),
    ``convergence.png`` and ``report.html``. ``on_cell(cell, info)`` is called as each cell ends.
    Returns the analysed results."""
    from rvw_framework.optimisation.execution import single_threaded_workers

    cells = plan_cells(study, optimisers, seeds, budget, handlings, extra_plugins)
    out = Path(out_dir)
    folder = RunFolder(out, "benchmark")
    folder.check_writable(list(BENCHMARK_OUTPUTS), "this benchmark")
    kind = folder_kind(out) if out.exists() else None
    if kind not in (None, "benchmark"):
        raise RvwError(f"{out} is an rvw {kind} folder, not a benchmark's; choose another --out")
    names = [c.name for c in cells]
    foreign = [n for n in names if (out / n).exists() and not (folder.owns(n + "/") and folder_kind(out / n) == "run")]
    if foreign:
        raise RvwError(f"{out} holds {', '.join(foreign)}, not runs of an rvw benchmark there: choose another "
                       "--out or move these folders away")
    out.mkdir(parents=True, exist_ok=True)
    folder.record([n + "/" for n in names])
    for c in cells:
        c.run_dir = out / c.name
        if restart and c.run_dir.exists():
            shutil.rmtree(c.run_dir)
    todo = []
    for c in cells:  # finished cells are read, not re-run (no process started for them)
        if cell_state(c.run_dir, c.config) == "finished":
            if on_cell:
                on_cell(c, {"run_dir": str(c.run_dir), "state": "finished", "wall_time_s": 0.0})
        else:
            todo.append(c)
    local_cluster = None
    address = dask if isinstance(dask, str) else None
    try:
        if dask:
            if dask is True:
                from distributed import Client, LocalCluster

                single_threaded_workers()
                local_cluster = LocalCluster(n_workers=int(workers or os.cpu_count() or 1), threads_per_worker=1,
                                             processes=True, dashboard_address=None)
                address = local_cluster.scheduler_address
            for c in todo:
                info = run_cell(c.config, str(c.run_dir), tuple(extra_plugins), address)
                if on_cell:
                    on_cell(c, info)
        else:
            n_workers = int(workers or os.cpu_count() or 1) if workers != 0 else int(os.cpu_count() or 1)
            if n_workers <= 1 or len(todo) <= 1:
                for c in todo:
                    info = run_cell(c.config, str(c.run_dir), tuple(extra_plugins))
                    if on_cell:
                        on_cell(c, info)
            else:
                import multiprocessing as mp
                from concurrent.futures import ProcessPoolExecutor, as_completed

                single_threaded_workers()
                pool = ProcessPoolExecutor(max_workers=min(n_workers, len(todo)), mp_context=mp.get_context("spawn"),
                                           initializer=_pool_init)
                try:
                    futs = {pool.submit(run_cell, c.config, str(c.run_dir), tuple(extra_plugins)): c for c in todo}
                    for f in as_completed(futs):
                        info = f.result()
                        if on_cell:
                            on_cell(futs[f], info)
                except BaseException:
                    # Ctrl-C, SIGTERM or a failed cell: stop the running cells now rather than wait
                    # for them (the pool's own shutdown would); their archives keep every finished
                    # evaluation and the next run resumes them
                    for proc in list(getattr(pool, "_processes", {}).values()):
                        proc.terminate()
                    pool.shutdown(wait=False, cancel_futures=True)
                    raise
                pool.shutdown(wait=True)
    finally:
        if local_cluster is not None:
            local_cluster.close()

    results = analyse([read_cell(c.run_dir) for c in cells], out, alpha)
    results.budget = budget  # type: ignore[attr-defined]
    write_outputs(results, out, folder, study_name=study.name, budget=budget, report=report)
    return results


def write_outputs(results: BenchmarkResults, out: Path, folder: RunFolder, study_name: str, budget: int,
                  report: bool = True) -> None:
    """The benchmark's files (see :func:`run_benchmark`), each listed in the folder's manifest."""
    from rvw_framework.optimisation.archive import dumps

    folder.write_text("benchmark.csv", results.tidy().to_csv(index=False))
    folder.write_text("cells.csv", results.cells_frame().to_csv(index=False))
    import pandas as pd

    folder.write_text("summary.csv", pd.DataFrame(results.summary()).to_csv(index=False))
    payload = {
        "study": study_name, "budget": budget, "objective": results.objective, "sense": results.sense,
        "best_known": results.best_known(), "summary": results.summary(),
        "cells": [c.summary() for c in results.cells],
        "tests": [{**t.__dict__, "verdict": t.verdict()} for t in results.tests],
    }
    folder.write_text("benchmark.json", dumps(payload) + "\n")
    from rvw_framework.benchmark.report import anytime_figure, write_benchmark_report
    from rvw_framework.report.style import figure_bytes

    folder.record(["convergence.png"])
    (out / "convergence.png").write_bytes(figure_bytes(anytime_figure(results), "png"))
    if report:
        write_benchmark_report(out, results=results, title=f"{study_name}: {budget} evaluations per run")

"""Evaluation backends: in-process, a local process pool, and Dask distributed.

Every backend maps a batch of design dicts to *records* (plain dicts, see :func:`evaluate_record`)
and reports each record the moment it completes (``on_result(index, record)``), so the caller can
archive it before the rest of the batch is done.

Workers never receive live plugin objects: they get the study configuration (plain data, as JSON)
and rebuild the study themselves (:func:`worker_study`, cached per process). Components from
plugins that are not installed as entry points (test-only or local plugins) reach workers through
``extra_plugins``: importable module names (``my_pkg.rvw_plugin``) or paths to ``.py`` files, which
each worker registers into its registry before rebuilding the study.

Worker death: a design whose worker dies is retried once; if it kills its worker again it is
recorded as ``failed: worker: ...``. No other result is lost: completed records have already been
reported. (Process pool: after a break the unfinished designs are re-run one at a time on a fresh
pool, so the culprit is identified. Dask: the scheduler's ``allowed-failures`` is set to 1 for the
local cluster this module starts; a remote cluster's own setting applies there.)
"""
from __future__ import annotations

import hashlib
import importlib
import importlib.util
import json
import os
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Mapping, Sequence

import numpy as np

from rvw_framework.errors import RvwError
from rvw_framework.evaluation.quantities import normalised
from rvw_framework.uncertainty.dispersions import split_sample

if TYPE_CHECKING:  # pragma: no cover
    from rvw_framework.plugin.registry import Registry
    from rvw_framework.evaluation.study import Study

OnResult = Callable[[int, dict[str, Any]], None]

#: Seconds to wait for a remote Dask scheduler to answer before giving up.
DASK_CONNECT_TIMEOUT_S = 10.0


class BackendError(RvwError):
    """The evaluation infrastructure failed (a lost scheduler, an unreachable cluster): not a
    design failure, so nothing is archived for the designs it did not evaluate."""


# --------------------------------------------------------------------------------------------
# One evaluation -> a plain record
# --------------------------------------------------------------------------------------------
def evaluate_record(study: "Study", design: Mapping[str, float], worker: str = "serial") -> dict[str, Any]:
    """Evaluate one design and reduce the Evaluation to plain, picklable, JSON-able data.

    Keys: design, mass_kg, objectives, constraints ({name: {value, limit, margin, unit}}), g (the
    normalised constraint values in study order; NaN for a failed design), g_names (the constraint
    of each entry of g, so the caller can check it against its own order), feasible (status ok and
    every margin >= 0; a study without constraints is feasible whenever ok), status,
    stage_times_s, wall_time_s, worker, summary (``Evaluation.summary()``).
    """
    names = [c.name for c in study.constraints]
    t0 = time.perf_counter()
    inputs: dict[str, float] = {}
    try:
        # a Monte Carlo sample carries its dispersed inputs as "dispersion:" keys (rvw montecarlo)
        plain, perturbation, inputs = split_sample(study, design)
        ev = study.evaluate(plain, perturbation=perturbation) if perturbation is not None else study.evaluate(design)
    except Exception as exc:  # the pipeline should never raise; never let a worker die of it
        return {
            "design": dict(design), "mass_kg": float("nan"), "objectives": {}, "constraints": {},
            "g": [float("nan")] * len(names), "g_names": names, "feasible": False,
            "status": f"failed: evaluate: {type(exc).__name__}: {exc}", "stage_times_s": {},
            "wall_time_s": time.perf_counter() - t0, "worker": worker, "summary": {},
        }
    wall = time.perf_counter() - t0
    ok = ev.status == "ok"
    g = normalised(ev.constraints, names) if ok else np.full(len(names), np.nan)
    feasible = bool(ok and np.all(np.isfinite(g)) and np.all(g <= 1.0))
    out = {
        "design": {k: float(v) for k, v in ev.design.items()},
        "mass_kg": float(ev.mass_kg),
        "objectives": {k: float(v) for k, v in ev.objectives.items()},
        "constraints": {k: c.summary() for k, c in ev.constraints.items()},
        "g": [float(v) for v in g],
        "g_names": names,
        "feasible": feasible,
        "status": ev.status,
        "stage_times_s": {k: float(v) for k, v in ev.stage_times_s.items()},
        "wall_time_s": wall,
        "worker": worker,
        "summary": ev.summary(),
    }
    if inputs:
        out["inputs"] = inputs
    return out


def study_config_json(study: "Study") -> str:
    """The study's configuration as JSON *in its own key order*: what workers rebuild the study from.

    Order matters: the constraints' order is the order of g and of the penalty's per-constraint
    exponent, g_min and g_max (sorting the keys once gave workers an alphabetical constraint list).
    """
    return json.dumps(study.config)


def align_g(record: dict[str, Any], names: Sequence[str]) -> dict[str, Any]:
    """``record`` with ``g`` in the order ``names`` (the main process's constraint order).

    A record carries the name of each g entry (``g_names``); a record from a worker whose study has
    other constraints is an error, never a silently mislabelled g.
    """
    got = record.get("g_names")
    if got is None or list(got) == list(names):
        return record
    if sorted(got) != sorted(names):
        raise RvwError(f"a worker evaluated constraints {list(got)}, the study has {list(names)}; "
                       "the worker rebuilt a different study (check --plugin and the installed plugins)")
    pos = {n: i for i, n in enumerate(got)}
    g = list(record["g"])
    return {**record, "g": [g[pos[n]] for n in names], "g_names": list(names)}


def worker_failure_record(design: Mapping[str, float], n_constraints: int, reason: str) -> dict[str, Any]:
    return {
        "design": dict(design), "mass_kg": float("nan"), "objectives": {}, "constraints": {},
        "g": [float("nan")] * n_constraints, "feasible": False, "status": f"failed: worker: {reason}",
        "stage_times_s": {}, "wall_time_s": float("nan"), "worker": "", "summary": {},
    }


# --------------------------------------------------------------------------------------------
# Rebuilding the study in a worker
# --------------------------------------------------------------------------------------------
def load_plugin_module(spec: str):
    """Import a plugin module by dotted name, or from a ``.py`` file path."""
    if spec.endswith(".py") or os.sep in spec or "/" in spec:
        path = Path(spec).resolve()
        name = "rvw_extra_" + hashlib.sha1(str(path).encode()).hexdigest()[:12]
        if name in sys.modules:
            return sys.modules[name]
        s = importlib.util.spec_from_file_location(name, path)
        if s is None or s.loader is None:
            raise ImportError(f"cannot load plugin file {spec}")
        mod = importlib.util.module_from_spec(s)
        sys.modules[name] = mod
        s.loader.exec_module(mod)
        return mod
    return importlib.import_module(spec)


_REGISTRIES: dict[tuple[str, ...], "Registry"] = {}


def registry_with(extra_plugins: Sequence[str] = ()) -> "Registry":
    """A registry of the installed plugins plus ``extra_plugins`` (module names or .py paths), cached."""
    from rvw_framework.plugin.registry import Registry, get_registry

    if not extra_plugins:
        return get_registry()
    key = tuple(extra_plugins)
    if key in _REGISTRIES:
        return _REGISTRIES[key]
    reg = _REGISTRIES[key] = Registry()
    for spec in extra_plugins:
        mod = load_plugin_module(spec)
        if not reg.pm.is_registered(mod):
            reg.register(mod, name=f"extra:{spec}")
    return reg


_STUDIES: dict[str, "Study"] = {}
_MALLOC_TUNED: list[bool] = []


def reuse_freed_memory() -> None:
    """Keep freed memory in this process for reuse (glibc only; elsewhere nothing happens).

    An evaluation allocates and frees arrays of a few MB (panels x heating times). glibc returns
    such blocks to the kernel at once (mmap/trim), so the next evaluation pays a page fault per 4 kB
    again, a few ms per evaluation (measured 5-10 %). Raising the mmap and trim thresholds keeps them
    in the heap. Called once in each evaluating process.
    """
    if _MALLOC_TUNED or not sys.platform.startswith("linux"):
        return
    _MALLOC_TUNED.append(True)
    try:
        import ctypes

        libc = ctypes.CDLL("libc.so.6")
        m_trim_threshold, m_mmap_threshold = -1, -3
        libc.mallopt(m_mmap_threshold, 32 * 1024 * 1024)  # glibc's largest allowed value
        libc.mallopt(m_trim_threshold, 512 * 1024 * 1024)
    except (OSError, AttributeError):  # not glibc (musl, ...): keep the allocator's defaults
        pass


def worker_study(config_json: str, extra_plugins: Sequence[str] = ()) -> "Study":
    """The study of ``config_json`` rebuilt in this process (cached by configuration)."""
    key = hashlib.sha1((config_json + "\0" + "\0".join(extra_plugins)).encode()).hexdigest()
    study = _STUDIES.get(key)
    if study is None:
        from rvw_framework.evaluation.study import Study

        reuse_freed_memory()
        study = Study.from_config(json.loads(config_json), source="<worker>", registry=registry_with(extra_plugins))
        _STUDIES[key] = study
    return study


def remote_evaluate(config_json: str, extra_plugins: Sequence[str], design: Mapping[str, float]) -> dict[str, Any]:
    """Dask worker entry point: rebuild the study once, evaluate one design."""
    worker = f"pid:{os.getpid()}"
    try:
        from distributed import get_worker

        worker = get_worker().address
    except Exception:
        pass
    return evaluate_record(worker_study(config_json, tuple(extra_plugins)), design, worker)


#: Thread-pool variables of the numeric libraries; one evaluation per core is the parallelism, so
#: threads inside a worker only oversubscribe the cores (measured: 2 workers ran slower than 1).
_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")


def single_threaded_workers() -> None:
    """Make worker processes started from now on single-threaded in BLAS/OpenMP (unless the user set it)."""
    for var in _THREAD_VARIABLES:
        os.environ.setdefault(var, "1")


#: Set in the environment of the fork server: the pid of the process that started it.
SERVER_PARENT_VARIABLE = "RVW_WORKER_SERVER_PARENT"


def die_with_parent(watchdog: bool = True, interval_s: float = 1.0) -> None:
    """End this process when its parent dies, so a killed ``rvw run`` leaves no workers behind.

    Linux: ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` (the kernel kills this process when the parent
    exits, however it exits). Elsewhere, and as a fallback, a daemon thread polls the parent pid
    every ``interval_s`` and exits when the process has been re-parented. A process whose parent
    is already gone exits at once.
    """
    import signal
    import threading

    parent = os.getppid()
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            pr_set_pdeathsig = 1
            ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, int(signal.SIGKILL), 0, 0, 0)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:  # the parent died before the request was in place
        os._exit(1)
    if watchdog:
        def watch() -> None:
            while True:
                time.sleep(interval_s)
                if os.getppid() != parent:
                    os._exit(1)

        threading.Thread(target=watch, name="rvw-parent-watchdog", daemon=True).start()


_POOL_STATE: dict[str, Any] = {}


def _pool_init(config_json: str, extra_plugins: tuple[str, ...]) -> None:
    die_with_parent()  # the parent is the fork server (or the run itself under spawn)
    _POOL_STATE["config"] = config_json
    _POOL_STATE["extra"] = extra_plugins
    worker_study(config_json, extra_plugins)  # build once, at start-up


def _pool_evaluate(design: Mapping[str, float]) -> dict[str, Any]:
    study = worker_study(_POOL_STATE["config"], _POOL_STATE["extra"])
    return evaluate_record(study, design, f"pid:{os.getpid()}")


# --------------------------------------------------------------------------------------------
# Backends
# --------------------------------------------------------------------------------------------
class SerialBackend:
    """Evaluate in this process with the live study (no rebuilding, any registry)."""

    name = "serial"
    workers = 1

    def __init__(self, study: "Study"):
        self.study = study
        reuse_freed_memory()

    def map(self, designs: Sequence[Mapping[str, float]], on_result: OnResult) -> None:
        for i, d in enumerate(designs):
            on_result(i, evaluate_record(self.study, d))

    def close(self) -> None:
        pass


#: What the fork server imports once, so forked workers start with it (plugins, numba, pymoo).
_FORKSERVER_PRELOAD = ("rvw_framework.optimisation.execution", "rvw_framework.evaluation.study", "rvw_framework.evaluation.pipeline",
                       "rvw_framework.optimisation.worker_preload")


def start_worker_server() -> None:
    """Start the process pool's fork server now, so its imports (about 1 s) overlap with whatever
    this process does before its first evaluation (loading the study). Optional: the pool starts it
    anyway; nothing happens where ``forkserver`` is unavailable or already running."""
    import multiprocessing as mp

    if "forkserver" not in mp.get_all_start_methods():
        return
    single_threaded_workers()  # the server's environment is what every worker inherits
    os.environ[SERVER_PARENT_VARIABLE] = str(os.getpid())
    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(list(_FORKSERVER_PRELOAD))
    from multiprocessing import forkserver

    forkserver.ensure_running()


class ProcessBackend:
    """A local process pool. Start method ``forkserver`` where available (safe with the threads numba
    and Dask start, and cheap to replace a dead worker: the server has rvw imported), else ``spawn``."""

    name = "process"

    def __init__(self, config_json: str, n_constraints: int, workers: int | None = None,
                 extra_plugins: Sequence[str] = (), start_method: str | None = None):
        import multiprocessing as mp

        if start_method is None:
            start_method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"

        single_threaded_workers()
        os.environ[SERVER_PARENT_VARIABLE] = str(os.getpid())
        self.config_json = config_json
        self.n_constraints = n_constraints
        self.workers = int(workers or os.cpu_count() or 1)
        self.extra_plugins = tuple(extra_plugins)
        self._ctx = mp.get_context(start_method)
        if start_method == "forkserver":
            self._ctx.set_forkserver_preload(list(_FORKSERVER_PRELOAD))
        self._pool: ProcessPoolExecutor | None = None

    def _executor(self, workers: int | None = None) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = ProcessPoolExecutor(
                max_workers=workers or self.workers, mp_context=self._ctx,
                initializer=_pool_init, initargs=(self.config_json, self.extra_plugins),
            )
        return self._pool

    def _reset(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = None

    def map(self, designs: Sequence[Mapping[str, float]], on_result: OnResult) -> None:
        pending = set(range(len(designs)))
        try:
            pool = self._executor()
            futures = {pool.submit(_pool_evaluate, dict(designs[i])): i for i in pending}
        except BrokenProcessPool:
            futures = {}
        broken = not futures and bool(pending)
        while futures:
            done, _ = wait(futures, return_when=FIRST_COMPLETED)
            for fut in done:
                i = futures.pop(fut)
                try:
                    rec = fut.result()
                except BrokenProcessPool:
                    broken = True
                    continue
                pending.discard(i)
                on_result(i, rec)
            if broken:
                for fut, i in list(futures.items()):  # harvest what finished before the break
                    if fut.done() and fut.exception() is None:
                        pending.discard(i)
                        on_result(i, fut.result())
                break
        if not broken:
            return
        # A worker died: run the unfinished designs one at a time so the culprit is known; each
        # gets one retry, then it is recorded as failed.
        self._reset()
        for i in sorted(pending):
            for attempt in (1, 2):
                try:
                    rec = self._executor().submit(_pool_evaluate, dict(designs[i])).result()
                    on_result(i, rec)
                    break
                except BrokenProcessPool:
                    self._reset()
                    if attempt == 2:
                        on_result(i, worker_failure_record(designs[i], self.n_constraints,
                                                           "the worker process died evaluating this design (twice)"))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


def _drop_traceback_records(record: Any) -> bool:
    return not record.exc_info


def _quiet_dask_tracebacks() -> None:
    """Drop the tracebacks distributed's client logs while it tries to reconnect to a lost
    scheduler: the run reports the loss itself, in one line (:class:`BackendError`)."""
    import logging

    for name in ("distributed.client", "distributed.utils"):
        logger = logging.getLogger(name)
        if _drop_traceback_records not in logger.filters:
            logger.addFilter(_drop_traceback_records)


class DaskBackend:
    """Dask distributed: a scheduler at ``address`` (``tcp://host:8786``), or a LocalCluster."""

    name = "dask"

    def __init__(self, config_json: str, n_constraints: int, address: str | None = None,
                 workers: int | None = None, extra_plugins: Sequence[str] = ()):
        try:
            import dask
            from distributed import Client, LocalCluster
        except ImportError:
            from rvw_framework.errors import RvwError

            raise RvwError("the Dask backend needs Dask: pip install 'rvw[dask]' "
                           "(or: pip install 'dask[distributed]')") from None

        self.config_json = config_json
        self.n_constraints = n_constraints
        self.extra_plugins = [str(Path(p).resolve()) if p.endswith(".py") else p for p in extra_plugins]
        self._cluster = None
        _quiet_dask_tracebacks()
        if address:
            try:
                self.client = Client(address, timeout=DASK_CONNECT_TIMEOUT_S)
            except (OSError, TimeoutError) as exc:
                raise BackendError(f"cannot reach the Dask scheduler at {address} within {DASK_CONNECT_TIMEOUT_S:g} s "
                                   f"({type(exc).__name__}: {exc}); is it running? Nothing was evaluated.") from None
        else:
            single_threaded_workers()
            with dask.config.set({"distributed.scheduler.allowed-failures": 1}):
                self._cluster = LocalCluster(
                    n_workers=int(workers or os.cpu_count() or 1), threads_per_worker=1, processes=True,
                    dashboard_address=None,
                )
                self.client = Client(self._cluster)
        self.workers = len(self.client.scheduler_info().get("workers", {})) or int(workers or 1)
        self.address = self.client.scheduler.address

    def map(self, designs: Sequence[Mapping[str, float]], on_result: OnResult) -> None:
        """Evaluate ``designs``; a design that killed its worker(s) (``KilledWorker``) is a design
        failure, anything else that stops a future (lost scheduler, cancelled futures, closed
        client) is infrastructure: the completed records are reported, then BackendError is raised
        and nothing is reported for the designs that were not evaluated."""
        from distributed import as_completed
        from distributed.scheduler import KilledWorker

        futures = {}
        lost: list[str] = []
        n_done = 0
        try:
            for i, d in enumerate(designs):
                fut = self.client.submit(remote_evaluate, self.config_json, self.extra_plugins, dict(d), pure=False)
                futures[fut] = i
            for fut in as_completed(list(futures)):
                i = futures[fut]
                try:
                    rec = fut.result()
                except KilledWorker as exc:  # the design killed its worker more than allowed-failures times
                    rec = worker_failure_record(designs[i], self.n_constraints, f"{type(exc).__name__}: {exc}")
                except Exception as exc:  # CancelledError, CommClosedError, ...: not the design's doing
                    lost.append(f"{type(exc).__name__}: {exc}".strip())
                    continue
                on_result(i, rec)
                n_done += 1
        except RvwError:  # raised by on_result (the caller's), not the cluster's
            raise
        except Exception as exc:  # ClosedClientError on submit, a connection lost while waiting
            lost.append(f"{type(exc).__name__}: {exc}".strip())
        if lost:
            raise BackendError(f"lost the Dask scheduler at {self.address} ({lost[0]}); "
                               f"{len(designs) - n_done} of this batch's {len(designs)} designs were not evaluated "
                               "and nothing was archived for them")

    def close(self) -> None:
        """Close the client (and the local cluster); a scheduler that is already gone is no error."""
        try:
            self.client.close(timeout=5)
        except Exception:
            pass
        if self._cluster is not None:
            try:
                self._cluster.close(timeout=10)
            except Exception:
                pass


def make_backend(study: "Study", workers: int | None = None, dask: str | bool | None = None,
                 extra_plugins: Sequence[str] = ()):
    """Choose the backend: ``dask`` (an address, or True for a local cluster) wins, then ``workers``
    (1 = in-process, N > 1 = process pool, 0 = all cores), then the study's ``parallel`` section
    (``backend: process`` with no ``workers`` uses every core)."""
    par = study.spec.parallel
    config_json = study_config_json(study)
    n_con = len(study.constraints)
    if dask or (dask is None and workers is None and par.backend == "dask"):
        address = dask if isinstance(dask, str) else par.address
        return DaskBackend(config_json, n_con, address or None, workers or par.workers, extra_plugins)
    if workers is None:
        if par.backend == "process":
            workers = par.workers or os.cpu_count() or 1
        else:
            workers = 1
    if workers == 0:
        workers = os.cpu_count() or 1
    if workers <= 1:
        return SerialBackend(study)
    return ProcessBackend(config_json, n_con, workers, extra_plugins)

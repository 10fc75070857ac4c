"""Numba's compilation, seen from the command line: say when compiled kernels are being built (the
first run in an environment, or after the sources changed), and time it apart from the evaluations.

Numba compiles a kernel the first time it is called with new argument types and keeps it in its
file cache (``cache=True``): later processes load it in milliseconds. Compilation is announced by
numba's ``numba:compile`` event, which fires only on a cache miss, so :func:`watch_compilation`
prints its message only when something is really compiled.

A first run compiles in two processes (:func:`warm_up`): the flight's kernels, about two thirds of
the compile time of ``studies/quick.yaml``, here, and meanwhile the kernels after the flight
(heating, conduction, constraints) in a forked process that evaluates the design on a stand-in
flight (:func:`stand_in_flight`: the real flight is what this process is busy compiling) and writes
them to numba's file cache, from which this process then loads them. The two compile disjoint sets
of functions; were a function in both, the locked cache saves of :mod:`rvw_framework.jit` keep both
copies sound. Whatever the helper did not compile (it failed, or the stand-in took another branch)
is compiled here as before.
"""
from __future__ import annotations

import os
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator

#: What the commands print when compilation starts.
COMPILING_MESSAGE = ("building the compiled kernels for this study (numba; once for these sources, cached for every "
                     "environment of this user; "
                     "this takes a while) ...")


@dataclass
class CompileWatch:
    """The compilation seen while watching: total seconds of the outermost compilations, and how
    many functions were compiled (outermost ones, i.e. the entry points of the kernels)."""

    notify: Callable[[], None] | None = None
    seconds: float = 0.0
    functions: int = 0
    processes: int = 1  # 2 when a helper process compiled some of the functions (see warm_up)
    _depth: int = 0
    _t0: float = 0.0
    _announced: bool = field(default=False, repr=False)
    _pid: int = field(default_factory=os.getpid, repr=False)  # a forked helper inherits the watch: only we announce

    @property
    def compiled(self) -> bool:
        return self.functions > 0

    def on_start(self) -> None:
        if self._depth == 0:
            self._t0 = time.perf_counter()
            if not self._announced and self.notify is not None and os.getpid() == self._pid:
                self._announced = True
                self.notify()
        self._depth += 1

    def on_end(self) -> None:
        self._depth -= 1
        if self._depth == 0:
            self.seconds += time.perf_counter() - self._t0
            self.functions += 1


@contextmanager
def watch_compilation(notify: Callable[[], None] | None = None) -> Iterator[CompileWatch]:
    """Within the block, record numba compilations in the returned :class:`CompileWatch`;
    ``notify()`` is called once, when the first compilation starts. Without numba, nothing happens."""
    watch = CompileWatch(notify)
    try:
        from numba.core import event
    except ImportError:  # pragma: no cover - numba is a dependency
        yield watch
        return

    class _Listener(event.Listener):
        def on_start(self, ev: Any) -> None:
            watch.on_start()

        def on_end(self, ev: Any) -> None:
            watch.on_end()

    with event.install_listener("numba:compile", _Listener()):
        yield watch


def warm_up(study: Any, notify: Callable[[], None] | None = None, parallel: bool | None = None) -> CompileWatch:
    """Evaluate the study's default design once, so every kernel it uses is compiled (or loaded
    from the cache) before anything is timed; the returned watch says how long compiling took (s,
    wall) and how many entry points were compiled, by this process and the helper.

    ``parallel``: compile in two processes (see the module); None: where a process can be forked
    (:func:`can_split`)."""
    if parallel is None:
        parallel = can_split()
    with watch_compilation(notify) as watch:
        if parallel:
            t0 = time.perf_counter()
            helper = split_compilation(study)
            if watch.compiled or helper.functions:  # what was waited for is the compile time
                watch.seconds = time.perf_counter() - t0
                watch.functions += helper.functions
                watch.processes = 2 if helper.functions else 1
        study.evaluate(None)
    return watch


#: How long (s) this process waits for the helper's compilations before going on without them
HELPER_TIMEOUT_S = 300.0


def can_split() -> bool:
    """Whether :func:`warm_up` compiles in two processes: a second core, ``fork`` (POSIX), one
    thread here (forking a threaded process can deadlock the child), and not RVW_COMPILE_PROCESSES=1."""
    from rvw_framework.forking import fork_is_safe, usable_cores

    return usable_cores() >= 2 and fork_is_safe() and os.environ.get("RVW_COMPILE_PROCESSES", "") != "1"


def split_compilation(study: Any, timeout_s: float = HELPER_TIMEOUT_S) -> CompileWatch:
    """Fly the default design here (compiling the front stages and the trajectory) while a forked
    helper evaluates it on :func:`stand_in_flight`, compiling the later stages into numba's file
    cache; wait for the helper (at most ``timeout_s``). Returns what the helper reported it
    compiled (nothing if it failed: the evaluation that follows compiles what it lacks)."""
    from rvw_framework.evaluation.pipeline import _front

    full = study.design_space.complete(None)
    try:  # front stages first, so the helper inherits whatever they compile
        vehicle, _, mass, aero = _front(study, full, lambda name, fn, *args, check=True: fn(*args), {})
    except Exception:  # the default design cannot be evaluated: the evaluation will say why
        return CompileWatch()
    with watch_compilation() as flight:
        # a flight that compiled nothing found the cache warm: the helper only loads it, and is not waited for
        return run_beside(lambda: study.trajectory.fly(vehicle, mass, aero, study.atmosphere, full),
                          lambda: _evaluate_on_stand_in(study), timeout_s, wait=lambda: flight.compiled)


def run_beside(lead: Callable[[], Any], helper: Callable[[], Any], timeout_s: float = HELPER_TIMEOUT_S,
               wait: Callable[[], bool] = lambda: True) -> CompileWatch:
    """``lead()`` here while ``helper()`` runs in a forked process; then, if ``wait()``, wait for
    the helper (at most ``timeout_s``, after which it is terminated) and return its compilations as
    it reported them (an empty watch if it raised, died or timed out). Without ``wait()``, return at
    once with an empty watch, the helper left to finish alone. An exception of ``lead`` is
    swallowed: it only warms up, and the real evaluation meets the same problem and reports it."""
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    receive, send = ctx.Pipe(duplex=False)
    child = ctx.Process(target=_helper_main, args=(helper, send), daemon=True, name="rvw-compile-helper")
    child.start()
    send.close()
    try:
        try:
            lead()
        except Exception:
            pass
        if not wait():
            receive.close()
            return CompileWatch()  # the process is reaped by multiprocessing (next start, or exit)
        child.join(timeout_s)
        if receive.poll():
            functions, seconds = receive.recv()
            return CompileWatch(seconds=seconds, functions=functions)
        return CompileWatch()
    except EOFError:  # the helper died before reporting
        return CompileWatch()
    finally:
        if wait() and child.is_alive():
            child.terminate()
            child.join(5.0)
        receive.close()


def _helper_main(helper: Callable[[], Any], send: Any) -> None:
    """In the forked helper: run ``helper()`` watching its compilations, send (functions, seconds).
    A failure (or Ctrl-C) ends it quietly: this process compiles what it lacks, and reports any
    error of its own evaluation."""
    try:
        with watch_compilation() as watch:
            helper()
        send.send((watch.functions, watch.seconds))
    except BaseException:
        pass
    finally:
        send.close()


def _evaluate_on_stand_in(study: Any) -> None:
    """Evaluate the default design with the trajectory replaced by :func:`stand_in_flight` (in the
    helper process: its copy of the study is changed, not this one's)."""
    study.trajectory = _StandInTrajectory(study.trajectory)
    study.evaluate(None)


class _StandInTrajectory:
    """The study's trajectory, except that ``fly`` returns :func:`stand_in_flight` without flying."""

    def __init__(self, real: Any):
        self._real = real

    def __getattr__(self, name: str) -> Any:
        return getattr(self._real, name)

    def fly(self, vehicle: Any, mass: Any, aero: Any, atmosphere: Any, params: Any) -> Any:
        return stand_in_flight(atmosphere, float(mass.total_kg))


def stand_in_flight(atmosphere: Any, mass_kg: float, duration_s: float = 1500.0, n: int = 151) -> Any:
    """A made-up glide, not a solution of any equations of motion: 120 km and 7.8 km/s down to the
    ground at 10 m/s over ``duration_s`` (s), angle of attack 40 deg falling to 10 deg, the free
    stream from ``atmosphere``. It has the fields, shapes and types of a real
    :class:`~rvw_framework.model.FlightHistory`, so the stages after the flight run on it and compile
    the same specialisations as on a real flight; no event, so heating runs to its last state."""
    import numpy as np

    from rvw_framework.model import FlightHistory

    t = np.linspace(0.0, duration_s, n)
    s = t / duration_s
    h = 120e3 * (1.0 - s) ** 1.5
    v = 10.0 + 7820.0 * (1.0 - s) ** 2
    air = atmosphere(h)
    mach = v / air.speed_of_sound_m_s
    q = 0.5 * air.density_kg_m3 * v * v
    zeros = np.zeros(n)
    return FlightHistory(
        time_s=t, altitude_m=h, velocity_m_s=v, flight_path_angle_rad=np.full(n, -np.radians(2.0)),
        downrange_m=np.cumsum(v) * (t[1] - t[0]), density_kg_m3=np.asarray(air.density_kg_m3, dtype=float),
        temperature_K=np.asarray(air.temperature_K, dtype=float), pressure_Pa=np.asarray(air.pressure_Pa, dtype=float),
        mach=mach, dynamic_pressure_Pa=q, alpha_rad=np.radians(40.0 - 30.0 * s), normal_load_factor=zeros.copy(),
        axial_load_factor=zeros.copy(), total_load_factor=zeros.copy(), mass_kg=mass_kg)

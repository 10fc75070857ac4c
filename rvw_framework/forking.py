"""When this process may use helper processes: the cores it may run on, and whether forking it is
safe. Shared by the two-process compile (:mod:`rvw_framework.evaluation.compiled`) and the report's
drawing processes (:mod:`rvw_framework.report.render_pool`)."""
from __future__ import annotations

import multiprocessing
import os
import threading


def usable_cores() -> int:
    """The cores this process may run on (its CPU affinity where the OS has one)."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def fork_is_safe() -> bool:
    """``fork`` exists here (POSIX) and this process runs one thread: a forked child inherits only
    the forking thread, so a lock another thread held would never be released in it."""
    return "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1

"""The end of a run that archives its evaluations (an optimisation, a Monte Carlo): its status in
the archive when it stops on an error, and the release of its archive and folder lock.

Shared by :mod:`rvw_framework.optimisation.driver` and :mod:`rvw_framework.uncertainty.montecarlo`,
so both record a stop alike: ``failed`` for an rvw error (the run cannot go on as asked),
``interrupted`` for anything else (Ctrl-C, SIGTERM, a crash), which ``--resume`` continues.
"""
from __future__ import annotations

from typing import Any, Callable

from rvw_framework.errors import RvwError


def mark_stopped(archive: Any | None, exc: BaseException, before: Callable[[], None] | None = None) -> None:
    """After ``exc`` stopped the run: ``before()`` (e.g. archive the results already received),
    then the archive's status. Never raises: the error that stopped the run matters more."""
    if archive is None:
        return
    try:
        if before is not None:
            before()
        archive.set_meta(status="failed" if isinstance(exc, RvwError) else "interrupted")
    except Exception:
        pass


def release(archive: Any | None, folder: Any | None) -> None:
    """Close the archive and unlock the run folder (either may be None)."""
    if archive is not None:
        archive.close()
    if folder is not None:
        folder.unlock()

"""Numba set-up shared by every compiled kernel of rvw: :func:`prepare` before any compilation.

Why: numba's CPU implementation of the error raised when an array assigned into a slice has the
wrong shape (``a[i] = b``) formats both shapes into an f-string, so the first kernel with such an
assignment compiles numba's whole string machinery (``str(int)``, concatenation, ``repr``): about
a quarter of the CPU time of compiling rvw's kernels on a fresh install (measured on
``studies/quick.yaml``: 49 s instead of 65 s of CPU on a loaded 2-core machine). rvw's kernels
never assign mismatched shapes (their arrays are sized by construction), so the message is
replaced by numba's own target-independent one, "cannot assign slice from input of different
size": the same ValueError without the shapes. The compiled results are otherwise identical.
Set ``RVW_NUMBA_SHAPE_MESSAGES=1`` to keep numba's detailed message (for debugging a kernel).

Also: numba's file cache updates a function's index without a lock (read the index, pick the next
free data-file number, write both), so two processes saving different specialisations of one
function at once can both take ``.1.nbc``, and the index then names the other's machine code. rvw
compiles in two processes on a first run (:mod:`rvw_framework.evaluation.compiled`) and its pool
workers may compile too, so a save here holds an exclusive ``flock`` on the cache folder and writes
the data before the index entry that names it (POSIX; elsewhere numba's own save is kept).

And: the kernels are cached in one folder per user shared by every environment with the same
sources (:mod:`rvw_framework.kernel_cache`).
"""
from __future__ import annotations

import itertools
import os
from contextlib import contextmanager
from typing import Iterator

_done = False


def prepare() -> None:
    """Apply the set-up once per process (idempotent; a numba without the expected internals is
    left as it is: only compile time is at stake)."""
    global _done
    if _done:
        return
    _done = True
    from rvw_framework.kernel_cache import install

    install()  # the per-user cache shared by environments (rvw_framework/kernel_cache.py)
    _lock_cache_saves()
    if os.environ.get("RVW_NUMBA_SHAPE_MESSAGES", "") not in ("", "0"):
        return
    try:
        from numba.core.registry import cpu_target
        from numba.np import arrayobj

        cpu, generic = arrayobj.ol_raise_with_shape_context_cpu, arrayobj.ol_raise_with_shape_context_generic
        typing = cpu_target.typing_context
        typing.refresh()
        for template in typing.resolve_value_type(arrayobj.raise_with_shape_context).templates:
            if getattr(template, "_overload_func", None) is cpu:
                template._overload_func = generic
    except Exception:  # pragma: no cover - another numba version: compile as numba does
        pass


@contextmanager
def cache_folder_lock(path: str) -> Iterator[None]:
    """An exclusive advisory lock on the folder ``path`` (every process saving into it waits)."""
    import fcntl

    fd = os.open(path, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # closing releases the lock


def _locked_save(self, key, data) -> None:
    """numba's ``IndexDataCacheFile.save`` under :func:`cache_folder_lock`, data before index."""
    with cache_folder_lock(self._cache_path):
        overloads = self._load_index()
        name = overloads.get(key)
        if name is None:
            taken = set(overloads.values())
            name = next(n for n in map(self._data_name, itertools.count(1)) if n not in taken)
        self._save_data(name, data)  # first: a reader that finds the entry finds its data
        if overloads.get(key) != name:
            overloads[key] = name
            self._save_index(overloads)


def _lock_cache_saves() -> None:
    try:
        import fcntl  # noqa: F401 - POSIX only
        from numba.core.caching import IndexDataCacheFile

        required = ("_load_index", "_save_index", "_save_data", "_data_name", "save")
        if not all(hasattr(IndexDataCacheFile, name) for name in required):  # pragma: no cover - other numba
            return
    except ImportError:  # pragma: no cover - not POSIX: numba's own save
        return
    IndexDataCacheFile.save = _locked_save


_single: set[int] = set()


def single_specialisation(dispatcher, signature):
    """``dispatcher`` compiled (or loaded from numba's cache) for ``signature`` alone, once per
    process; from then on numba converts each call's arguments to it (a C array to an 'A' one, a
    writable array to a readonly one) rather than compiling another specialisation.

    Why: a kernel that reads arrays of any layout is otherwise compiled once per layout a study
    happens to pass (full arrays, broadcast views, writable or not): three compilations of the
    radiative-equilibrium kernel in ``studies/quick.yaml`` for one that does the same arithmetic."""
    key = id(dispatcher)
    if key not in _single:
        dispatcher.compile(signature)
        dispatcher.disable_compile()
        _single.add(key)
    return dispatcher

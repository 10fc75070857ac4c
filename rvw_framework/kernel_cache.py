"""One numba cache per user for rvw's compiled kernels, shared by every environment that has the
same rvw sources: a new clone, a new virtual environment or a reinstall of the same code loads the
kernels another one compiled, instead of compiling them again (about 10 s on a 2-core machine).

Where: ``RVW_CACHE_DIR``, else ``$XDG_CACHE_HOME/rvw``, else ``~/.cache/rvw``; in it
``numba/<key>/<package>/<folder>``, where ``<key>`` hashes the contents of every ``.py`` file of
``rvw_framework`` and ``rvw_plugins`` with the Python and numba versions and the machine.

Why the key covers every file: numba checks only the source file of the function it loads, but a
compiled kernel contains the kernels it calls, which may live in other files. With numba's own
cache in each ``__pycache__``, editing a called kernel's file leaves its callers' cached machine
code stale. Here any change to any source file is a new folder, so nothing stale is ever loaded,
and two installations share a folder only when all their sources are the same bytes.

Not used when ``NUMBA_CACHE_DIR`` is set (numba's own choice is respected), with
``RVW_SHARED_CACHE=0``, for code outside the two packages (a user's plugin caches where numba puts
it), or where the folder cannot be written (numba then caches in ``__pycache__`` as before).
The :data:`KEEP` most recently used key folders are kept; older ones are removed when a new one is
made.
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import platform
import shutil
import sys
from pathlib import Path

#: key folders kept (a developer editing the sources makes a new one per edit that compiles)
KEEP = 4
PACKAGES = ("rvw_framework", "rvw_plugins")

_installed = False
_touched = False
_key: str | None = None
_roots: dict[str, Path] | None = None


def cache_root() -> Path:
    """The user's rvw cache folder (see the module)."""
    env = os.environ.get("RVW_CACHE_DIR", "").strip()
    if env:
        return Path(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME", "").strip()
    return (Path(xdg).expanduser() if xdg else Path.home() / ".cache") / "rvw"


def package_roots() -> dict[str, Path]:
    """The source folder of each of :data:`PACKAGES` that is installed (found without importing it)."""
    global _roots
    if _roots is None:
        roots = {}
        for name in PACKAGES:
            try:
                spec = importlib.util.find_spec(name)
            except (ImportError, ValueError):
                spec = None
            if spec is not None and spec.submodule_search_locations:
                roots[name] = Path(list(spec.submodule_search_locations)[0]).resolve()
        _roots = roots
    return _roots


def tree_key(roots: dict[str, Path]) -> str:
    """Hash of every ``.py`` file's path (relative to its package) and bytes under ``roots``, with
    the interpreter, numba and the machine: equal only for the same sources on the same platform."""
    import numba

    h = hashlib.sha256()
    h.update(f"{sys.version}|{getattr(sys, 'abiflags', '')}|numba {numba.__version__}|"
             f"{platform.machine()}|{platform.system()}".encode())
    for name in sorted(roots):
        root = roots[name]
        for path in sorted(root.rglob("*.py")):
            if "__pycache__" in path.parts:
                continue
            h.update(f"\0{name}/{path.relative_to(root).as_posix()}\0".encode())
            h.update(path.read_bytes())
    return h.hexdigest()[:20]


def key() -> str:
    global _key
    if _key is None:
        _key = tree_key(package_roots())
    return _key


def _prune(numba_dir: Path, current: str) -> None:
    """Remove all but the :data:`KEEP` most recently used key folders (never the current one)."""
    try:
        folders = sorted((p for p in numba_dir.iterdir() if p.is_dir() and p.name != current),
                         key=lambda p: p.stat().st_mtime, reverse=True)
    except OSError:
        return
    for old in folders[KEEP - 1:]:
        shutil.rmtree(old, ignore_errors=True)


def _touch(folder: Path) -> None:
    """Mark the key folder as used now, once per process: pruning keeps the most recently used."""
    global _touched
    if not _touched:
        _touched = True
        try:
            os.utime(folder)
        except OSError:
            pass


def _locator_class():
    from numba.core import caching, config

    class SharedCacheLocator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
        """numba cache locator for rvw's own source files: the shared per-user folder (see the module)."""

        def __init__(self, py_func, py_file, cache_path: str):
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            self._cache_path = cache_path

        def get_cache_path(self) -> str:
            return self._cache_path

        @classmethod
        def from_function(cls, py_func, py_file):
            if config.CACHE_DIR or os.environ.get("RVW_SHARED_CACHE", "") == "0":
                return None
            try:
                path = Path(py_file).resolve()
            except OSError:
                return None
            for name, root in package_roots().items():
                if root in path.parents:
                    break
            else:
                return None
            numba_dir = cache_root() / "numba"
            new = not (numba_dir / key()).exists()
            folder = numba_dir / key() / name / path.parent.relative_to(root)
            self = cls(py_func, py_file, str(folder))
            try:
                self.ensure_cache_path()
            except OSError:
                return None  # not writable: numba's next locator (the __pycache__ folder)
            if new:
                _prune(numba_dir, key())
            _touch(numba_dir / key())
            return self

    return SharedCacheLocator


def install() -> None:
    """Put the shared locator first in numba's list (once per process; before any rvw kernel is
    decorated, since numba picks a function's cache folder when it is decorated)."""
    global _installed
    if _installed:
        return
    _installed = True
    try:
        from numba.core import caching

        impl = caching.CacheImpl
        if not hasattr(caching, "_SourceFileBackedLocatorMixin"):  # pragma: no cover - another numba
            return
    except ImportError:  # pragma: no cover - numba is a dependency
        return
    impl._locator_classes = [_locator_class(), *impl._locator_classes]

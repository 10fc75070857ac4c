"""A folder rvw writes into: the exclusive lock of a run, and the manifest of the files rvw wrote.

``manifest.json`` lists, relative to the folder, every file the tool wrote there, with the kind of
folder (``run``, ``benchmark`` or ``report``)::

    {"tool": "rvw", "kind": "run", "created": "2024-...", "files": ["archive.sqlite", "best.json", ...]}

Rules: a file that exists and is not in the manifest was not written by rvw, so rvw never
overwrites or deletes it (the run stops first, naming the file); only listed files are replaced or
removed. A folder written by an older rvw (an archive with a run configuration but no manifest) is
adopted: the standard files that exist are listed. ``.rvw.lock`` is the run lock: an exclusive
``flock`` held for the whole run, so two runs (or a run and a ``--resume``) never share a folder.
"""
from __future__ import annotations

import datetime as _dt
import json
import os
import sqlite3
from pathlib import Path
from typing import Any, Iterable

from rvw_framework.errors import RvwError

#: The names of the files in a run folder: defined here only.
ARCHIVE_NAME = "archive.sqlite"
BEST_NAME = "best.json"
HISTORY_NAME = "history.csv"
STUDY_NAME = "study.yaml"
REPORT_NAME = "report.html"
MANIFEST_NAME = "manifest.json"
LIVE_NAME = "live.html"  # rvw run --live: the page that follows the run
LOCK_NAME = ".rvw.lock"
#: The files a run writes in its folder (besides the report, see ``REPORT_FILES``).
RUN_FILES = (ARCHIVE_NAME, f"{ARCHIVE_NAME}-wal", f"{ARCHIVE_NAME}-shm", BEST_NAME, HISTORY_NAME, STUDY_NAME, LOCK_NAME,
             LIVE_NAME)
REPORT_FILES = (REPORT_NAME,)
BENCHMARK_FILES = ("benchmark.json", "benchmark.csv", "cells.csv", "summary.csv", "convergence.png", REPORT_NAME)


class FolderError(RvwError):
    """A folder rvw must not write into (foreign files, a lock held by another run)."""


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


class RunFolder:
    """A folder rvw writes into, with its manifest (see the module docstring)."""

    def __init__(self, path: str | Path, kind: str = "run"):
        self.path = Path(path)
        self.kind = kind
        self._lock_fd: int | None = None

    # -- manifest ----------------------------------------------------------------------------
    @property
    def manifest_path(self) -> Path:
        return self.path / MANIFEST_NAME

    def manifest(self) -> dict[str, Any] | None:
        """The folder's manifest, or None (no manifest, or not one written by rvw)."""
        try:
            data = json.loads(self.manifest_path.read_text())
        except (OSError, ValueError):
            return None
        if not isinstance(data, dict) or data.get("tool") != "rvw" or not isinstance(data.get("files"), list):
            return None
        return data

    def folder_kind(self) -> str | None:
        """``run``/``benchmark``/``report`` from the manifest; ``run`` for a legacy rvw run folder."""
        m = self.manifest()
        if m is not None:
            return str(m.get("kind"))
        return "run" if is_legacy_run(self.path) else None

    def owned(self) -> set[str]:
        """Files (relative paths) rvw wrote here: the manifest's, or a legacy run's standard files."""
        m = self.manifest()
        if m is not None:
            return {str(f) for f in m["files"]}
        if is_legacy_run(self.path):
            names = [*RUN_FILES, *REPORT_FILES]
            figures = self.path / "report"
            found = {n for n in names if (self.path / n).exists()}
            if figures.is_dir():
                found |= {f"report/{p.name}" for p in figures.iterdir() if p.suffix in (".png", ".svg")}
            return found
        return set()

    def owns(self, name: str, owned: set[str] | None = None) -> bool:
        """Whether rvw wrote ``name`` (listed, or below a listed folder ``dir/`` that rvw created)."""
        owned = self.owned() if owned is None else owned
        return name in owned or any(o.endswith("/") and name.startswith(o) for o in owned)

    def foreign(self, names: Iterable[str]) -> list[str]:
        """Those of ``names`` that exist here but were not written by rvw."""
        owned = self.owned()
        return [n for n in names if not self.owns(n, owned) and (self.path / n).exists()]

    def make_dir(self, name: str) -> Path:
        """Create the sub-folder ``name`` if it does not exist, and then list it as rvw's (so are
        the files in it); an existing folder stays the user's unless rvw created it."""
        path = self.path / name
        if not path.exists():
            path.mkdir(parents=True)
            self.record([name.rstrip("/") + "/"])
        return path

    def check_writable(self, names: Iterable[str], what: str = "this run") -> None:
        """Raise FolderError when one of ``names`` exists here and was not written by rvw."""
        bad = self.foreign(names)
        if bad:
            raise FolderError(
                f"{self.path} holds {', '.join(bad)}, not written by rvw (no entry in its {MANIFEST_NAME}); "
                f"{what} would overwrite {'it' if len(bad) == 1 else 'them'}: choose another folder (--out) "
                "or move these files away")

    def record(self, names: Iterable[str]) -> None:
        """Add ``names`` (relative paths) to the manifest (written atomically)."""
        self.path.mkdir(parents=True, exist_ok=True)
        m = self.manifest() or {"tool": "rvw", "kind": self.kind, "created": _now(),
                                "files": sorted(self.owned())}
        files = set(m["files"]) | set(names) | {MANIFEST_NAME}
        m["files"] = sorted(files)
        tmp = self.manifest_path.with_name(f".{MANIFEST_NAME}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps(m, indent=1) + "\n")
        os.replace(tmp, self.manifest_path)

    def forget(self, names: Iterable[str]) -> None:
        m = self.manifest()
        if m is None:
            return
        m["files"] = sorted(set(m["files"]) - set(names))
        tmp = self.manifest_path.with_name(f".{MANIFEST_NAME}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps(m, indent=1) + "\n")
        os.replace(tmp, self.manifest_path)

    def write_text(self, name: str, text: str) -> Path:
        """Write ``name`` (refused when it exists and is not rvw's), atomically, and list it."""
        self.check_writable([name])
        path = self.path / name
        self.record([name])
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        tmp.write_text(text)
        os.replace(tmp, path)
        return path

    def remove_owned(self, names: Iterable[str]) -> None:
        """Delete those of ``names`` that rvw wrote here; anything else is left alone."""
        owned = self.owned()
        gone = []
        for n in names:
            if self.owns(n, owned):
                try:
                    (self.path / n).unlink()
                except FileNotFoundError:
                    pass
                gone.append(n)
        self.forget(gone)

    # -- lock --------------------------------------------------------------------------------
    def lock(self) -> None:
        """Take the folder's exclusive lock (held until :meth:`unlock` or the process ends)."""
        import fcntl

        self.path.mkdir(parents=True, exist_ok=True)
        self.check_writable([LOCK_NAME])
        fd = os.open(self.path / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            try:
                holder = os.read(fd, 64).decode(errors="replace").strip()
            finally:
                os.close(fd)
            raise FolderError(f"{self.path} is in use by another rvw run ({holder or 'pid unknown'}); "
                              "wait for it to finish, or choose another --out") from None
        os.ftruncate(fd, 0)
        os.write(fd, f"pid {os.getpid()}\n".encode())
        self._lock_fd = fd
        self.record([LOCK_NAME])

    def unlock(self) -> None:
        if self._lock_fd is not None:
            os.close(self._lock_fd)  # closing the descriptor releases the flock
            self._lock_fd = None

    def __enter__(self) -> "RunFolder":
        self.lock()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.unlock()


def check_study_name(name: str) -> str:
    """A study name is a plain folder name (it becomes part of the run folder's path): letters,
    digits, ``. _ -`` and spaces, not starting with a dot; raises ValueError naming what is wrong."""
    import re

    if not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_. -]{0,99}", name or ""):
        raise ValueError(f"name {name!r} is not a plain name: use letters, digits, '.', '_', '-' and spaces "
                         "(at most 100, not starting with '.' or '-'); no path separators or '..'")
    return name


def check_study_output(output: str) -> str:
    """A study's ``output`` is a relative path inside the working folder, with ``{name}`` as its only
    placeholder: no absolute path, no ``..`` (give ``--out`` on the command line to write elsewhere)."""
    import string
    from pathlib import PurePosixPath, PureWindowsPath

    try:
        fields = [(f, spec, conv) for _, f, spec, conv in string.Formatter().parse(output) if f is not None]
    except ValueError as exc:
        raise ValueError(f"output {output!r} is not a valid path template ({exc}); '{{name}}' is the only placeholder")
    if any(f != "name" or spec or conv for f, spec, conv in fields):
        raise ValueError(f"output {output!r}: '{{name}}' is the only placeholder allowed")
    if not output.strip():
        raise ValueError("output is empty; give a relative folder such as 'runs/{name}'")
    if PurePosixPath(output).is_absolute() or PureWindowsPath(output).is_absolute() or output.startswith("~"):
        raise ValueError(f"output {output!r} is an absolute path; a study file may only name a folder relative to "
                         "where rvw runs (e.g. 'runs/{name}'); use --out on the command line to write elsewhere")
    if ".." in PurePosixPath(output.replace("\\", "/")).parts:
        raise ValueError(f"output {output!r} leaves the working folder ('..'); use a relative folder such as "
                         "'runs/{name}', or --out on the command line")
    return output


def is_legacy_run(path: str | Path) -> bool:
    """A run folder of an rvw without manifests: an archive whose run table has a configuration."""
    arch = Path(path) / ARCHIVE_NAME
    if not arch.is_file():
        return False
    try:
        db = sqlite3.connect(f"file:{arch}?mode=ro", uri=True, timeout=5.0)
        try:
            return db.execute("SELECT 1 FROM run WHERE key = 'config_json'").fetchone() is not None
        finally:
            db.close()
    except sqlite3.Error:
        return False


def folder_kind(path: str | Path) -> str | None:
    """``run``, ``benchmark``, ``report`` (by the manifest; legacy runs by their archive) or None."""
    return RunFolder(path).folder_kind()

"""Numba's compilation, seen from the command line: say when compiled kernels are being built (the
first run in an environment, or after the sources changed), and time it apart from the evaluations.

Numba compiles a kernel the first time it is called with new argument types and keeps it in its
file cache (``cache=True``): later processes load it in milliseconds. Compilation is announced by
numba's ``numba:compile`` event, which fires only on a cache miss, so :func:`watch_compilation`
prints its message only when something is really compiled.
"""
from __future__ import annotations

import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator

#: What the commands print when compilation starts.
COMPILING_MESSAGE = ("building the compiled kernels for this study (numba; once per environment, cached afterwards; "
                     "this takes a while) ...")


@dataclass
class CompileWatch:
    """The compilation seen while watching: total seconds of the outermost compilations, and how
    many functions were compiled (outermost ones, i.e. the entry points of the kernels)."""

    notify: Callable[[], None] | None = None
    seconds: float = 0.0
    functions: int = 0
    _depth: int = 0
    _t0: float = 0.0
    _announced: bool = field(default=False, repr=False)

    @property
    def compiled(self) -> bool:
        return self.functions > 0

    def on_start(self) -> None:
        if self._depth == 0:
            self._t0 = time.perf_counter()
            if not self._announced and self.notify is not None:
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


def warm_up(study: Any, notify: Callable[[], None] | None = None) -> CompileWatch:
    """Evaluate the study's default design once, so every kernel it uses is compiled (or loaded
    from the cache) before anything is timed; the returned watch says how long compiling took."""
    with watch_compilation(notify) as watch:
        study.evaluate(None)
    return watch

"""Render a report's figures on every core: the figures are split among forked processes.

Why: drawing (constrained layout, then the Agg raster and PNG encoding) is most of a report's time,
and a report is written when the run has finished, so the other cores are idle. A forked process
inherits the figures already built in memory, so nothing is pickled but the finished bytes. Where
fork is unavailable (Windows, macOS' default spawn is not used here), with ``processes=1``, or for a
few figures, or while other threads run (a forked child could inherit a lock one of them holds),
everything is drawn in this process. A child that fails, dies or takes longer than
:data:`CHILD_TIMEOUT_S` leaves its figures to this process, so the result is the same bytes either way.

``RVW_REPORT_PROCESSES`` overrides the number of processes (1: draw serially).
"""
from __future__ import annotations

import multiprocessing
import os
from typing import Sequence

from matplotlib.figure import Figure

from rvw_framework.forking import fork_is_safe, usable_cores
from rvw_framework.report.style import figure_bytes

#: fewer figures than this per process are not worth a fork
MIN_FIGURES_PER_PROCESS = 3
#: how long (s) to wait for a child's figures before drawing them here (a child should take seconds)
CHILD_TIMEOUT_S = 300.0


def default_processes() -> int:
    """Processes to draw with: ``RVW_REPORT_PROCESSES``, else the cores this process may use (at most 4)."""
    env = os.environ.get("RVW_REPORT_PROCESSES", "").strip()
    if env:
        try:
            n = int(env)
        except ValueError:
            n = 0
        if n < 1:
            raise ValueError(f"RVW_REPORT_PROCESSES must be a positive integer (1: draw serially); got {env!r}")
        return n
    return min(usable_cores(), 4)


def _draw(figs: Sequence[Figure], indices: Sequence[int], formats: Sequence[str]) -> list[dict[str, bytes]]:
    return [{fmt: figure_bytes(figs[i], fmt) for fmt in formats} for i in indices]


def _child(figs, indices, formats, conn) -> None:  # pragma: no cover - runs in the forked process
    try:
        conn.send(("ok", _draw(figs, indices, formats)))
    except BaseException as exc:  # the parent draws these itself
        conn.send(("error", repr(exc)))
    finally:
        conn.close()


def render_figures(figs: Sequence[Figure], formats: Sequence[str] = ("png",),
                   processes: int | None = None) -> list[dict[str, bytes]]:
    """Each figure's bytes per format (``png``, ``svg``), in the order given, drawn by up to
    ``processes`` processes (default :func:`default_processes`)."""
    figs = list(figs)
    n = default_processes() if processes is None else max(int(processes), 1)
    n = min(n, max(len(figs) // MIN_FIGURES_PER_PROCESS, 1))
    if n <= 1 or not fork_is_safe():
        return _draw(figs, range(len(figs)), formats)
    ctx = multiprocessing.get_context("fork")
    # round robin: the report's figures come in kinds (shape views, surface maps, histories), so
    # every process gets a share of each and the shares cost about alike
    shares = [list(range(k, len(figs), n)) for k in range(n)]
    children = []
    for share in shares[1:]:
        recv, send = ctx.Pipe(duplex=False)
        p = ctx.Process(target=_child, args=(figs, share, formats, send), daemon=True)
        try:
            p.start()
        except OSError:  # no process to spare: draw this share here
            recv.close()
            send.close()
            children.append((share, None, None))
            continue
        send.close()
        children.append((share, p, recv))
    out: list[dict[str, bytes] | None] = [None] * len(figs)
    for i, b in zip(shares[0], _draw(figs, shares[0], formats)):
        out[i] = b
    for share, p, recv in children:
        result = None
        if recv is not None:
            try:
                if recv.poll(CHILD_TIMEOUT_S):
                    status, payload = recv.recv()
                    result = payload if status == "ok" else None
            except (EOFError, OSError):  # the child died before sending
                result = None
            finally:
                recv.close()
                if result is None and p.is_alive():
                    p.terminate()
                p.join()
        if result is None:
            result = _draw(figs, share, formats)
        for i, b in zip(share, result):
            out[i] = b
    return out  # type: ignore[return-value]

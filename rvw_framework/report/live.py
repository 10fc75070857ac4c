"""``RUN/live.html``: a page that follows a running optimisation (``rvw run --live``).

Rewritten after every generation (atomically: a reader never sees half a page) and reloaded by the
browser every few seconds through ``<meta http-equiv="refresh">``; once the run ends the page stops
refreshing and links the full report. Plain HTML with an inline SVG chart: no script, no network,
no matplotlib (a page per generation must cost milliseconds, not a second).
"""
from __future__ import annotations

import datetime as _dt
import html
import math
from typing import Any, Mapping, Sequence

from rvw_framework.optimisation.run_folder import LIVE_NAME  # noqa: F401 (the page's name, defined there)

_CSS = """
body{font-family:-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:0;color:#1b1b1b;background:#f4f5f7}
header{background:#1f4e79;color:#fff;padding:14px 28px}
header h1{margin:0 0 4px 0;font-size:20px} header p{margin:2px 0;font-size:13px;opacity:.9}
main{max-width:1040px;margin:0 auto;padding:8px 24px 32px}
section{background:#fff;border:1px solid #e0e0e0;border-radius:6px;margin:14px 0;padding:10px 18px}
h2{font-size:16px;color:#1f4e79;margin:6px 0}
.cards{display:flex;flex-wrap:wrap;gap:10px}
.card{background:#eef2f7;border-radius:6px;padding:8px 14px;min-width:120px}
.card .v{font-size:18px;font-weight:bold;color:#1f4e79} .card .k{font-size:11px;color:#555}
table{border-collapse:collapse;font-size:12px} th,td{border:1px solid #ddd;padding:3px 8px;text-align:right}
th{background:#eef2f7} td:first-child,th:first-child{text-align:left}
.ok{color:#2e7d32;font-weight:bold} .bad{color:#c62828;font-weight:bold}
"""


def _fmt(v: Any, spec: str = ".6g") -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    if isinstance(v, float):
        return format(v, spec)
    return html.escape(str(v))


def _chart(xs: Sequence[float], ys: Sequence[float | None], label: str, width: int = 640, height: int = 220,
           ylim: tuple[float, float] | None = None) -> str:
    """An inline SVG line of ``ys`` against ``xs`` (None: no point), with min/max axis labels;
    ``ylim`` fixes the vertical range (a share in %: 0..100)."""
    pts = [(x, y) for x, y in zip(xs, ys) if y is not None and math.isfinite(y)]
    if len(pts) < 1:
        return f"<p>{html.escape(label)}: nothing yet.</p>"
    x0, x1 = min(p[0] for p in pts), max(p[0] for p in pts)
    y0, y1 = min(p[1] for p in pts), max(p[1] for p in pts)
    x1 = x1 if x1 > x0 else x0 + 1.0
    pad = 0.05 * (y1 - y0) if y1 > y0 else max(abs(y0) * 0.05, 1.0)
    y0, y1 = (y0 - pad, y1 + pad) if ylim is None else ylim
    L, R, T, B = 70, 10, 10, 30  # margins (px)

    def sx(x: float) -> float:
        return L + (x - x0) / (x1 - x0) * (width - L - R)

    def sy(y: float) -> float:
        return T + (y1 - y) / (y1 - y0) * (height - T - B)

    line = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in pts)
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" role="img" '
            f'aria-label="{html.escape(label)}">'
            f'<rect x="{L}" y="{T}" width="{width - L - R}" height="{height - T - B}" fill="#fafbfc" stroke="#ccc"/>'
            f'<polyline points="{line}" fill="none" stroke="#1f4e79" stroke-width="2"/>'
            f'<text x="{L - 4}" y="{T + 10}" font-size="11" text-anchor="end">{_fmt(y1, ".5g")}</text>'
            f'<text x="{L - 4}" y="{height - B}" font-size="11" text-anchor="end">{_fmt(y0, ".5g")}</text>'
            f'<text x="{L}" y="{height - 8}" font-size="11">{_fmt(x0, ".0f")}</text>'
            f'<text x="{width - R}" y="{height - 8}" font-size="11" text-anchor="end">{_fmt(x1, ".0f")} evaluations</text>'
            f'<text x="{L + 6}" y="{T + 14}" font-size="12" fill="#1f4e79">{html.escape(label)}</text></svg>')


def live_page(study_name: str, history: Sequence[Any], record: Mapping[str, Any] | None, status: str,
              design_space: Any = None, refresh_s: int = 5, report_name: str | None = None,
              started: str | None = None) -> str:
    """The live page's HTML.

    history: the run's :class:`~rvw_framework.optimisation.driver.GenerationStats` so far; record:
    the archived record of the best feasible design so far, or of the least-violating one (None
    before any evaluation); status: ``running``, ``finished``, ``interrupted`` or ``failed`` (only a
    running page refreshes itself); design_space: for the bounds and units of the design table."""
    running = status == "running"
    last = history[-1] if history else None
    feasible = bool(record and record.get("feasible"))
    now = _dt.datetime.now().strftime("%H:%M:%S")
    head = [f'<meta charset="utf-8"><title>rvw live: {html.escape(study_name)} ({html.escape(status)})</title>',
            f"<style>{_CSS}</style>"]
    if running:
        head.insert(1, f'<meta http-equiv="refresh" content="{int(refresh_s)}">')
    parts = ["<!DOCTYPE html><html><head>", *head, "</head><body>",
             f"<header><h1>{html.escape(study_name)}: {html.escape(status)}</h1>"
             f"<p>updated {now}{'' if not started else ' · started ' + html.escape(started)}"
             f"{' · reloads every ' + str(int(refresh_s)) + ' s' if running else ''}</p></header><main>"]
    if report_name and not running:
        parts.append(f'<section><p>The run has ended: <a href="{html.escape(report_name)}">the full report</a>.</p></section>')
    cards = [("generation", None if last is None else last.generation),
             ("evaluations", None if last is None else last.n_evals),
             ("best feasible mass (kg)", None if last is None else last.best_feasible_mass_kg),
             ("feasible in generation", None if last is None else f"{last.feasible_fraction:.0%}"),
             ("evaluations / s", None if last is None else last.evals_per_s),
             ("elapsed (s)", None if last is None else last.wall_time_s),
             ("progress", None if last is None else f"{last.progress:.0%}")]
    parts.append('<section><div class="cards">' + "".join(
        f'<div class="card"><div class="v" id="{html.escape(k.split(" ")[0])}">{_fmt(v, ".5g")}</div>'
        f'<div class="k">{html.escape(k)}</div></div>' for k, v in cards) + "</div></section>")
    if history:
        xs = [float(s.n_evals) for s in history]
        parts.append("<section><h2>Convergence</h2>"
                     + _chart(xs, [s.best_feasible_mass_kg for s in history], "best feasible mass (kg)")
                     + _chart(xs, [s.feasible_fraction * 100.0 for s in history], "feasible share of the generation (%)",
                            ylim=(0.0, 100.0))
                     + "</section>")
    if record:
        title = "Best feasible design so far" if feasible else "Least-violating design so far (nothing feasible yet)"
        rows = []
        for name, value in (record.get("design") or {}).items():
            var = None
            if design_space is not None and name in getattr(design_space, "names", ()):
                var = design_space[name]
            rows.append(f"<tr><td>{html.escape(name)}</td><td>{_fmt(value)}</td>"
                        f"<td>{'' if var is None else html.escape(str(var.unit))}</td>"
                        f"<td>{'' if var is None else _fmt(float(var.lower))}</td>"
                        f"<td>{'' if var is None else _fmt(float(var.upper))}</td></tr>")
        parts.append(f"<section><h2>{title}</h2><p>mass {_fmt(record.get('mass_kg'), '.2f')} kg</p>"
                     "<table><tr><th>variable</th><th>value</th><th>unit</th><th>lower</th><th>upper</th></tr>"
                     + "".join(rows) + "</table>")
        cons = record.get("constraints") or {}
        if cons:
            crow = []
            for name, c in cons.items():
                m = c.get("margin")
                ok = m is not None and m >= 0
                crow.append(f"<tr><td>{html.escape(name)}</td><td>{_fmt(c.get('value'))}</td><td>{_fmt(c.get('limit'))}</td>"
                            f"<td>{html.escape(str(c.get('unit', '')))}</td>"
                            f"<td>{'-' if m is None else format(100.0 * m, '+.1f') + ' %'}</td>"
                            f"<td class=\"{'ok' if ok else 'bad'}\">{'yes' if ok else 'no'}</td></tr>")
            parts.append("<h2>Constraints of that design</h2><table><tr><th>constraint</th><th>value</th><th>limit</th>"
                         "<th>unit</th><th>margin</th><th>met</th></tr>" + "".join(crow) + "</table>")
        parts.append("</section>")
    if history:
        rows = "".join(f"<tr><td>{s.generation}</td><td>{s.n_evals}</td><td>{_fmt(s.best_feasible_mass_kg, '.2f')}</td>"
                       f"<td>{s.feasible_fraction:.0%}</td><td>{s.wall_time_s:.1f}</td></tr>" for s in list(history)[-15:][::-1])
        parts.append("<section><h2>Last generations</h2><table><tr><th>generation</th><th>evaluations</th>"
                     "<th>best feasible mass (kg)</th><th>feasible</th><th>elapsed (s)</th></tr>" + rows + "</table></section>")
    parts.append("</main></body></html>")
    return "".join(parts)

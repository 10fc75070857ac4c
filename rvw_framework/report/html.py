"""A small builder for self-contained HTML reports: sections, embedded figures, tables, notes.

Images are embedded as base64 PNG (``data:`` URIs), styles are inline, and nothing refers to the
network, so the one file opens anywhere. Each figure can also be written next to the report as
PNG and SVG files.
"""
from __future__ import annotations

import datetime as _dt
import html
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from matplotlib.figure import Figure

from rvw_framework.report.render_pool import render_figures
from rvw_framework.report.style import data_uri

_CSS = """
body{font-family:-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:0;color:#1b1b1b;background:#f4f5f7}
header{background:#1f4e79;color:#fff;padding:18px 32px}
header h1{margin:0 0 4px 0;font-size:22px}
header p{margin:2px 0;opacity:.9;font-size:13px}
nav{background:#fff;border-bottom:1px solid #ddd;padding:8px 32px;font-size:13px}
nav a{margin-right:14px;color:#1f4e79;text-decoration:none}
main{max-width:1040px;margin:0 auto;padding:8px 24px 40px}
section{background:#fff;border:1px solid #e0e0e0;border-radius:6px;margin:18px 0;padding:12px 20px}
h2{font-size:18px;color:#1f4e79;border-bottom:2px solid #e8eef5;padding-bottom:4px}
figure{margin:14px 0;text-align:center}
figure img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{font-size:12px;color:#555;margin-top:4px}
.table-wrap{overflow-x:auto;max-width:100%;margin:10px 0}
table{border-collapse:collapse;font-size:12px;margin:0}
th,td{border:1px solid #ddd;padding:3px 8px;text-align:right}
th{background:#eef2f7}
td:first-child,th:first-child{text-align:left}
.cards{display:flex;flex-wrap:wrap;gap:10px;margin:8px 0}
.card{background:#eef2f7;border-radius:6px;padding:8px 14px;min-width:130px}
.card .v{font-size:18px;font-weight:bold;color:#1f4e79}
.card .k{font-size:11px;color:#555}
.ok{color:#2e7d32;font-weight:bold}.bad{color:#c62828;font-weight:bold}
.note{background:#fff8e1;border-left:4px solid #f0b400;padding:6px 10px;font-size:12px;margin:8px 0}
p.intro{font-size:13px;color:#333}
footer{font-size:11px;color:#777;text-align:center;padding:10px}
"""


@dataclass
class Section:
    id: str
    title: str
    parts: list[Any] = field(default_factory=list)  # HTML strings and figure slots


class _FigureSlot:
    """A figure's place in a section: its HTML once the figure is drawn (see :meth:`HtmlReport.render`)."""

    def __init__(self, fig: Figure, name: str, caption: str):
        self.fig, self.name, self.caption = fig, name, caption
        self.html = ""

    def __str__(self) -> str:
        return self.html


class HtmlReport:
    """Collects sections and renders one self-contained HTML page.

    ``figures_dir``: when given, every figure is also saved there as ``<name>.png`` and (``svg``)
    ``<name>.svg``. ``dpi`` sets the embedded PNG resolution (file size grows with its square).
    """

    def __init__(self, title: str, subtitle: Sequence[str] = (), figures_dir: Path | None = None, dpi: int = 100,
                 svg: bool = True):
        self.title = title
        self.subtitle = list(subtitle)
        self.figures_dir = None if figures_dir is None else Path(figures_dir)
        self.dpi = dpi
        self.svg = svg
        self.sections: list[Section] = []
        self.figure_files: list[Path] = []
        self.n_images = 0
        self._pending: list[_FigureSlot] = []

    # -- building ------------------------------------------------------------------------------
    def section(self, id: str, title: str, intro: str = "") -> Section:
        s = Section(id, title)
        if intro:
            s.parts.append(f'<p class="intro">{html.escape(intro)}</p>')
        self.sections.append(s)
        return s

    @property
    def current(self) -> Section:
        if not self.sections:
            self.section("main", self.title)
        return self.sections[-1]

    def figure(self, fig: Figure, name: str, caption: str = "") -> None:
        """Embed ``fig`` (PNG) in the current section; also write PNG/SVG files if configured.

        The figure is drawn when the page is rendered, all figures at once on the machine's cores
        (:mod:`rvw_framework.report.render_pool`), so ``fig`` must not be changed after this call."""
        fig.set_dpi(self.dpi)
        slot = _FigureSlot(fig, name, caption)
        self.current.parts.append(slot)
        self._pending.append(slot)
        self.n_images += 1

    def _draw_pending(self) -> None:
        """Draw every figure not drawn yet, write its files and fill in its HTML."""
        if not self._pending:
            return
        files = self.figures_dir is not None
        formats = ("png", "svg") if files and self.svg else ("png",)
        drawn = render_figures([s.fig for s in self._pending], formats)
        if files:
            self.figures_dir.mkdir(parents=True, exist_ok=True)
        for slot, data in zip(self._pending, drawn):
            if files:
                for fmt in formats:
                    p = self.figures_dir / f"{slot.name}.{fmt}"
                    p.write_bytes(data[fmt])
                    self.figure_files.append(p)
            alt = html.escape(slot.caption or slot.name)
            cap = f"<figcaption>{html.escape(slot.caption)}</figcaption>" if slot.caption else ""
            slot.html = (f'<figure id="fig-{html.escape(slot.name)}"><img alt="{alt}" '
                         f'src="{data_uri(data["png"])}">{cap}</figure>')
            slot.fig.clear()
            slot.fig = None
        self._pending = []

    def table(self, headers: Sequence[str], rows: Sequence[Sequence[Any]], caption: str = "") -> None:
        """A table; cells are escaped, floats formatted to 5 significant digits."""
        head = "".join(f"<th>{html.escape(str(h))}</th>" for h in headers)
        body = "".join("<tr>" + "".join(f"<td>{_cell(c)}</td>" for c in row) + "</tr>" for row in rows)
        cap = f"<caption>{html.escape(caption)}</caption>" if caption else ""
        # wrapped so a wide table scrolls inside its section's card instead of spilling out of it
        self.current.parts.append(f'<div class="table-wrap"><table>{cap}<thead><tr>{head}</tr></thead>'
                                  f"<tbody>{body}</tbody></table></div>")

    def cards(self, items: Sequence[tuple[str, Any]]) -> None:
        """A row of key figures (label, value)."""
        inner = "".join(f'<div class="card"><div class="v">{_cell(v)}</div><div class="k">{html.escape(k)}</div></div>'
                        for k, v in items)
        self.current.parts.append(f'<div class="cards">{inner}</div>')

    def note(self, text: str) -> None:
        self.current.parts.append(f'<div class="note">{html.escape(text)}</div>')

    def paragraph(self, text: str) -> None:
        self.current.parts.append(f"<p>{html.escape(text)}</p>")

    # -- output --------------------------------------------------------------------------------
    def render(self) -> str:
        self._draw_pending()
        nav = "".join(f'<a href="#{html.escape(s.id)}">{html.escape(s.title)}</a>' for s in self.sections)
        body = "".join(
            f'<section id="{html.escape(s.id)}"><h2>{html.escape(s.title)}</h2>{"".join(map(str, s.parts))}</section>'
            for s in self.sections
        )
        sub = "".join(f"<p>{html.escape(x)}</p>" for x in self.subtitle)
        when = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        return (
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{html.escape(self.title)}</title>"
            f"<style>{_CSS}</style></head><body><header><h1>{html.escape(self.title)}</h1>{sub}</header>"
            f"<nav>{nav}</nav><main>{body}</main><footer>written by rvw on {when}</footer></body></html>\n"
        )

    def write(self, path: Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.render(), encoding="utf-8")
        return path


def _cell(c: Any) -> str:
    if isinstance(c, Markup):
        return str(c)
    if isinstance(c, bool):
        return '<span class="ok">yes</span>' if c else '<span class="bad">no</span>'
    if isinstance(c, float):
        if c != c:
            return "-"
        return f"{c:.5g}"
    if c is None:
        return "-"
    return html.escape(str(c))


class Markup(str):
    """A string inserted into a table cell without escaping (built by this package only)."""

"""Terminal tables shared by ``rvw evaluate`` and ``rvw run``: the design with units and bounds, every
constraint with value, limit, unit and margin (per-panel ones with their peak and the panels over the
limit), the verdict in plain words, and two designs side by side."""
from __future__ import annotations

from typing import Any, Mapping, Sequence

from rich.console import Console
from rich.table import Table

from rvw_framework.design_space import DesignSpace
from rvw_framework.evaluation.diagnosis import ACTIVE_BOUND_FRACTION, DesignDiagnosis, percent_against


def _g(v: Any, digits: int = 6) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        if abs(v) < 1e-12:
            v = 0.0  # a touchdown altitude of -5e-18 m is zero
        return f"{v:.{digits}g}"
    return str(v)


def _bound_note(value: float, lower: float, upper: float) -> str:
    tol = ACTIVE_BOUND_FRACTION * (upper - lower)
    if value <= lower + tol:
        return "[yellow]at lower[/yellow]"
    if value >= upper - tol:
        return "[yellow]at upper[/yellow]"
    if value < lower or value > upper:
        return "[red]outside[/red]"
    return ""


def design_table(design: Mapping[str, float], space: DesignSpace, title: str = "design") -> Table:
    """The design variable by variable: value, unit, bounds, and whether it sits on a bound."""
    t = Table(title=title, title_justify="left")
    for col, just in (("variable", "left"), ("value", "right"), ("unit", "left"), ("lower", "right"),
                      ("upper", "right"), ("", "left"), ("description", "left")):
        t.add_column(col, justify=just)
    for v in space.variables:
        x = float(design.get(v.name, v.default))
        note = "fixed" if v.name in space.fixed else _bound_note(x, v.lower, v.upper)
        t.add_row(v.name, _g(x), v.unit, _g(v.lower), _g(v.upper), note, v.description)
    return t


def constraint_table(diagnosis: DesignDiagnosis, title: str = "constraints") -> Table:
    """Every constraint: value, limit and margin (1 - value/limit; for per-panel constraints that of
    the peak); per-panel ones with the peak and the panels over the limit."""
    t = Table(title=title, title_justify="left")
    t.add_column("constraint", justify="left", no_wrap=True)
    for col in ("value", "limit", "margin", "peak", "over"):
        t.add_column(col, justify="right")
    t.add_column("ok", justify="left")
    for c in diagnosis.constraints:
        unit = "" if c.unit == "-" else f" {c.unit}"
        value = _g(c.value, 5) + unit + (" (sum of excesses)" if c.aggregate == "sum" else "")
        over = "-" if c.count_over is None else f"{c.count_over}/{c.count}"
        peak = "-" if c.peak is None else _g(c.peak, 5) + unit
        # per-panel: the margin of the peak (how far the hottest panel is from the limit), which a
        # summed excess (0 whenever met) cannot show
        margin = c.margin if c.peak is None else -c.excess_fraction
        t.add_row(c.name, value, _g(c.limit, 5) + unit, f"{100 * margin:+.1f} %", peak, over,
                  "[green]yes[/green]" if c.satisfied else "[red]no[/red]")
    return t


def print_diagnosis(console: Console, diagnosis: DesignDiagnosis) -> None:
    """The constraint table, the verdict and the active bounds."""
    if diagnosis.constraints:
        console.print(constraint_table(diagnosis))
    colour = "green" if diagnosis.feasible else "red"
    console.print(f"[{colour}]{diagnosis.verdict()}[/{colour}]", highlight=False)
    if diagnosis.active_bounds:
        console.print("design bounds active: " + ", ".join(b.describe() for b in diagnosis.active_bounds),
                      highlight=False)


def comparison_table(space: DesignSpace, designs: Sequence[Mapping[str, float]], labels: Sequence[str],
                     diagnoses: Sequence[DesignDiagnosis] = (), masses: Sequence[float | None] = ()) -> Table:
    """Designs side by side, variable by variable, then mass and every constraint of each."""
    t = Table(title=" vs ".join(labels), title_justify="left")
    t.add_column("", justify="left")
    t.add_column("unit", justify="left")
    for label in labels:
        t.add_column(label, justify="right")
    for v in space.variables:
        t.add_row(v.name, v.unit, *[_g(float(d.get(v.name, v.default))) for d in designs])
    if masses:
        t.add_row("[bold]mass[/bold]", "kg", *[_g(m) for m in masses])
    names = [c.name for c in diagnoses[0].constraints] if diagnoses else []
    for name in names:
        cells, unit = [], ""
        for dg in diagnoses:
            c = next((x for x in dg.constraints if x.name == name), None)
            if c is None:
                cells.append("-")
                continue
            unit = c.unit
            shown = c.peak if c.peak is not None else c.value
            mark = "" if c.satisfied else " [red]x[/red]"
            cells.append(_g(shown) + mark)
        t.add_row(f"[bold]{name}[/bold]" + (" (peak)" if any(
            x.peak is not None for dg in diagnoses for x in dg.constraints if x.name == name) else ""), unit, *cells)
    return t


def reference_mass_lines(mass_kg: float, reference_masses_kg: Sequence[float], labels: Sequence[str],
                         feasible: Sequence[bool]) -> list[str]:
    """One line per reference design: this run's mass (kg) against it, in per cent, and whether the
    reference meets this study's constraints (a heavier result than a feasible reference says the
    search fell short of it; an infeasible reference is no target)."""
    lines = []
    for m_ref, label, ok in zip(reference_masses_kg, labels, feasible):
        diff = percent_against(mass_kg, m_ref)
        state = "feasible" if ok else "[red]infeasible[/red]"
        lines.append(f"mass {mass_kg:,.1f} kg: {diff:+.1f} % against {label} ({m_ref:,.1f} kg, {state} here)")
    return lines

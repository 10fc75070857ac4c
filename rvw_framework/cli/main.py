"""The ``rvw`` command line (typer). Every command has ``--help``; listings take ``--json``."""
from __future__ import annotations

import importlib
import json
import sys
from pathlib import Path
from typing import Any, Optional

import typer
from rich.console import Console
from rich.table import Table

from rvw_framework.errors import RvwError, StudyError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="rvw: conceptual design and optimisation of winged re-entry vehicles.",
)
console = Console()
err_console = Console(stderr=True)


def _version(value: bool) -> None:
    if value:
        from rvw_framework.version import __version__

        typer.echo(f"rvw {__version__}")
        raise typer.Exit(0)


@app.callback()
def _main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="print the version and exit")) -> None:
    """rvw: conceptual design and optimisation of winged re-entry vehicles."""


def _fail(msg: str, code: int = 1) -> None:
    err_console.print(f"[red]error:[/red] {msg}", highlight=False)
    raise typer.Exit(code)


#: --set help shared by the commands that take it.
SET_HELP = ("section.key=value: override a study key (optimiser.generations=10, heating.time_step_s=5; the value "
            "is YAML), repeatable")


def _load(study_path: Path, overrides: list[str] | tuple[str, ...] = ()):
    from rvw_framework.evaluation.study import load_study

    try:
        return load_study(study_path, overrides=tuple(overrides))
    except StudyError as exc:
        _print_study_error(exc)
        raise typer.Exit(2)


def _print_study_error(exc: StudyError) -> None:
    err_console.print(f"[red]{exc.source}: {len(exc.problems)} problem(s)[/red]", highlight=False)
    for path, msg in exc.problems:
        err_console.print(f"  [bold]{path}[/bold]: {msg}", highlight=False)


def study_overrides(items: list[str] | None, allow_design: bool) -> tuple[list[str], list[str]]:
    """(study-key items, design items) of the --set values (bad items are reported when the study loads)."""
    from rvw_framework.evaluation.overrides import split_overrides
    from rvw_framework.evaluation.study import StudySpec

    return split_overrides(items, allow_design, list(StudySpec.model_fields))


def parse_assignments(items: list[str] | None) -> dict[str, float]:
    """``["l1=2.5", "alpha_deg=40"]`` -> ``{"l1": 2.5, "alpha_deg": 40.0}``."""
    out = {}
    for item in items or []:
        if "=" not in item:
            raise typer.BadParameter(f"--set takes name=value; got {item!r}")
        k, v = item.split("=", 1)
        try:
            out[k.strip()] = float(v)
        except ValueError:
            raise typer.BadParameter(f"--set {k}: value {v!r} is not a number") from None
    return out


def design_from_options(study, design_file: Path | None, assignments: list[str] | None) -> dict[str, float]:
    design: dict[str, float] = {}
    if design_file is not None:
        try:
            design.update(study.load_design(design_file))
        except StudyError as exc:
            _print_study_error(exc)
            raise typer.Exit(2)
        except OSError as exc:
            _fail(f"cannot read design file {design_file}: {exc}")
    design.update(parse_assignments(assignments))
    unknown = [k for k in design if k not in study.design_space.names]
    if unknown:
        from rvw_framework.suggest import did_you_mean

        names = study.design_space.names
        _fail("unknown design variable(s) " + ", ".join(f"{k!r}{did_you_mean(k, names)}" for k in unknown)
              + f"; available: {', '.join(names)}", 2)
    return design


@app.command("plugins")
def plugins_cmd(
    kind: Optional[str] = typer.Option(None, "--kind", help="only this kind (shape, aero, heating, ...)"),
    as_json: bool = typer.Option(False, "--json", help="machine-readable output"),
) -> None:
    """List every registered component: kind, name, description, distribution, version, options."""
    from rvw_framework.plugin.registry import component_info, get_registry

    reg = get_registry()
    try:
        comps = reg.list(kind)
    except RvwError as exc:
        _fail(str(exc), 2)
    infos = [component_info(c) for c in comps]
    if as_json:
        typer.echo(json.dumps(infos, indent=2))
        return
    table = Table(title="rvw components")
    for col in ("kind", "name", "description", "distribution", "options"):
        table.add_column(col, overflow="fold")
    for i in infos:
        dist = f"{i['distribution']} {i['version']}".strip()
        opts = ", ".join(f"{k}={v}" for k, v in i["options"].items())
        table.add_row(i["kind"], i["name"], i["description"], dist, opts)
    console.print(table)
    for p in reg.problems:
        err_console.print(f"[yellow]warning:[/yellow] {p}", highlight=False)


@app.command("validate")
def validate_cmd(study: Path = typer.Argument(..., help="study YAML file"),
                 set_: Optional[list[str]] = typer.Option(None, "--set", help=SET_HELP)) -> None:
    """Validate a study file; print every problem (with its YAML path) and exit non-zero if any."""
    s = _load(study, study_overrides(set_, allow_design=False)[0])
    free = len(s.design_space.free)
    console.print(
        f"[green]ok[/green]: {study} — study {s.name!r}, {len(s.design_space.variables)} design variables "
        f"({free} free), {len(s.constraints)} constraints",
        highlight=False,
    )


@app.command("evaluate")
def evaluate_cmd(
    study: Path = typer.Argument(..., help="study YAML file"),
    design: Optional[Path] = typer.Option(None, "--design", help="design file (JSON or YAML: name -> value)"),
    set_: Optional[list[str]] = typer.Option(None, "--set", help="name=value: a design variable (overrides --design), "
                                             "or section.key=value: a study key (the value is YAML); repeatable"),
    as_json: bool = typer.Option(False, "--json", help="machine-readable output"),
    report: Optional[Path] = typer.Option(None, "--report", help="also write an HTML report of this design"),
    compare: Optional[Path] = typer.Option(None, "--compare", help="a second design (design file, or a run folder: "
                                           "its best design) evaluated and shown beside this one"),
    allow_out_of_bounds: bool = typer.Option(
        False, "--allow-out-of-bounds",
        help="evaluate values outside the study's bounds (a plugin may still refuse its own limits)"),
) -> None:
    """Evaluate one design (defaults for missing variables) and print a per-stage summary, the
    constraints with their margins and a feasibility verdict.

    A value outside its variable's bounds is an error (exit 2) unless --allow-out-of-bounds."""
    from rvw_framework.errors import InvalidDesign
    from rvw_framework.evaluation.compiled import watch_compilation
    from rvw_framework.evaluation.diagnosis import diagnose

    study_set, design_set = study_overrides(set_, allow_design=True)
    s = _load(study, study_set)
    d = design_from_options(s, design, design_set)
    try:
        warm_up_kernels(s)  # a first evaluation compiles here, in two processes, as `rvw run` does
        with watch_compilation(_announce_compiling) as watch:
            ev = s.evaluate(d, check_bounds=not allow_out_of_bounds)
        if watch.compiled:  # again, so the stage times are the evaluation's and not numba's
            _report_compiled(watch)
            ev = s.evaluate(d, check_bounds=not allow_out_of_bounds)
        other = None
        if compare is not None:
            other_design = _design_or_run_best(s, compare)
            other_ev = s.evaluate(other_design, check_bounds=not allow_out_of_bounds)
            other = (compare, other_ev, diagnose(other_ev, s.constraints, s.design_space))
    except InvalidDesign as exc:
        _fail(str(exc), 2)
    diagnosis = diagnose(ev, s.constraints, s.design_space)
    if report is not None:
        try:
            mod = importlib.import_module("rvw_framework.report.design_report")
            written = mod.write_design_report(s, ev, report)
            report = Path(written) if isinstance(written, (str, Path)) else report
        except ModuleNotFoundError:
            _fail("the report module is not available in this installation")
    if as_json:
        out = {**ev.summary(), "diagnosis": diagnosis.as_dict()}
        if report is not None:
            out["report"] = str(report)
        if other is not None:
            out["compare"] = {"source": str(other[0]), **other[1].summary(), "diagnosis": other[2].as_dict()}
        typer.echo(json.dumps(out, indent=2))
    else:
        print_evaluation(ev, s, diagnosis)
        if other is not None:
            from rvw_framework.cli.tables import comparison_table

            console.print(comparison_table(s.design_space, [ev.design, other[1].design],
                                           [design.name if design else "this design", other[0].name],
                                           [diagnosis, other[2]], [ev.mass_kg, other[1].mass_kg]))
        if report is not None:
            console.print(f"report: {report}", highlight=False)
    raise typer.Exit(0 if ev.ok else 3)


def _announce_compiling() -> None:
    from rvw_framework.evaluation.compiled import COMPILING_MESSAGE

    err_console.print(f"[yellow]note:[/yellow] {COMPILING_MESSAGE}", highlight=False)


def _report_compiled(watch) -> None:
    """One line: how long compiling took (it is left out of every time printed afterwards)."""
    where = f", in {watch.processes} processes" if watch.processes > 1 else ""
    err_console.print(f"compiled kernels built in {watch.seconds:.1f} s ({watch.functions} entry points{where}); they are "
                      "cached, and the times below leave compiling out", highlight=False)


def warm_up_kernels(study) -> None:
    """Compile (or load) the study's kernels before anything is timed, announcing a compilation."""
    from rvw_framework.evaluation.compiled import warm_up

    try:
        watch = warm_up(study, _announce_compiling)
    except Exception:  # a design that cannot be evaluated is the run's business, reported there
        return
    if watch.compiled:
        _report_compiled(watch)


def _design_or_run_best(study, path: Path) -> dict[str, float]:
    """The design in a design file, or the best design of a run folder (its best.json)."""
    if path.is_dir():
        from rvw_framework.optimisation.run_folder import BEST_NAME

        best = path / BEST_NAME
        if not best.exists():
            _fail(f"--compare {path}: a folder must be a run folder with best.json")
        path = best
    try:
        return study.load_design(path)
    except StudyError as exc:
        _print_study_error(exc)
        raise typer.Exit(2)


def print_evaluation(ev, study=None, diagnosis=None) -> None:
    """Readable summary of one Evaluation (design with units and bounds, mass, geometry, aero, flight,
    thermal, constraints with margins and the verdict, stage times)."""
    from rvw_framework.model import HEATING_REGIONS

    s = ev.summary()
    colour = "green" if ev.ok else "red"
    console.print(f"[bold]status[/bold]: [{colour}]{ev.status}[/{colour}]   feasible: {ev.feasible}", highlight=False)

    def kv_table(title: str, d: dict[str, Any]) -> None:
        t = Table(title=title, show_header=False, title_justify="left")
        t.add_column("", style="bold")
        t.add_column("", justify="right")
        for k, v in d.items():
            if isinstance(v, dict):
                v = ", ".join(f"{a}={_fmt(b)}" for a, b in v.items())
            t.add_row(k, _fmt(v))
        console.print(t)

    if study is not None:
        from rvw_framework.cli.tables import design_table

        console.print(design_table(ev.design, study.design_space))
    else:
        kv_table("design", s["design"])
    if "mass_breakdown_kg" in s:
        kv_table("mass breakdown (kg)", s["mass_breakdown_kg"])
    if "geometry" in s:
        kv_table("geometry", s["geometry"])
    if "aero" in s:
        kv_table("aerodynamics", s["aero"])
    if "flight" in s:
        kv_table("flight", s["flight"])
    if ev.thermal is not None:
        th = dict(s["thermal"])
        tw, ti = ev.thermal.max_wall_temperature_K, ev.thermal.max_inner_temperature_K
        hottest = tw.argsort()[::-1][:5]
        th["hottest wall panels (K)"] = ", ".join(f"#{i}: {tw[i]:.0f}" for i in hottest)
        hot_in = ti.argsort()[::-1][:5]
        th["hottest inner panels (K)"] = ", ".join(f"#{i}: {ti[i]:.0f}" for i in hot_in)
        if ev.heating is not None:
            counts = {HEATING_REGIONS[r]: int((ev.heating.region == r).sum()) for r in range(len(HEATING_REGIONS))}
            th["panels per region"] = ", ".join(f"{k}={v}" for k, v in counts.items())
        if ev.thickness_m is not None:
            th["TPS thickness (m)"] = f"{ev.thickness_m.min():.4f} .. {ev.thickness_m.max():.4f}"
        kv_table("thermal", th)
    if diagnosis is not None:
        pass  # printed last, with the verdict
    elif s["constraints"]:
        t = Table(title="constraints", title_justify="left")
        for col in ("name", "value", "limit", "unit", "margin", "ok"):
            t.add_column(col, justify="right" if col not in ("name", "unit") else "left")
        for name, c in s["constraints"].items():
            ok = c["margin"] is not None and c["margin"] >= 0
            t.add_row(name, _fmt(c["value"]), _fmt(c["limit"]), c["unit"], _fmt(c["margin"]),
                      "[green]yes[/green]" if ok else "[red]no[/red]")
        console.print(t)
    times = {k: f"{v * 1e3:.2f} ms" for k, v in s["stage_times_s"].items()}
    times["total"] = f"{sum(s['stage_times_s'].values()) * 1e3:.2f} ms"
    kv_table("stage times", times)
    if s["skipped"]:
        console.print(f"skipped stages (not in the study): {', '.join(s['skipped'])}", highlight=False)
    if diagnosis is not None:
        from rvw_framework.cli.tables import print_diagnosis

        print_diagnosis(console, diagnosis)


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if v is None:
        return "-"
    return str(v)


# Commands that live in their own modules register themselves here (shape export, runs, reports).
for _name in ("shape", "optimise", "report", "schema", "sweep", "montecarlo"):
    importlib.import_module(f"rvw_framework.cli.{_name}").register(app)


def main() -> None:  # pragma: no cover
    app()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())

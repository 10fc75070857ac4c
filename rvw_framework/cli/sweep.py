"""``rvw sweep``: a trade study over a grid or a Latin hypercube of design variables."""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.console import Console

console = Console()
err_console = Console(stderr=True)


def register(app: typer.Typer) -> None:
    @app.command("sweep")
    def sweep_cmd(
        study: Path = typer.Argument(..., help="study YAML file"),
        vary: list[str] = typer.Option(..., "--vary", help="name=lower:upper:count, name=a,b,c, or (with --lhs) "
                                       "name=lower:upper; YAML units (m, deg); repeatable"),
        lhs: Optional[int] = typer.Option(None, "--lhs", help="a Latin hypercube of N designs instead of the grid"),
        design: Optional[Path] = typer.Option(None, "--design", help="design file for the variables not swept "
                                              "(default: the study's defaults)"),
        out: Optional[Path] = typer.Option(None, "--out", help="run folder (default: the study's output + '-sweep')"),
        workers: Optional[int] = typer.Option(None, "--workers", help="1 in-process, N a process pool, 0 all cores"),
        resume: bool = typer.Option(False, "--resume", help="continue a killed sweep"),
        no_report: bool = typer.Option(False, "--no-report", help="do not write RUN/sweep.html"),
        set_: Optional[list[str]] = typer.Option(None, "--set", help="section.key=value: override a study key "
                                                 "(heating.time_step_s=5; the value is YAML), repeatable"),
    ) -> None:
        """Evaluate a grid (or Latin hypercube) of designs; write RUN/sweep.csv, RUN/archive.sqlite and
        RUN/sweep.html (mass and every constraint against the swept variables)."""
        from rvw_framework.cli.main import _load, study_overrides, warm_up_kernels
        from rvw_framework.errors import RvwError, StudyError
        from rvw_framework.optimisation.sweep import n_points, parse_vary, run_sweep, sweep_limits, write_sweep_report

        s = _load(study, study_overrides(set_, allow_design=False)[0])
        try:
            varies = [parse_vary(v, s.design_space) for v in vary]
            if lhs is not None and lhs < 1:
                raise RvwError(f"--lhs {lhs}: the number of designs must be >= 1")
            base = s.load_design(design) if design is not None else None
            n = n_points(varies, lhs)
            console.print(f"sweep: {n} designs over {', '.join(v.name for v in varies)}", highlight=False)
            warm_up_kernels(s)  # a first sweep compiles here, said so, and outside the sweep's time
            res, table = run_sweep(s, varies, lhs=lhs, base=base, out_dir=out, workers=workers, resume=resume)
        except StudyError as exc:
            from rvw_framework.cli.main import _print_study_error

            _print_study_error(exc)
            raise typer.Exit(2)
        except RvwError as exc:
            err_console.print(f"[red]error:[/red] {exc}", highlight=False)
            raise typer.Exit(2)
        names = [v.name for v in varies]
        n_ok = int((table["status"] == "ok").sum()) if len(table) else 0
        console.print(f"{len(table)} designs ({n_ok} evaluated, {int(table['feasible'].sum()) if len(table) else 0} "
                      f"feasible) in {res.wall_time_s:.1f} s -> {res.out_dir}/sweep.csv", highlight=False)
        if not no_report:
            path = write_sweep_report(res.out_dir, table, names, sweep_limits(s), title=s.name)
            console.print(f"report: {path}", highlight=False)

"""``rvw montecarlo``: one design on N dispersed samples; probabilities, quantiles, sensitivities."""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.console import Console

console = Console()
err_console = Console(stderr=True)


def register(app: typer.Typer) -> None:
    @app.command("montecarlo")
    def montecarlo_cmd(
        study: Path = typer.Argument(..., help="study YAML file (with a 'dispersions' section, or give --dispersions)"),
        design: Optional[Path] = typer.Option(None, "--design", help="design file (default: the study's defaults)"),
        samples: int = typer.Option(1000, "--samples", help="number of dispersed samples N"),
        method: Optional[str] = typer.Option(None, "--method", help="mc, lhs or sobol (default: dispersions.method, else mc)"),
        dispersions: Optional[Path] = typer.Option(None, "--dispersions", help="YAML file of the dispersions section "
                                                   "(replaces the study's)"),
        out: Optional[Path] = typer.Option(None, "--out", help="run folder (default: the study's output + '-montecarlo')"),
        workers: Optional[int] = typer.Option(None, "--workers", help="1 in-process, N a process pool, 0 all cores"),
        dask: Optional[str] = typer.Option(None, "--dask", help="Dask scheduler address (tcp://host:8786), or 'local'"),
        plugin: Optional[list[str]] = typer.Option(None, "--plugin", help="extra plugin module or .py file for workers "
                                                   "(repeatable)"),
        resume: bool = typer.Option(False, "--resume", help="continue a stopped run (after kill -9 too)"),
        no_report: bool = typer.Option(False, "--no-report", help="do not write RUN/montecarlo.html"),
    ) -> None:
        """Evaluate one design on N samples of the study's dispersions; write RUN/archive.sqlite (every
        sample), RUN/montecarlo.csv, RUN/montecarlo_summary.csv (per constraint: quantiles, P(violation),
        95 % intervals; P(meet all)), RUN/montecarlo_convergence.csv, RUN/montecarlo_sensitivity.csv,
        RUN/montecarlo.json and RUN/montecarlo.html."""
        from rvw_framework.cli.main import _load, _print_study_error
        from rvw_framework.errors import RvwError, StudyError
        from rvw_framework.uncertainty.montecarlo import (
            check_request, load_dispersions_file, run_montecarlo, with_dispersions,
        )
        from rvw_framework.uncertainty.report import analyse, write_report, write_tables

        s = _load(study)
        try:
            if dispersions is not None:
                s = with_dispersions(s, load_dispersions_file(dispersions), str(dispersions))
            base = s.load_design(design) if design is not None else None
            chosen = check_request(s, samples, method)  # a bad option is reported before the run is announced
            console.print(f"montecarlo: {samples} samples ({chosen}) of {s.name}", highlight=False)
            step = max(1, samples // 10)

            def progress(done: int, total: int) -> None:  # a line every tenth of the run
                if done % step == 0 or done == total:
                    console.print(f"  {done}/{total} samples", highlight=False)

            res = run_montecarlo(s, base, samples, method=method, out_dir=out, workers=workers,
                                 dask=True if dask == "local" else dask, resume=resume, extra_plugins=plugin or (),
                                 on_evaluation=progress)
            analysis = analyse(res, res.constraints)
            write_tables(res.out_dir, analysis, res)
        except StudyError as exc:
            _print_study_error(exc)
            raise typer.Exit(2)
        except (RvwError, OSError) as exc:
            err_console.print(f"[red]error:[/red] {exc}", highlight=False)
            raise typer.Exit(2)
        rate = res.n_new / res.wall_time_s if res.wall_time_s > 0 else float("nan")
        console.print(f"{len(res.records)} samples ({res.n_new} evaluated now, {rate:.1f}/s on {res.backend} x "
                      f"{res.workers}) -> {res.out_dir}", highlight=False)
        p, lo, hi = analysis.estimate("all", "p_meet_all")
        console.print(f"P(meet every constraint) = {p:.4f}  (95 % Wilson [{lo:.4f}, {hi:.4f}])", highlight=False)
        for name, limit, unit in analysis.constraints:
            pv = analysis.estimate(name, "p_violation")
            console.print(f"  {name:<24} P(violation) {pv[0]:.4f} [{pv[1]:.4f}, {pv[2]:.4f}]", highlight=False)
        if not no_report:
            path = write_report(res.out_dir, analysis, res, s)
            console.print(f"report: {path}", highlight=False)

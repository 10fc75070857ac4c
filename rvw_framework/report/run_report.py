"""The report of an optimisation run (``rvw report RUN_DIR``): ``RUN_DIR/report.html`` + figure files.

Contents: run overview; best feasible mass and feasible fraction per generation (paper Fig. 19);
the best individual's design variables per generation normalised to their bounds (Figs. 12-18);
the best shapes at generations 0, 20, 40, 60 and the optimum (Figs. 20-24); the optimum's variables
against bounds (Table 4), mass breakdown, flight (altitude-velocity map with the q_inf and n_z
boundaries, time histories with events), surface maps (TPS thickness, wall and inner temperature
with the limits; Figs. 9-10), constraint margins; and, for a benchmark folder, the convergence of
each optimiser over its seeds.

The designs shown are re-evaluated with the run's own ``study.yaml`` (the archive keeps scalars
only); an evaluation that fails is reported in the page, never raised.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from rvw_framework.optimisation.run_folder import REPORT_NAME
from rvw_framework.model import Evaluation
from rvw_framework.optimisation.run_folder import FolderError, RunFolder, folder_kind
from rvw_framework.report import figures
from rvw_framework.report.html import HtmlReport
from rvw_framework.report.run_data import RunData, find_runs, is_run_dir, read_records, read_run
from rvw_framework.report.sections import comparison_section, evaluation_sections

FIGURES_DIR = "report"
#: The paper's milestones (Figs. 20-23).
PAPER_MILESTONES = (0, 20, 40, 60)


def milestone_generations(generations: Sequence[int], wanted: Sequence[int] = PAPER_MILESTONES) -> list[int]:
    """The generations to draw: ``wanted`` ones the run has; for a run too short to have at least
    three of them, four evenly spaced generations from the first to the last."""
    have = sorted(set(int(g) for g in generations))
    if not have:
        return []
    picked = [g for g in wanted if g in have]
    if len(picked) >= min(3, len(have)):
        return picked
    idx = np.unique(np.round(np.linspace(0, len(have) - 1, min(4, len(have)))).astype(int))
    return [have[i] for i in idx]


class _Evaluator:
    """Evaluates designs with the study once each; failures become notes."""

    def __init__(self, study: Any):
        self.study = study
        self.cache: dict[tuple, Evaluation | str] = {}

    def __call__(self, design: Mapping[str, float] | None) -> Evaluation | str:
        if design is None:
            return "no design recorded"
        if self.study is None:
            return "the study could not be loaded"
        key = tuple(sorted(design.items()))
        if key not in self.cache:
            try:
                known = set(self.study.design_space.names)
                self.cache[key] = self.study.evaluate({k: v for k, v in design.items() if k in known})
            except Exception as exc:  # a report must survive a design the current plugins reject
                self.cache[key] = f"evaluation raised {type(exc).__name__}: {exc}"
        return self.cache[key]


def _load_study(run: RunData, registry: Any) -> tuple[Any, str | None]:
    if not run.study_path.exists():
        return None, f"{run.study_path.name} is missing from the run folder"
    try:
        from rvw_framework.evaluation.study import load_study

        return load_study(run.study_path, registry=registry), None
    except Exception as exc:
        return None, f"the run's study could not be loaded: {exc}"


def _bounds(study: Any, names: Sequence[str], designs: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[str], bool]:
    """Lower, upper, units of ``names`` from the study's design space (else the observed range)."""
    space = getattr(study, "design_space", None)
    if space is not None:
        try:
            vs = [space[n] for n in names]
            return (np.array([v.lower for v in vs]), np.array([v.upper for v in vs]), [v.unit for v in vs], True)
        except KeyError:
            pass
    with np.errstate(all="ignore"):
        lo, hi = np.nanmin(designs, axis=0), np.nanmax(designs, axis=0)
    return lo, hi, [""] * len(names), False


def write_run_report(
    run_dir: str | Path,
    out: str | Path | None = None,
    *,
    study: Any = None,
    registry: Any = None,
    benchmark_dir: str | Path | None = None,
    milestones: Sequence[int] = PAPER_MILESTONES,
    evaluate: bool = True,
    dpi: int = 100,
    svg: bool = True,
) -> Path:
    """Write the run's self-contained report (default ``run_dir/report.html``) and its figures as
    PNG and SVG in ``run_dir/report/``; returns the HTML path.

    ``study``: the composed study (default: loaded from ``run_dir/study.yaml`` with ``registry``).
    ``benchmark_dir``: a folder of runs (one per optimiser and seed) to compare; a ``run_dir``
    without an archive of its own but with runs below it is treated as a benchmark folder.
    ``evaluate=False`` skips re-evaluating designs (no shapes, flight or surface maps).
    ``svg=False`` writes the figure files as PNG only (about twice as fast).
    """
    run_dir = Path(run_dir)
    out = Path(out) if out is not None else run_dir / REPORT_NAME
    if not run_dir.is_dir():
        raise FileNotFoundError(f"run folder {run_dir} does not exist")
    kind = folder_kind(run_dir)
    if kind == "benchmark" or (kind is None and is_benchmark_dir(run_dir)):
        return write_benchmark_report(run_dir, out, dpi=dpi)
    if kind != "run":
        raise FolderError(f"{run_dir} is not a folder written by `rvw run` or `rvw benchmark` (no rvw "
                          f"manifest.json, no rvw archive.sqlite); rvw report reads only those")

    run = read_run(run_dir)
    _prepare_output(out)
    notes: list[str] = []
    if study is None:
        study, problem = _load_study(run, registry)
        if problem:
            notes.append(problem)
    name = getattr(study, "name", None) or _study_name(run)
    m = run.meta
    rep = HtmlReport(
        f"rvw run report: {name}",
        [f"run folder: {run_dir.resolve()}",
         f"optimiser {m.get('optimiser', '?')}, {m.get('constraint_handling', '?')} constraints, seed {m.get('seed', '?')}; "
         f"status {m.get('status', '?')}"],
        figures_dir=out.parent / FIGURES_DIR, dpi=dpi, svg=svg,
    )
    evaluator = _Evaluator(study if evaluate else None)

    _overview(rep, run, study, notes)
    _history_sections(rep, run, study)
    _multi_objective_sections(rep, run, study, evaluator if evaluate else None)
    opt_design = run.optimum_design()
    opt_gen = run.optimum_generation()
    feasible_found = any(np.isfinite(g.best_feasible_mass_kg) for g in run.generations)
    _shapes_section(rep, run, evaluator, milestones, opt_design, opt_gen, evaluate, feasible_found)
    if evaluate:
        ev = evaluator(opt_design)
        label = ("Optimum" if feasible_found else "Least-violating design") + \
            (f" (generation {opt_gen})" if opt_gen is not None else "")
        if isinstance(ev, Evaluation):
            evaluation_sections(rep, study, ev, key="optimum", label=label)
            pairs = [(r.label, evaluator(r.design)) for r in getattr(study, "references", ())]
            pairs = [(n, r) for n, r in pairs if isinstance(r, Evaluation)]
            if pairs:
                comparison_section(rep, study, ev, [r for _, r in pairs], label.split(" (")[0], [n for n, _ in pairs])
        else:
            rep.section("optimum-design", "Optimum")
            rep.note(f"The optimum could not be evaluated: {ev}")
    if benchmark_dir is not None:
        _benchmark_sections(rep, Path(benchmark_dir))
    return _finish_output(rep, out)


def _figure_names(folder: Path) -> list[str]:
    d = folder / FIGURES_DIR
    return [f"{FIGURES_DIR}/{p.name}" for p in sorted(d.iterdir()) if p.is_file()] if d.is_dir() else []


def _prepare_output(out: Path) -> None:
    """Refuse to write ``out`` and its figure folder over files rvw did not write (naming them);
    then remove the figure files of a previous report (listed in the folder's manifest), so none
    is left stale. Nothing else is touched."""
    folder = RunFolder(out.parent, kind="report")
    folder.check_writable([out.name, *_figure_names(out.parent)], "this report")
    folder.make_dir(FIGURES_DIR)
    folder.remove_owned([n for n in _figure_names(out.parent) if n.endswith((".png", ".svg"))])


def _finish_output(rep: HtmlReport, out: Path) -> Path:
    """Write the page and list it and its figure files in the folder's manifest."""
    folder = RunFolder(out.parent, kind="report")
    folder.record([out.name])  # before writing: a kill in between leaves a listed, replaceable file
    path = rep.write(out)
    folder.record(_figure_names(out.parent))
    return path


def _study_name(run: RunData) -> str:
    cfg = run.meta.get("config_json")
    if isinstance(cfg, str):
        import json

        try:
            return str(json.loads(cfg).get("name", run.run_dir.name))
        except ValueError:
            pass
    return run.run_dir.name


def _overview(rep: HtmlReport, run: RunData, study: Any, notes: list[str]) -> None:
    from rvw_framework.evaluation.diagnosis import diagnose_records

    rep.section("overview", "Run overview", "What was run and what it found.")
    rep.paragraph(diagnose_records(read_records(run.run_dir)).verdict())
    best_mass = [g.best_feasible_mass_kg for g in run.generations if np.isfinite(g.best_feasible_mass_kg)]
    rep.cards([
        ("generations", len(run.generations)),
        ("evaluations", run.n_evaluations),
        ("feasible evaluations", run.n_feasible),
        ("failed evaluations", run.n_failed),
        ("best feasible mass (kg)", float(best_mass[-1]) if best_mass else "none"),
        ("found at generation", run.optimum_generation() if run.optimum_generation() is not None else "-"),
    ])
    m = run.meta
    rows = [[k, str(m[k])] for k in ("optimiser", "constraint_handling", "seed", "started", "finished", "status", "resumed")
            if k in m]
    if study is not None:
        rows.append(["study file", str(getattr(study, "source", ""))])
        desc = getattr(getattr(study, "spec", None), "description", "")
        if desc:
            rows.append(["description", desc])
        rows.append(["constraints", ", ".join(f"{c.name} <= {c.limit:g} {c.unit}" if not isinstance(c.limit, str)
                                              else f"{c.name} <= its material's limit" for c in study.constraints) or "none"])
    if rows:
        rep.table(["item", "value"], rows)
    for n in notes:
        rep.note(n)


def _history_sections(rep: HtmlReport, run: RunData, study: Any) -> None:
    rep.section("convergence", "Best mass and feasible fraction per generation",
                "Best feasible mass found so far and the share of each generation's designs that satisfy every "
                "constraint (the paper's Fig. 19).")
    gens = run.generations
    if not gens:
        rep.note("The run has no completed generation yet.")
        return
    g = np.array([r.generation for r in gens])
    rep.figure(figures.mass_history(g, np.array([r.best_feasible_mass_kg for r in gens]),
                                    np.array([r.feasible_fraction for r in gens]),
                                    np.array([r.lightest_kg for r in gens])), "mass_history")
    if not any(np.isfinite(r.best_feasible_mass_kg) for r in gens):
        rep.note("No feasible design was found in this run: the designs shown below are the least-violating ones "
                 "(smallest worst normalised constraint), not an optimum.")
    rep.table(["generation", "evaluations", "best feasible mass (kg)", "feasible (%)"],
              [[r.generation, r.n_evals, r.best_feasible_mass_kg, 100 * r.feasible_fraction] for r in _thin(gens, 25)])
    _objective_history(rep, run, study)

    rep.section("variables", "Design variables of the best individual per generation",
                "Each free variable of the best design so far, normalised to its bounds: 0 at the lower bound, "
                "1 at the upper (the paper's Figs. 12-18).")
    names = run.design_names
    if getattr(study, "design_space", None) is not None:
        names = [n for n in names if n in study.design_space.free_names] or names
    rows = [(r.generation, r.best_design) for r in gens if r.best_design]
    if not names or not rows:
        rep.note("No best design recorded per generation.")
        return
    X = np.array([[d.get(n, np.nan) for n in names] for _, d in rows], dtype=float)
    lo, hi, units, from_study = _bounds(study, names, X)
    if not from_study:
        rep.note("Bounds are not known (no study): variables are normalised to the range the run explored.")
    rep.figure(figures.variable_histories(np.array([gg for gg, _ in rows]), X, names, lo, hi, units), "variable_histories")
    if any(r.best_feasible_mass_kg != r.best_feasible_mass_kg for r in gens):
        rep.note("Before the first feasible design the least-violating design of the generation is shown.")


def _objective_history(rep: HtmlReport, run: RunData, study: Any) -> None:
    """A single-objective run whose objective is not the mass (e.g. the shuttle's final latitude):
    its best feasible value per generation, beside the mass curve above."""
    from rvw_framework.benchmark.measures import read_cell

    try:
        cell = read_cell(run.run_dir)
    except FileNotFoundError:
        return
    if len(cell.objective_names) != 1 or cell.objective_names[0] == "mass":
        return
    name, sense = cell.objective_names[0], cell.objective_senses[0]
    o = getattr(study, "objectives", {}).get(name) if study is not None else None
    unit = getattr(o, "unit", "-") if o is not None else "-"
    cur = cell.curve
    rep.figure(figures.objective_history(cur["generation"].to_numpy(), cur["best_feasible_objective"].to_numpy(),
                                         name, unit, sense), "objective_history")


def pareto_records(run_dir: Path, names: Sequence[str], senses: Sequence[str]) -> tuple[np.ndarray, list[dict[str, Any]]]:
    """(objective vectors (N, m) of every feasible evaluation in the objectives' units; the
    non-dominated ones as records {design, objectives}, sorted by the first objective)."""
    from contextlib import closing

    from rvw_framework.benchmark.measures import non_dominated
    from rvw_framework.report.run_data import ARCHIVE, _json, _open_ro

    path = Path(run_dir) / ARCHIVE
    if not path.exists():
        return np.zeros((0, len(names))), []
    with closing(_open_ro(path)) as db:
        rows = db.execute("SELECT design_json, objectives_json FROM evaluations WHERE feasible = 1 "
                          "AND completed IS NOT NULL").fetchall()
    pts, recs = [], []
    for d, o in rows:
        obj = _json(o) or {}
        vals = [obj.get(n) for n in names]
        if all(isinstance(v, (int, float)) and math.isfinite(v) for v in vals):
            pts.append([float(v) for v in vals])
            recs.append({"design": _json(d) or {}, "objectives": {n: float(v) for n, v in zip(names, vals)}})
    P = np.array(pts, dtype=float).reshape(-1, len(names))
    if not len(P):
        return P, []
    signs = np.array([-1.0 if s == "max" else 1.0 for s in senses])
    front = non_dominated(P * signs) * signs
    out, seen = [], set()
    for row in front[np.argsort(front[:, 0])]:
        i = int(np.argmin(np.sum(np.abs(P - row), axis=1)))
        if i not in seen:
            seen.add(i)
            out.append(recs[i])
    return P, out


def _multi_objective_sections(rep: HtmlReport, run: RunData, study: Any, evaluator: "_Evaluator | None") -> None:
    """For a run with two or more objectives: the feasible designs and their Pareto front, the
    hypervolume per generation and, when the trajectory has a footprint family, a footprint map
    of three designs of the front (its two ends and its middle)."""
    from rvw_framework.benchmark.measures import add_hypervolume, read_cell

    try:
        cell = read_cell(run.run_dir)
    except FileNotFoundError:
        return
    names, senses = cell.objective_names, cell.objective_senses
    if len(names) < 2:
        return
    rep.section("pareto", "Pareto front and hypervolume",
                f"The run's {len(names)} objectives ({', '.join(f'{n} ({s})' for n, s in zip(names, senses))}): every "
                "feasible design evaluated, the non-dominated ones, and the hypervolume of the front found so far.")
    units = []
    for n in names:
        o = getattr(study, "objectives", {}).get(n) if study is not None else None
        units.append(getattr(o, "unit", "-") if o is not None else "-")
    P, front = pareto_records(run.run_dir, names, senses)
    if not front:
        rep.note("No feasible design in this run: no Pareto front and no hypervolume.")
        return
    F = np.array([[r["objectives"][n] for n in names] for r in front])
    if len(names) == 2:
        rep.figure(figures.pareto_front(P, F, names, units), "pareto_front")
    add_hypervolume([cell])
    cur = cell.curve
    rep.figure(figures.hypervolume_history(cur["generation"].to_numpy(), cur["hypervolume"].to_numpy()), "hypervolume")
    rep.table(["#", *[f"{n} ({u})" for n, u in zip(names, units)]],
              [[k + 1, *row] for k, row in enumerate(F.tolist())][:40],
              caption=f"the Pareto front ({len(F)} designs{', first 40' if len(F) > 40 else ''})")
    traj = getattr(study, "trajectory", None) if study is not None else None
    if evaluator is None or traj is None or not getattr(traj, "footprint_profiles", lambda: [])():
        return
    import copy

    from rvw_framework.physics.footprint import footprint_polygon

    picks = sorted({0, len(front) // 2, len(front) - 1})
    shown = []
    for i in picks:
        ev = evaluator(front[i]["design"])
        if not isinstance(ev, Evaluation) or ev.flight is None:
            continue
        every = copy.copy(traj)
        object.__setattr__(every, "footprint_constraints", "every-member")
        f = every.fly(ev.vehicle, ev.mass, ev.aero, study.atmosphere, ev.design)
        _, hull = footprint_polygon(f)
        label = ", ".join(f"{n} {front[i]['objectives'][n]:.4g}" for n in names)
        shown.append((label, f, f.footprint_members or (), hull))
    if shown:
        rep.figure(figures.footprint_map(shown), "footprint_map",
                   "nominal ground track (solid), the footprint family's tracks and landing points (thin), "
                   "the footprint polygon (dashed) of three designs of the front")


def _thin(rows: list, n: int) -> list:
    """At most about ``n`` rows, always the first and the last."""
    if len(rows) <= n:
        return rows
    idx = sorted(set(np.linspace(0, len(rows) - 1, n).round().astype(int)))
    return [rows[i] for i in idx]


def _shapes_section(rep: HtmlReport, run: RunData, evaluator: _Evaluator, milestones: Sequence[int],
                    opt_design: Mapping[str, float] | None, opt_gen: int | None, evaluate: bool,
                    feasible_found: bool = True) -> None:
    rep.section("shapes", "Best shapes during the search",
                "The best individual at selected generations and the optimum, in three views and an isometric "
                "view (the paper's Figs. 20-24).")
    if not evaluate:
        rep.note("Designs were not re-evaluated (evaluate=False): no shapes.")
        return
    gens = milestone_generations([r.generation for r in run.generations], milestones)
    shown = []
    opt_shown = False
    for g in gens:
        d = run.generation(g).best_design
        label = f"Best individual at generation {g}"
        if d is not None and d == opt_design:
            label += " (the optimum)" if feasible_found else " (the least-violating design)"
            opt_shown = True
        shown.append((label, f"shape_gen{g:03d}", d))
    if not opt_shown:
        opt_label = ("Optimum" if feasible_found else "Least-violating design") + \
            (f" (found at generation {opt_gen})" if opt_gen is not None else "")
        shown.append((opt_label, "shape_optimum", opt_design))
    for label, key, design in shown:
        ev = evaluator(design)
        if not isinstance(ev, Evaluation):
            rep.note(f"{label}: {ev}")
            continue
        if ev.vehicle is None:
            rep.note(f"{label}: no geometry ({ev.status})")
            continue
        v = ev.vehicle
        rep.figure(figures.shape_views(v, f"{label}: mass {ev.mass_kg:.0f} kg, {'feasible' if ev.feasible else 'infeasible'}"),
                   key, f"{label}: length {v.length_m:.3g} m, span {v.span_m:.3g} m, planform area {v.reference_area_m2:.3g} m², "
                   f"volume {v.volume_m3:.3g} m³.")


# --------------------------------------------------------------------------------------------
# Benchmarks
# --------------------------------------------------------------------------------------------
def is_benchmark_dir(folder: Path) -> bool:
    """A benchmark folder: its manifest says so, or (older rvw) it holds benchmark.json and runs/."""
    kind = folder_kind(folder)
    return kind == "benchmark" or (kind is None and (folder / "benchmark.json").is_file() and (folder / "runs").is_dir())


def _benchmark_runs(folder: Path) -> dict[str, list[RunData]]:
    """The rvw runs of a benchmark folder (only folders that are rvw runs by their manifest)."""
    runs = [read_run(p) for p in find_runs(folder) if folder_kind(p) == "run"]
    handlings = {r.meta.get("constraint_handling") for r in runs}
    groups: dict[str, list[RunData]] = {}
    for r in runs:
        label = str(r.meta.get("optimiser") or r.run_dir.parent.name)
        if len(handlings) > 1:
            label += f" ({r.meta.get('constraint_handling', '?')})"
        groups.setdefault(label, []).append(r)
    return groups


def benchmark_table(groups: Mapping[str, list[RunData]]) -> tuple[list[str], list[list[Any]]]:
    """Per optimiser: runs, median/min/max best feasible mass (kg), success rate (a feasible design
    found), median evaluations to reach within 1 % of the best mass found by any run, median wall time."""
    finals = [g.best_feasible_mass_kg for rs in groups.values() for r in rs for g in r.generations[-1:]]
    finals = [f for f in finals if np.isfinite(f)]
    overall = min(finals) if finals else math.nan
    rows = []
    for label, rs in groups.items():
        best = np.array([r.generations[-1].best_feasible_mass_kg if r.generations else np.nan for r in rs], float)
        ok = np.isfinite(best)
        reach = []
        for r in rs:
            hit = [g.n_evals for g in r.generations if np.isfinite(g.best_feasible_mass_kg)
                   and g.best_feasible_mass_kg <= 1.01 * overall]
            reach.append(hit[0] if hit else np.nan)
        wall = np.array([r.generations[-1].wall_time_s if r.generations else np.nan for r in rs], float)
        with np.errstate(all="ignore"):
            import warnings

            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                rows.append([label, len(rs), float(np.nanmedian(best)) if ok.any() else math.nan,
                             float(np.nanmin(best)) if ok.any() else math.nan,
                             float(np.nanmax(best)) if ok.any() else math.nan,
                             100.0 * ok.mean(), float(np.nanmedian(reach)) if np.isfinite(reach).any() else math.nan,
                             float(np.nanmedian(wall)) if np.isfinite(wall).any() else math.nan])
    headers = ["optimiser", "runs", "median best mass (kg)", "min (kg)", "max (kg)", "success (%)",
               "median evaluations to within 1 % of best", "median wall time (s)"]
    return headers, rows


def _benchmark_sections(rep: HtmlReport, folder: Path) -> None:
    """The benchmark's sections (:mod:`rvw_framework.benchmark.report`) appended to a run report."""
    from rvw_framework.benchmark.analysis import load_benchmark
    from rvw_framework.benchmark.report import add_benchmark_sections

    res = load_benchmark(folder)
    if not res.cells:
        rep.section("benchmark", "Optimiser benchmark")
        rep.note(f"No runs found under {folder}.")
        return
    add_benchmark_sections(rep, res)


def write_benchmark_report(folder: str | Path, out: str | Path | None = None, dpi: int = 100) -> Path:
    """A report of a benchmark folder alone (:mod:`rvw_framework.benchmark.report`); default ``folder/report.html``."""
    from rvw_framework.benchmark.report import write_benchmark_report as write

    folder = Path(folder)
    if not is_benchmark_dir(folder):
        raise FolderError(f"{folder} is not a folder written by `rvw benchmark` (no rvw manifest.json of kind "
                          "benchmark, no benchmark.json beside runs/); rvw report gathers runs only from those")
    return write(folder, out, dpi=dpi)


def report_paths(html_path: Path) -> Iterable[Path]:
    """The figure files written with a report (for listing by the CLI)."""
    d = Path(html_path).parent / FIGURES_DIR
    return sorted(d.glob("*.png")) + sorted(d.glob("*.svg")) if d.is_dir() else []

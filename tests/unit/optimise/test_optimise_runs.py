"""Runs: reproducibility from the seed, Ctrl-C + resume equals the uninterrupted run, archive contents."""
from __future__ import annotations

import importlib.util
import json
import sqlite3
from pathlib import Path

import pytest

from rvw_framework.errors import RvwError
from rvw_framework.optimisation.execution import registry_with
from rvw_framework.optimisation.driver import run_study
from rvw_framework.evaluation.study import Study

TOY = Path(__file__).resolve().parents[2] / "fixtures" / "optimise_toy.py"
_spec = importlib.util.spec_from_file_location("optimise_toy_for_run_tests", TOY)
toy = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(toy)

CONTENT = ("generation, batch_index, x_key, design_json, mass_kg, objectives_json, constraints_json, g_json, "
           "feasible, status")


@pytest.fixture(scope="module")
def registry():
    return registry_with([str(TOY)])


def archive_rows(run_dir: Path) -> list[tuple]:
    """The archive's content without wall times and worker names, in (generation, batch) order."""
    with sqlite3.connect(run_dir / "archive.sqlite") as db:
        return db.execute(f"SELECT {CONTENT} FROM evaluations ORDER BY generation, batch_index").fetchall()


def test_same_seed_identical_archive_different_seed_differs(registry, tmp_path):
    st = Study.from_config(toy.config(), registry=registry)
    a = run_study(st, out_dir=tmp_path / "a")
    b = run_study(st, out_dir=tmp_path / "b")
    c = run_study(Study.from_config(toy.config(seed=2), registry=registry), out_dir=tmp_path / "c")
    assert archive_rows(tmp_path / "a") == archive_rows(tmp_path / "b")
    assert archive_rows(tmp_path / "a") != archive_rows(tmp_path / "c")
    assert a.best_mass_kg == b.best_mass_kg != c.best_mass_kg
    # the run improves on its starting population and lands near the analytic optimum 1090 kg
    assert a.history[-1].best_feasible_mass_kg < a.history[0].best_feasible_mass_kg
    assert 1090.0 <= a.best_mass_kg < 1110.0
    assert a.best["constraints"]["dynamic_pressure"]["margin"] >= 0.0


@pytest.mark.parametrize("name", ["paper-ga", "ga", "de", "pso", "cmaes", "nsga2"])
def test_every_optimiser_reproducible(registry, name):
    cfg = toy.config(optimiser={"use": name, "max_evaluations": 240, "constraint_handling": "native"})
    if name == "nsga2":
        cfg["objective"] = ["mass", "downrange"]
    st = Study.from_config(cfg, registry=registry)
    a, b = run_study(st, write_files=False), run_study(st, write_files=False)
    c = run_study(Study.from_config({**cfg, "seed": 7}, registry=registry), write_files=False)
    assert a.best_design == b.best_design and a.n_evals == b.n_evals
    assert a.best_design != c.best_design
    assert a.best_feasible and a.best_mass_kg < 1200.0
    if name == "nsga2":
        assert len(a.pareto) >= 2


def test_interrupt_then_resume_equals_uninterrupted(registry, tmp_path):
    st = Study.from_config(toy.config(), registry=registry)
    full = run_study(st, out_dir=tmp_path / "full")

    def stop_after_3(stats):
        if stats.generation == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(st, out_dir=tmp_path / "cut", progress=stop_after_3)
    with sqlite3.connect(tmp_path / "cut" / "archive.sqlite") as db:
        n_cut = db.execute("SELECT COUNT(*) FROM evaluations").fetchone()[0]
        assert db.execute("SELECT value FROM run WHERE key='status'").fetchone()[0] == "interrupted"
    with pytest.raises(RvwError, match="--resume"):
        run_study(st, out_dir=tmp_path / "cut")
    resumed = run_study(st, out_dir=tmp_path / "cut", resume=True)
    assert resumed.n_new == full.n_new - n_cut  # archived designs were not evaluated again
    assert resumed.best_design == full.best_design and resumed.best_mass_kg == full.best_mass_kg
    assert [h.best_feasible_mass_kg for h in resumed.history] == [h.best_feasible_mass_kg for h in full.history]
    assert archive_rows(tmp_path / "cut") == archive_rows(tmp_path / "full")
    best = json.loads((tmp_path / "cut" / "best.json").read_text())
    assert best["mass_kg"] == full.best_mass_kg
    with pytest.raises(RvwError, match="differs"):
        run_study(Study.from_config(toy.config(seed=9), registry=registry), out_dir=tmp_path / "cut", resume=True)


def test_run_folder_files(registry, tmp_path):
    st = Study.from_config(toy.config(), registry=registry)
    res = run_study(st, out_dir=tmp_path)
    assert {"archive.sqlite", "best.json", "history.csv", "study.yaml"} <= {p.name for p in tmp_path.iterdir()}
    with sqlite3.connect(tmp_path / "archive.sqlite") as db:
        assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        meta = dict(db.execute("SELECT key, value FROM run").fetchall())
        gens = db.execute("SELECT generation, n_evals, feasible_fraction FROM generations ORDER BY generation").fetchall()
        n = db.execute("SELECT COUNT(*) FROM evaluations").fetchone()[0]
        statuses = {s for (s,) in db.execute("SELECT status FROM evaluations")}
    assert meta["status"] == "finished" and meta["optimiser"] == "paper-ga" and int(meta["seed"]) == 1
    assert json.loads(meta["design_names"]) == ["x1", "x2", "x3"]
    assert [g[0] for g in gens] == list(range(9)) and gens[0][1] == 40 and gens[-1][1] == 40 + 8 * 20
    assert n == res.n_new and all(0.0 <= g[2] <= 1.0 for g in gens)
    assert "ok" in statuses
    lines = (tmp_path / "history.csv").read_text().splitlines()
    assert lines[0].startswith("generation,n_evals") and len(lines) == 10


def test_run_stops_when_the_whole_first_generation_fails_for_one_reason(registry, tmp_path):
    """Issue 15: a study that cannot be evaluated as configured (here every flight skips out:
    fail_above = -1) ends with that reason and an error, not an exit-0 run of failures."""
    cfg = toy.config(trajectory={"use": "toy-trajectory", "fail_above": -1.0})
    with pytest.raises(RvwError, match=r"every evaluation of the first generation \(40 designs\) failed.*trajectory: skip-out"):
        run_study(Study.from_config(cfg, registry=registry), out_dir=tmp_path / "r")
    with sqlite3.connect(tmp_path / "r" / "archive.sqlite") as db:  # the failures are still archived
        assert db.execute("SELECT count(*) FROM evaluations").fetchone()[0] == 40
        status = dict(db.execute("SELECT key, value FROM run").fetchall()).get("status")
    assert status == "failed"


def test_eq11_reference_below_a_design_mass_is_refused(registry, tmp_path):
    """Issue 15: `m_teo_kg: 1` would invert the eq. (11) penalty (a negative numerator grows toward zero
    as the violation grows); the run stops naming the option."""
    from rvw_framework.optimisation.penalty import PenaltyReferenceError

    cfg = toy.config()
    cfg["optimiser"]["m_teo_kg"] = 1.0
    with pytest.raises(PenaltyReferenceError, match="m_teo_kg"):
        run_study(Study.from_config(cfg, registry=registry), write_files=False)


def test_history_csv_keeps_the_least_violating_design_while_nothing_is_feasible(registry, tmp_path):
    """Issue 19: the design columns are the least-violating design so far (smallest sum of excesses)
    while nothing is feasible, with best_is_feasible = 0; the report reader takes them as the design."""
    import csv

    from rvw_framework.report.run_data import read_run

    # dynamic pressure is 1e4 (1 + 2 x1) Pa >= 1e4 Pa: a limit of 9e3 Pa is met by no design
    cfg = toy.config(constraints={"dynamic_pressure": {"limit": 9.0e3}, "normal_load_factor": {"limit": 4.0}})
    res = run_study(Study.from_config(cfg, registry=registry), out_dir=tmp_path / "r")
    assert not res.best_feasible
    rows = list(csv.DictReader((tmp_path / "r" / "history.csv").open(newline="")))
    assert len(rows) == 9 and {r["best_is_feasible"] for r in rows} == {"0"}
    assert all(r["best_feasible_mass_kg"] == "" for r in rows)
    x1 = [float(r["x1"]) for r in rows]  # never blank; the least violating moves to x1 -> 0 and never back
    assert all(b <= a for a, b in zip(x1, x1[1:])) and x1[-1] < 0.1
    last = {n: float(rows[-1][n]) for n in ("x1", "x2", "x3")}
    assert last == res.best_design  # the run's least-violating design
    (tmp_path / "r" / "archive.sqlite").unlink()  # the reader falls back to history.csv
    run = read_run(tmp_path / "r")
    assert run.generations[-1].best_design == last and "best_is_feasible" not in run.design_names


def test_history_csv_marks_feasible_rows(registry, tmp_path):
    import csv

    res = run_study(Study.from_config(toy.config(), registry=registry), out_dir=tmp_path / "r")
    rows = list(csv.DictReader((tmp_path / "r" / "history.csv").open(newline="")))
    assert res.best_feasible and rows[-1]["best_is_feasible"] == "1"
    assert float(rows[-1]["best_feasible_mass_kg"]) == res.best_mass_kg

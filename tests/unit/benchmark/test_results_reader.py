"""``rvw_framework.results``: run folders and benchmark folders read into pandas."""
from __future__ import annotations

import importlib.util
import json
import sqlite3
from pathlib import Path

import numpy as np
import pytest

from rvw_framework.evaluation.study import Study
from rvw_framework.optimisation.driver import run_study
from rvw_framework.optimisation.execution import registry_with
from rvw_framework.results import read_benchmark, read_run

TOY = Path(__file__).resolve().parents[2] / "fixtures" / "optimise_toy.py"
_spec = importlib.util.spec_from_file_location("optimise_toy_for_results_tests", TOY)
toy = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(toy)


@pytest.fixture(scope="module")
def registry():
    return registry_with([str(TOY)])


def test_read_run_flattens_the_archive(registry, tmp_path):
    st = Study.from_config(toy.config(), registry=registry)
    res = run_study(st, out_dir=tmp_path / "run")
    run = read_run(tmp_path / "run")
    ev = run.evaluations
    with sqlite3.connect(tmp_path / "run" / "archive.sqlite") as db:
        n = db.execute("SELECT COUNT(*) FROM evaluations").fetchone()[0]
    assert len(ev) == n
    for col in ("design.x1", "design.x2", "design.x3", "objective.mass", "constraint.dynamic_pressure.value",
                "constraint.dynamic_pressure.limit", "constraint.dynamic_pressure.margin", "g.dynamic_pressure",
                "g.normal_load_factor", "status", "feasible", "violation", "mass_kg"):
        assert col in ev.columns, col
    # the toy's q = 1e4 (1 + 2 x1) Pa, limit 2e4 Pa
    ok = ev[ev.status == "ok"]
    assert np.allclose(ok["constraint.dynamic_pressure.value"], 1e4 * (1 + 2 * ok["design.x1"]))
    assert np.allclose(ok["g.dynamic_pressure"], ok["constraint.dynamic_pressure.value"] / 2e4)
    assert (ev.feasible == (ev.violation == 0)).all()
    assert ev.loc[ev.feasible, "mass_kg"].min() == pytest.approx(res.best_mass_kg)
    assert len(run.history) == res.n_generations and "best_design.x1" in run.history.columns
    assert run.best["mass_kg"] == pytest.approx(res.best_mass_kg)
    # single objective: the Pareto set is the best design
    assert len(run.pareto) == 1 and run.pareto["mass_kg"].iloc[0] == pytest.approx(res.best_mass_kg)


def test_pareto_of_a_two_objective_run(registry, tmp_path):
    cfg = toy.config(objective={"mass": {}, "downrange": {"sense": "max"}},
                     optimiser={"use": "nsga2", "pop_size": 20, "max_evaluations": 200, "constraint_handling": "native"})
    run_study(Study.from_config(cfg, registry=registry), out_dir=tmp_path / "run")
    run = read_run(tmp_path / "run")
    p = run.pareto
    assert len(p) >= 2 and p.feasible.all()
    # mass rises with downrange along the front (mass minimised, downrange maximised)
    assert np.all(np.diff(p["objective.mass"]) >= 0) and np.all(np.diff(p["objective.downrange"]) >= 0)
    m, d = run.feasible["objective.mass"].to_numpy(), run.feasible["objective.downrange"].to_numpy()
    for pm, pd_ in zip(p["objective.mass"], p["objective.downrange"]):
        assert not np.any((m <= pm) & (d >= pd_) & ((m < pm) | (d > pd_)))   # nothing dominates a front point


def test_read_benchmark_tables(registry, tmp_path):
    from rvw_framework.benchmark.runner import run_benchmark

    st = Study.from_config(toy.config(), registry=registry)
    run_benchmark(st, ["de", "ga"], 2, 100, out_dir=tmp_path / "b", handlings=["native"], workers=1,
                  extra_plugins=[str(TOY)], report=False)
    b = read_benchmark(tmp_path / "b")
    assert set(b.table.optimiser) == {"de", "ga"} and set(b.table.seed) == {1, 2}
    assert not b.table.duplicated(["optimiser", "handling", "seed", "generation"]).any()
    assert len(b.cells) == 4 and len(b.summary) == 2
    saved = json.loads((tmp_path / "b" / "benchmark.json").read_text())
    assert b.verdicts == [t["verdict"] for t in saved["tests"]]
    run = b.run("de", 2)
    best = b.cells.set_index(["optimiser", "seed"]).loc[("de", 2), "best_feasible_objective"]
    assert run.feasible["mass_kg"].min() == pytest.approx(best)


def test_missing_folder_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope holds no archive.sqlite"):
        read_run(tmp_path / "nope")

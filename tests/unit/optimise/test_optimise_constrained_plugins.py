"""The SRES, ISRES, pattern-search and Nelder-Mead optimiser plugins: conformance, a small run on
the toy study inside its budget and its bounds, clear errors on bad options."""
from __future__ import annotations

import importlib.util
import sqlite3
from pathlib import Path

import numpy as np
import pytest

import rvw_framework as rvw
from rvw_framework.evaluation.study import Study
from rvw_framework.optimisation.driver import run_study
from rvw_framework.optimisation.execution import registry_with
from rvw_framework.plugin.testing import check_component

TOY = Path(__file__).resolve().parents[2] / "fixtures" / "optimise_toy.py"
_spec = importlib.util.spec_from_file_location("optimise_toy_for_constrained_plugins", TOY)
toy = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(toy)

NAMES = ["sres", "isres", "pattern-search", "nelder-mead"]


@pytest.fixture(scope="module")
def registry():
    return registry_with([str(TOY)])


@pytest.mark.parametrize("name", NAMES)
def test_conformance(name):
    passed = check_component("optimiser", rvw.create("optimiser", name))
    assert "check_optimiser_algorithm" in passed and "check_options_round_trip" in passed


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("handling", ["native", "penalty"])
def test_runs_on_toy_within_budget_and_bounds(registry, tmp_path, name, handling):
    budget = 300
    cfg = toy.config(optimiser={"use": name, "max_evaluations": budget, "constraint_handling": handling})
    st = Study.from_config(cfg, registry=registry)
    res = run_study(st, out_dir=tmp_path / "run")
    # pymoo stops after the generation that reaches the budget: at most one generation over it
    # (an ES generation is n_offsprings = 100 designs; a local search's one design, or the
    # n + 1 = 4 designs of Nelder-Mead's starting simplex)
    over = 100 if "sres" in name else 4
    assert budget <= res.n_evals < budget + over
    with sqlite3.connect(tmp_path / "run" / "archive.sqlite") as db:
        designs = [rvw_json for (rvw_json,) in db.execute("SELECT design_json FROM evaluations")]
    import json

    X = np.array([[json.loads(d)[k] for k in ("x1", "x2", "x3")] for d in designs])
    assert len(X) > 20
    assert X.min() >= 0.0 and X.max() <= 1.0
    # the toy's constrained optimum is 1090 kg at x1 = 0.5 (q limit); every method gets close
    assert res.best_feasible and 1090.0 - 1e-9 <= res.best_mass_kg < 1200.0


def test_local_searches_start_from_the_default_design(registry):
    cfg = toy.config(optimiser={"use": "nelder-mead", "max_evaluations": 30, "constraint_handling": "native"})
    st = Study.from_config(cfg, registry=registry)
    res = run_study(st, write_files=False)
    first = res.algorithm.x0.X
    assert np.allclose(first, st.design_space.to_vector({}))


def test_nelder_mead_simplex_scale_is_honoured(registry):
    cfg = toy.config(optimiser={"use": "nelder-mead", "max_evaluations": 4, "init_simplex_scale": 0.2,
                                "constraint_handling": "native"})
    st = Study.from_config(cfg, registry=registry)
    res = run_study(st, write_files=False)
    X = res.algorithm.pop.get("X")
    x0 = st.design_space.to_vector({})
    steps = np.abs(X - x0).max(axis=1)
    assert np.isclose(steps.max(), 0.2)   # the range is 1, so the edge is 0.2 (not pymoo's fixed 0.05)


@pytest.mark.parametrize("name, options, field", [
    ("sres", {"pop_size": 30, "n_offsprings": 40}, "n_offsprings"),
    ("isres", {"alpha": 1.5}, "alpha"),
    ("pattern-search", {"init_rho": 1.0}, "init_rho"),
    ("nelder-mead", {"max_evaluations": 0}, "max_evaluations"),
])
def test_bad_options_name_the_field(name, options, field):
    with pytest.raises(Exception) as info:
        rvw.create("optimiser", name, **options)
    assert field in str(info.value)

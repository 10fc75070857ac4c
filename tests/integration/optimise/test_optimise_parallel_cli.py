"""Parallel backends, worker death, kill -9 + resume through the CLI, the benchmark command, quick.yaml."""
from __future__ import annotations

import importlib.util
import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from rvw_framework.optimisation.execution import ProcessBackend, registry_with
from rvw_framework.optimisation.driver import run_study
from rvw_framework.evaluation.study import Study, load_study

ROOT = Path(__file__).resolve().parents[3]
TOY = ROOT / "tests" / "fixtures" / "optimise_toy.py"
_spec = importlib.util.spec_from_file_location("optimise_toy_for_integration", TOY)
toy = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(toy)
ROWS = "SELECT generation, batch_index, x_key, mass_kg, g_json, feasible, status FROM evaluations ORDER BY generation, batch_index"


@pytest.fixture(scope="module")
def registry():
    return registry_with([str(TOY)])


def rows(run_dir: Path):
    with sqlite3.connect(run_dir / "archive.sqlite") as db:
        return db.execute(ROWS).fetchall()


@pytest.mark.slow
def test_process_pool_equals_in_process(registry, tmp_path):
    """Same seed: a 2-process pool gives the in-process archive and result."""
    st = Study.from_config(toy.config(), registry=registry)
    serial = run_study(st, out_dir=tmp_path / "serial")
    pool = run_study(st, out_dir=tmp_path / "pool", workers=2, extra_plugins=[str(TOY)])
    assert rows(tmp_path / "serial") == rows(tmp_path / "pool")
    assert serial.best_design == pool.best_design


@pytest.mark.slow
def test_dask_local_cluster_equals_in_process(registry, tmp_path):
    """Same seed: a real distributed.LocalCluster (2 worker processes) gives the in-process archive and result."""
    st = Study.from_config(toy.config(), registry=registry)
    serial = run_study(st, out_dir=tmp_path / "serial")
    dask = run_study(st, out_dir=tmp_path / "dask", dask=True, workers=2, extra_plugins=[str(TOY)])
    assert rows(tmp_path / "serial") == rows(tmp_path / "dask")
    assert serial.best_design == dask.best_design
    with sqlite3.connect(tmp_path / "dask" / "archive.sqlite") as db:
        workers = {w for (w,) in db.execute("SELECT DISTINCT worker FROM evaluations")}
    assert all(w.startswith("tcp://") for w in workers)


@pytest.mark.slow
def test_worker_death_retried_once_then_failed(registry):
    """A design that kills its worker is retried once, then recorded failed; the others all complete."""
    st = Study.from_config(toy.config(trajectory={"use": "toy-trajectory", "kill_above": 0.9}), registry=registry)
    backend = ProcessBackend(json.dumps(st.config, sort_keys=True), 2, workers=2, extra_plugins=[str(TOY)])
    designs = [{"x1": 0.1 * i, "x2": 0.3, "x3": 0.5} for i in range(5)] + [{"x1": 0.5, "x2": 0.3, "x3": 0.93}]
    got = {}
    try:
        backend.map(designs, lambda i, rec: got.setdefault(i, rec))
    finally:
        backend.close()
    assert sorted(got) == list(range(6))
    assert got[5]["status"].startswith("failed: worker:")
    assert all(got[i]["status"] == "ok" for i in range(5))
    assert got[2]["mass_kg"] == pytest.approx(1000.0 + 1000.0 * (0.6 ** 2 + 0.0 + 0.0))


@pytest.mark.slow
def test_kill_minus_9_then_resume_via_cli(registry, tmp_path):
    """`rvw run` killed with SIGKILL mid-run, then `--resume`: same archive as an uninterrupted run."""
    cfg = toy.config(trajectory={"use": "toy-trajectory", "delay_s": 0.01})
    study_file = tmp_path / "toy.yaml"
    study_file.write_text(yaml.safe_dump(cfg))
    cmd = [sys.executable, "-m", "rvw_framework.cli.main", "run", str(study_file), "--plugin", str(TOY), "--workers", "1"]
    ref = subprocess.run(cmd + ["--out", str(tmp_path / "ref"), "--json"], capture_output=True, text=True, timeout=120)
    assert ref.returncode == 0, ref.stderr
    proc = subprocess.Popen(cmd + ["--out", str(tmp_path / "cut")], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while time.time() < deadline:
        time.sleep(0.1)
        try:
            with sqlite3.connect(tmp_path / "cut" / "archive.sqlite") as db:
                if db.execute("SELECT COUNT(*) FROM generations").fetchone()[0] >= 3:
                    break
        except sqlite3.Error:
            pass
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    n_cut = len(rows(tmp_path / "cut"))
    assert 0 < n_cut < len(rows(tmp_path / "ref"))
    res = subprocess.run(cmd + ["--out", str(tmp_path / "cut"), "--resume", "--json"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert out["n_new"] == len(rows(tmp_path / "ref")) - n_cut
    assert rows(tmp_path / "cut") == rows(tmp_path / "ref")
    assert json.loads((tmp_path / "cut" / "best.json").read_text())["design"] == json.loads(ref.stdout)["design"]


def test_benchmark_command_table(tmp_path):
    """`rvw benchmark` on the toy study: table with every optimiser and handling, files written."""
    from typer.testing import CliRunner

    from rvw_framework.cli.main import app

    study_file = tmp_path / "toy.yaml"
    study_file.write_text(yaml.safe_dump(toy.config()))
    r = CliRunner().invoke(app, ["benchmark", str(study_file), "--optimisers", "paper-ga,de", "--seeds", "2",
                                 "--budget", "120", "--handling", "penalty,native", "--out", str(tmp_path / "b"),
                                 "--plugin", str(TOY), "--workers", "1", "--json"])
    assert r.exit_code == 0, r.output
    table = json.loads(r.stdout[r.stdout.index("["):])
    assert {(t["optimiser"], t["handling"]) for t in table} == {(o, h) for o in ("paper-ga", "de") for h in ("penalty", "native")}
    assert all(t["runs"] == 2 and t["success_rate"] == 1.0 and 1090.0 <= t["median_mass_kg"] < 1300.0 for t in table)
    assert {"benchmark.csv", "benchmark.json", "convergence.png"} <= {p.name for p in (tmp_path / "b").iterdir()}


QUICK = ROOT / "studies" / "quick.yaml"


@pytest.mark.slow
@pytest.mark.skipif(not QUICK.exists(), reason="studies/quick.yaml does not exist yet")
def test_quick_study_ends_feasible(tmp_path):
    """studies/quick.yaml (the README's first command) ends with a feasible design that beats its
    starting population, on 2 workers. Its wall time is a benchmark figure
    (``python benchmarks/optimise.py studies/quick.yaml --budget 4100``), never asserted here."""
    st = load_study(QUICK)
    res = run_study(st, out_dir=tmp_path, workers=2)
    assert res.best_feasible
    assert all(c["margin"] >= 0.0 for c in res.best["constraints"].values())
    from rvw_framework.optimisation.archive import open_archive

    with open_archive(tmp_path) as arch:
        records = arch.records()
        gen = dict(arch.db.execute("SELECT x_key, generation FROM evaluations").fetchall())
    start = [r for k, r in records.items() if gen[k] == min(gen.values())]
    assert not any(r.get("feasible") for r in start) or res.best_mass_kg < min(
        r["mass_kg"] for r in start if r.get("feasible"))
    assert res.n_evals == 4100


@pytest.mark.slow
def test_serial_pool_dask_bit_identical_with_per_constraint_settings(registry, tmp_path):
    """Constraints in non-alphabetical order with their own exponent/g_min/g_max: serial, a 2-process
    pool and a 2-worker Dask cluster archive the same rows (g in the study's order) and find the same best."""
    cfg = toy.config(constraints={"normal_load_factor": {"limit": 4.0, "exponent": 3.0, "g_max": 1.1},
                                  "dynamic_pressure": {"limit": 2.0e4, "exponent": 1.5, "g_min": 0.2}},
                     optimiser={"use": "paper-ga", "generations": 4, "pop_size": 12, "offspring": 12,
                                "initial_population": 24})
    st = Study.from_config(cfg, registry=registry)
    serial = run_study(st, out_dir=tmp_path / "serial")
    pool = run_study(st, out_dir=tmp_path / "pool", workers=2, extra_plugins=[str(TOY)])
    dask = run_study(st, out_dir=tmp_path / "dask", dask=True, workers=2, extra_plugins=[str(TOY)])
    assert rows(tmp_path / "serial") == rows(tmp_path / "pool") == rows(tmp_path / "dask")
    assert serial.best_design == pool.best_design == dask.best_design
    assert serial.best_mass_kg == pool.best_mass_kg == dask.best_mass_kg
    with sqlite3.connect(tmp_path / "pool" / "archive.sqlite") as db:
        names = json.loads(db.execute("SELECT value FROM run WHERE key='constraint_names'").fetchone()[0])
        g, c = db.execute("SELECT g_json, constraints_json FROM evaluations WHERE status='ok' LIMIT 1").fetchone()
    assert names == ["normal_load_factor", "dynamic_pressure"]
    margins = json.loads(c)
    assert json.loads(g) == pytest.approx([1.0 - margins[n]["margin"] for n in names])

"""`rvw montecarlo`: a known answer (a lognormal stagnation-heating factor against the deterministic
threshold found by bisection), bit-identical backends, resume after a stop identical to an
uninterrupted run, and the command's files."""
import copy
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.stats import norm
from typer.testing import CliRunner

import rvw_framework as rvw
from rvw_framework.cli.main import app
from rvw_framework.errors import RvwError
from rvw_framework.evaluation.study import Study
from rvw_framework.optimisation.archive import Archive
from rvw_framework.uncertainty.montecarlo import read_montecarlo, run_montecarlo
from rvw_framework.uncertainty.perturbation import Perturbation
from rvw_framework.uncertainty.report import analyse, constraint_limits

ROOT = Path(__file__).resolve().parents[3]
QUICK = ROOT / "studies" / "quick.yaml"
MU, SIGMA = 0.0, 0.2

ALL_INPUTS = {
    "stagnation_heating_factor": {"distribution": "lognormal", "mu": 0.0, "sigma": 0.2},
    "windward_heating_factor": {"distribution": "lognormal", "mu": 0.0, "sigma": 0.2},
    "leeward_heating_factor": {"distribution": "lognormal", "mu": 0.0, "sigma": 0.2},
    "density_factor": {"distribution": "normal", "mean": 1.0, "std": 0.05, "altitude_knots_m": [0.0, 60000.0, 120000.0]},
    "cl_factor": {"distribution": "normal", "mean": 1.0, "std": 0.05},
    "cd_factor": {"distribution": "normal", "mean": 1.0, "std": 0.05},
    "entry_flight_path_angle_offset_deg": {"distribution": "normal", "mean": 0.0, "std": 0.05},
    "entry_velocity_offset_m_s": {"distribution": "uniform", "lower": -20.0, "upper": 20.0},
    "mass_factor": {"distribution": "truncnormal", "mean": 1.0, "std": 0.03, "lower": 0.95, "upper": 1.1},
    "conductivity_factor": {"distribution": "lognormal", "mu": 0.0, "sigma": 0.1},
}


@pytest.fixture(scope="module")
def base():
    return rvw.load_study(QUICK)


@pytest.fixture(scope="module")
def all_inputs(base):
    cfg = copy.deepcopy(base.config)
    cfg["dispersions"] = {"method": "lhs", "inputs": ALL_INPUTS}
    return Study.from_config(cfg)


def _peak_outer_K(study, factor):
    ev = study.evaluate(perturbation=Perturbation(stagnation_heating_factor=factor))
    assert ev.status == "ok"
    return ev.constraints["tps_outer_temperature"].peak


def test_known_answer_lognormal_stagnation_factor(base):
    """The exceedance probability of the wall limit from the bisected threshold factor k*:
    P = 1 - Phi((ln k* - mu) / sigma); the Monte Carlo estimate agrees within its 95 % interval,
    and every sample is classified exactly as its factor against k*."""
    # a limit 40 K above the nominal peak wall temperature: k* is some factor above 1
    limit = round(_peak_outer_K(base, 1.0) + 40.0)
    cfg = copy.deepcopy(base.config)
    cfg["constraints"]["tps_outer_temperature"]["limit"] = float(limit)
    cfg["dispersions"] = {"method": "mc", "inputs": {
        "stagnation_heating_factor": {"distribution": "lognormal", "mu": MU, "sigma": SIGMA}}}
    study = Study.from_config(cfg)
    lo, hi = 1.0, 3.0
    assert _peak_outer_K(study, lo) < limit < _peak_outer_K(study, hi)
    for _ in range(40):  # bisection on single evaluations (monotone: more stagnation heating, hotter)
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _peak_outer_K(study, mid) < limit else (lo, mid)
    k_star = 0.5 * (lo + hi)
    exact = 1.0 - norm.cdf((math.log(k_star) - MU) / SIGMA)
    assert 0.05 < exact < 0.6  # a probability a few hundred samples estimate well

    res = run_montecarlo(study, None, 300, write_files=False)
    an = analyse(res, constraint_limits(study))
    p, p_lo, p_hi = an.estimate("tps_outer_temperature", "p_violation")
    assert p_lo <= exact <= p_hi, (p, p_lo, p_hi, exact)
    factors = res.X[:, 0]
    violated = ~an.samples["tps_outer_temperature_met"].to_numpy()
    assert np.array_equal(violated, factors > k_star)


def _key(records):
    return [(r["status"], r["mass_kg"], json.dumps(r["constraints"], sort_keys=True), r["g"], r["design"]) for r in records]


def test_serial_and_process_pool_give_bit_identical_samples(all_inputs):
    a = run_montecarlo(all_inputs, None, 8, workers=1, write_files=False)
    b = run_montecarlo(all_inputs, None, 8, workers=2, write_files=False)
    assert b.backend == "process"
    assert all(r["status"] == "ok" for r in a.records)
    assert _key(a.records) == _key(b.records)


def test_resume_after_a_stop_is_identical_to_an_uninterrupted_run(all_inputs, tmp_path):
    full = run_montecarlo(all_inputs, None, 10, out_dir=tmp_path / "full")

    class Stop(BaseException):
        pass

    def stop_after_4(done, total):
        if done == 4:
            raise Stop  # the run dies between two samples, as after kill -9

    with pytest.raises(Stop):
        run_montecarlo(all_inputs, None, 10, out_dir=tmp_path / "cut", on_evaluation=stop_after_4)
    with Archive(tmp_path / "cut" / "archive.sqlite") as arch:
        assert arch.n_evaluations() == 4
    with pytest.raises(RvwError, match="--resume"):
        run_montecarlo(all_inputs, None, 10, out_dir=tmp_path / "cut")
    resumed = run_montecarlo(all_inputs, None, 10, out_dir=tmp_path / "cut", resume=True)
    assert resumed.n_new == 6
    assert _key(resumed.records) == _key(full.records)
    again = read_montecarlo(tmp_path / "cut")
    assert _key(again.records) == _key(full.records) and np.array_equal(again.X, full.X)
    a = analyse(full, constraint_limits(all_inputs)).summary
    b = analyse(resumed, constraint_limits(all_inputs)).summary
    pd.testing.assert_frame_equal(a, b)


def test_resume_refuses_other_samples(all_inputs, tmp_path):
    run_montecarlo(all_inputs, None, 4, out_dir=tmp_path / "r")
    # a Latin hypercube of another N has other strata: the archived samples are not this run's
    with pytest.raises(RvwError, match="other inputs"):
        run_montecarlo(all_inputs, None, 5, out_dir=tmp_path / "r", resume=True)
    with pytest.raises(RvwError, match="another design or method"):
        run_montecarlo(all_inputs, None, 4, method="sobol", out_dir=tmp_path / "r", resume=True)


def test_command_writes_the_tables_and_the_report(base, tmp_path):
    disp = tmp_path / "disp.yaml"
    disp.write_text("method: sobol\ninputs:\n"
                    "  cl_factor: {distribution: normal, mean: 1.0, std: 0.05}\n"
                    "  stagnation_heating_factor: {distribution: lognormal, mu: 0.0, sigma: 0.2}\n")
    out = tmp_path / "mc"
    r = CliRunner().invoke(app, ["montecarlo", str(QUICK), "--dispersions", str(disp), "--samples", "16",
                                 "--out", str(out), "--workers", "1"])
    assert r.exit_code == 0, r.output
    assert "P(meet every constraint)" in r.output
    table = pd.read_csv(out / "montecarlo.csv")
    assert len(table) == 16 and {"cl_factor", "tps_outer_temperature_value", "all_met"} <= set(table.columns)
    summary = pd.read_csv(out / "montecarlo_summary.csv")
    row = summary[(summary.constraint == "all") & (summary.statistic == "p_meet_all")].iloc[0]
    assert row.estimate == table.all_met.mean() and row.ci_low <= row.estimate <= row.ci_high
    sens = pd.read_csv(out / "montecarlo_sensitivity.csv")
    rho = sens[(sens.constraint == "tps_outer_temperature") & (sens.input == "stagnation_heating_factor")].spearman_rho.iloc[0]
    assert rho > 0.9  # the stagnation factor drives the peak wall temperature
    page = (out / "montecarlo.html").read_text()
    assert "Convergence with N" in page and "data:image/png;base64" in page and "http" not in page.split("<body>")[1]


def test_command_refuses_a_bad_dispersions_file(tmp_path):
    disp = tmp_path / "bad.yaml"
    disp.write_text("inputs:\n  cl_factor: {distribution: normal, mean: 1.0, std: -0.1}\n")
    r = CliRunner().invoke(app, ["montecarlo", str(QUICK), "--dispersions", str(disp), "--samples", "4",
                                 "--out", str(tmp_path / "x")])
    assert r.exit_code == 2
    text = " ".join(r.output.split())  # the console wraps long lines
    assert "dispersions.inputs.cl_factor.std: -0.1" in text and "positive standard deviation" in text
    assert "--dispersions" in text and "bad.yaml" in text


@pytest.mark.parametrize("option, value, message", [("--samples", "0", "--samples 0"),
                                                    ("--method", "halton", "--method 'halton'")])
def test_command_refuses_bad_options_before_announcing_the_run(tmp_path, option, value, message):
    """A bad --samples or --method is an error naming the option and what is allowed, printed
    before anything else (the run used to be announced first, as '0 samples' or '(halton)')."""
    disp = tmp_path / "disp.yaml"
    disp.write_text("inputs:\n  cl_factor: {distribution: normal, mean: 1.0, std: 0.05}\n")
    r = CliRunner().invoke(app, ["montecarlo", str(QUICK), "--dispersions", str(disp), option, value,
                                 "--out", str(tmp_path / "x")])
    assert r.exit_code == 2
    text = " ".join(r.output.split())
    assert message in text and "samples (" not in text
    assert not (tmp_path / "x").exists()


def test_readme_lists_every_montecarlo_option():
    import click
    import typer.main

    cmd = typer.main.get_command(app).commands["montecarlo"]
    readme = (ROOT / "README.md").read_text()
    block = readme[readme.index("rvw montecarlo STUDY"):]
    block = block[:block.index("\nrvw ", 1) if "\nrvw " in block[1:] else len(block)]
    for p in cmd.params:
        if isinstance(p, click.Option):
            assert any(o in block for o in p.opts), f"README's rvw montecarlo line lacks {p.opts[0]}"


@pytest.mark.slow
def test_dask_gives_the_same_samples_as_serial(all_inputs):
    pytest.importorskip("distributed")
    a = run_montecarlo(all_inputs, None, 6, workers=1, write_files=False)
    b = run_montecarlo(all_inputs, None, 6, dask=True, workers=2, write_files=False)
    assert b.backend == "dask"
    assert _key(a.records) == _key(b.records)


@pytest.mark.slow
def test_kill_9_then_resume_is_identical(tmp_path):
    """A real kill -9 of the command mid-run, then --resume: the same table as an uninterrupted run."""
    disp = tmp_path / "disp.yaml"
    disp.write_text(json.dumps({"method": "mc", "inputs": ALL_INPUTS}))
    args = [sys.executable, "-m", "rvw_framework", "montecarlo", str(QUICK), "--dispersions", str(disp),
            "--samples", "60", "--workers", "2", "--no-report"]
    subprocess.run([*args, "--out", str(tmp_path / "full")], check=True, capture_output=True)
    proc = subprocess.Popen([*args, "--out", str(tmp_path / "cut")], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    arch = tmp_path / "cut" / "archive.sqlite"
    deadline = time.time() + 120
    while time.time() < deadline:
        time.sleep(0.2)
        if arch.exists():
            try:
                with Archive(arch) as a:
                    if a.n_evaluations() >= 10:
                        break
            except Exception:
                pass
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    subprocess.run([*args, "--out", str(tmp_path / "cut"), "--resume"], check=True, capture_output=True)
    a = pd.read_csv(tmp_path / "full" / "montecarlo.csv")
    b = pd.read_csv(tmp_path / "cut" / "montecarlo.csv")
    pd.testing.assert_frame_equal(a, b)

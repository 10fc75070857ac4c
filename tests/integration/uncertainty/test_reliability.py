"""Reliability quantities in a study: a quantile of a constraint and the probability of meeting every
constraint on the fixed common-random-number sample, equal to the same numbers computed by hand."""
import copy
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import norm

import rvw_framework as rvw
from rvw_framework.errors import StudyError
from rvw_framework.evaluation.study import Study
from rvw_framework.uncertainty.reliability import crn_perturbations

ROOT = Path(__file__).resolve().parents[3]
QUICK = ROOT / "studies" / "quick.yaml"


@pytest.fixture(scope="module")
def config():
    cfg = copy.deepcopy(rvw.load_study(QUICK).config)
    cfg["dispersions"] = {"method": "lhs", "crn_samples": 8, "inputs": {
        "stagnation_heating_factor": {"distribution": "lognormal", "mu": 0.0, "sigma": 0.2},
        "cd_factor": {"distribution": "normal", "mean": 1.0, "std": 0.05}}}
    return cfg


def test_quantile_and_probability_of_success(config):
    cfg = copy.deepcopy(config)
    cfg["constraints"]["p99_wall"] = {"quantity": "dispersed_quantile", "limit": 2600.0,
                                      "options": {"of": "max_wall_temperature", "quantile": 0.99}}
    cfg["constraints"]["reliability"] = {"quantity": "probability_of_success", "bound": "lower", "limit": 0.5}
    study = Study.from_config(cfg)
    ev = study.evaluate()
    assert ev.status == "ok"
    draws = crn_perturbations(study)
    assert len(draws) == 8
    peaks = []
    meets = []
    plain = Study.from_config(config)  # the same dispersions, no reliability constraints
    ordinary = [c.name for c in plain.constraints]
    for p in draws:
        e = plain.evaluate(perturbation=p)
        peaks.append(float(e.thermal.max_wall_temperature_K.max()))
        meets.append(all(e.constraints[n].margin >= 0 for n in ordinary))
    expected = np.mean(peaks) + norm.ppf(0.99) * np.std(peaks, ddof=1)
    assert ev.constraints["p99_wall"].value == pytest.approx(expected, rel=1e-12)
    assert ev.constraints["reliability"].value == np.mean(meets)
    # common random numbers: another design sees the very same draws
    assert crn_perturbations(Study.from_config(cfg)) == draws
    # the nominal constraints are untouched by the reliability ones
    base = rvw.load_study(QUICK).evaluate()
    assert ev.constraints["tps_outer_temperature"].value == base.constraints["tps_outer_temperature"].value


def test_reliability_quantity_needs_dispersions_and_valid_options(config):
    cfg = copy.deepcopy(config)
    del cfg["dispersions"]
    cfg["constraints"]["reliability"] = {"quantity": "probability_of_success", "bound": "lower", "limit": 0.5}
    with pytest.raises(StudyError, match="needs a 'dispersions' section"):
        Study.from_config(cfg)
    cfg = copy.deepcopy(config)
    cfg["constraints"]["q"] = {"quantity": "dispersed_quantile", "limit": 2600.0, "options": {"quantile": 1.5}}
    with pytest.raises(StudyError) as info:
        Study.from_config(cfg)
    assert "constraints.q.options.quantile" in dict(info.value.problems)


def test_montecarlo_of_a_reliability_study_reports_its_ordinary_constraints(config):
    from rvw_framework.uncertainty.montecarlo import run_montecarlo

    cfg = copy.deepcopy(config)
    cfg["constraints"]["reliability"] = {"quantity": "probability_of_success", "bound": "lower", "limit": 0.5}
    res = run_montecarlo(Study.from_config(cfg), None, 3, write_files=False)
    assert all(r["status"] == "ok" for r in res.records)
    assert "reliability" not in res.records[0]["constraints"] and "dynamic_pressure" in res.records[0]["constraints"]

"""The dispersions section: validation messages naming the field, the samplers, the perturbation
hooks (no effect when nominal), and the statistics' intervals."""
import copy
import math
from pathlib import Path

import numpy as np
import pytest

import rvw_framework as rvw
from rvw_framework.errors import StudyError
from rvw_framework.evaluation.study import Study
from rvw_framework.uncertainty.dispersions import build_dispersions
from rvw_framework.uncertainty.perturbation import DensityScaledAtmosphere, Perturbation
from rvw_framework.uncertainty.statistics import quantile_interval, wilson_interval

ROOT = Path(__file__).resolve().parents[3]
QUICK = ROOT / "studies" / "quick.yaml"


@pytest.fixture(scope="module")
def study():
    return rvw.load_study(QUICK)


def _problems(raw):
    d, problems = build_dispersions(raw)
    assert d is None
    return dict(problems)


def test_unknown_input_names_the_field_with_a_suggestion():
    p = _problems({"inputs": {"stagnation_heat_factor": {"distribution": "lognormal", "mu": 0.0, "sigma": 0.2}}})
    msg = p["dispersions.inputs.stagnation_heat_factor"]
    assert "unknown input" in msg and "did you mean 'stagnation_heating_factor'" in msg


def test_negative_std_is_refused_naming_the_field():
    p = _problems({"inputs": {"cl_factor": {"distribution": "normal", "mean": 1.0, "std": -0.05}}})
    assert "positive standard deviation" in p["dispersions.inputs.cl_factor.std"]
    assert "-0.05" in p["dispersions.inputs.cl_factor.std"]


def test_truncation_that_leaves_nothing_is_refused():
    p = _problems({"inputs": {"mass_factor": {"distribution": "truncnormal", "mean": 1.0, "std": 0.01,
                                              "lower": 2.0, "upper": 3.0}}})
    assert "leaves nothing" in p["dispersions.inputs.mass_factor"]
    p = _problems({"inputs": {"mass_factor": {"distribution": "truncnormal", "mean": 1.0, "std": 0.01,
                                              "lower": 1.2, "upper": 1.1}}})
    assert "leaves nothing" in p["dispersions.inputs.mass_factor.upper"]


def test_other_bad_specs():
    p = _problems({"inputs": {"cd_factor": {"distribution": "gaussian", "mean": 1.0, "std": 0.1}}})
    assert "normal" in p["dispersions.inputs.cd_factor.distribution"]
    p = _problems({"inputs": {"cd_factor": {"distribution": "normal", "mean": 1.0, "std": 0.3}}})
    assert "must stay positive" in p["dispersions.inputs.cd_factor.std"]  # P(factor <= 0) too large
    p = _problems({"inputs": {"cd_factor": {"distribution": "normal", "mean": 1.0}}})
    assert "required" in p["dispersions.inputs.cd_factor.std"]
    p = _problems({"inputs": {"cd_factor": {"distribution": "uniform", "lower": 1.0, "upper": 1.2, "std": 1}}})
    assert "unknown key" in p["dispersions.inputs.cd_factor.std"]
    p = _problems({"method": "halton", "inputs": {"cd_factor": {"distribution": "uniform", "lower": 0.9, "upper": 1.1}}})
    assert "mc, lhs, sobol" in p["dispersions.method"]
    p = _problems({"inputs": {"density_factor": {"distribution": "uniform", "lower": 0.9, "upper": 1.1,
                                                 "altitude_knots_m": [50000.0, 10000.0]}}})
    assert "increasing" in p["dispersions.inputs.density_factor.altitude_knots_m"]


def test_study_file_problems_carry_the_yaml_path(study):
    cfg = copy.deepcopy(study.config)
    cfg["dispersions"] = {"inputs": {"cl_factr": {"distribution": "normal", "mean": 1.0, "std": 0.05},
                                     "cd_factor": {"distribution": "normal", "mean": 1.0, "std": -1.0}}}
    with pytest.raises(StudyError) as info:
        Study.from_config(cfg)
    paths = dict(info.value.problems)
    assert "did you mean 'cl_factor'" in paths["dispersions.inputs.cl_factr"]
    assert "dispersions.inputs.cd_factor.std" in paths


def _dispersions(inputs, method="mc"):
    d, problems = build_dispersions({"method": method, "inputs": inputs})
    assert not problems
    return d


def test_samplers_are_reproducible_and_follow_the_distribution():
    d = _dispersions({"stagnation_heating_factor": {"distribution": "lognormal", "mu": 0.1, "sigma": 0.2},
                      "entry_velocity_offset_m_s": {"distribution": "uniform", "lower": -20.0, "upper": 20.0}})
    for method in ("mc", "lhs", "sobol"):
        a, b = d.sample(512, 7, method), d.sample(512, 7, method)
        assert np.array_equal(a, b)
        assert not np.array_equal(a, d.sample(512, 8, method))
        # the median of the lognormal is e^mu; the uniform stays in its range
        assert abs(np.median(a[:, 0]) - math.exp(0.1)) < 0.03
        assert a[:, 1].min() >= -20.0 and a[:, 1].max() <= 20.0
    # Monte Carlo and Sobol rows do not depend on N (a run can be extended); LHS strata do
    for method in ("mc", "sobol"):
        assert np.array_equal(d.sample(64, 7, method), d.sample(512, 7, method)[:64])
    lhs = d.unit_sample(50, 3, "lhs")
    assert sorted(np.floor(lhs[:, 0] * 50).astype(int)) == list(range(50))


def test_truncnormal_stays_inside_its_bounds():
    d = _dispersions({"mass_factor": {"distribution": "truncnormal", "mean": 1.0, "std": 0.05, "lower": 0.97, "upper": 1.1}})
    x = d.sample(2000, 1, "mc")[:, 0]
    assert x.min() >= 0.97 and x.max() <= 1.1 and x.min() < 0.972


def test_density_profile_is_linear_between_knots():
    d = _dispersions({"density_factor": {"distribution": "uniform", "lower": 0.8, "upper": 1.2,
                                         "altitude_knots_m": [0.0, 60000.0, 120000.0]}})
    assert d.columns == ["density_factor@0m", "density_factor@60000m", "density_factor@120000m"]
    p = d.perturbation({"density_factor@0m": 0.9, "density_factor@60000m": 1.1, "density_factor@120000m": 1.2})
    atm = p.atmosphere(rvw.create("atmosphere", "ussa1976"))
    assert isinstance(atm, DensityScaledAtmosphere)
    base = rvw.create("atmosphere", "ussa1976")(np.array([30000.0, 90000.0, 130000.0])).density_kg_m3
    got = atm(np.array([30000.0, 90000.0, 130000.0])).density_kg_m3
    np.testing.assert_allclose(got / base, [1.0, 1.15, 1.2], rtol=1e-14)


def test_nominal_perturbation_changes_nothing(study):
    p = Perturbation()
    assert p.atmosphere(study.atmosphere) is study.atmosphere
    assert p.heating(study.heating) is study.heating and p.trajectory(study.trajectory) is study.trajectory
    ev0 = study.evaluate()
    ev1 = study.evaluate(perturbation=p)
    assert ev1.mass_kg == ev0.mass_kg
    assert {k: v.value for k, v in ev1.constraints.items()} == {k: v.value for k, v in ev0.constraints.items()}


def test_a_dispersions_section_leaves_the_nominal_evaluation_bit_identical(study):
    cfg = copy.deepcopy(study.config)
    cfg["dispersions"] = {"inputs": {"cl_factor": {"distribution": "normal", "mean": 1.0, "std": 0.05}}}
    with_d = Study.from_config(cfg)
    a, b = study.evaluate(), with_d.evaluate()
    assert a.mass_kg == b.mass_kg
    assert np.array_equal(a.thermal.per_set_wall_temperature_K, b.thermal.per_set_wall_temperature_K)


def test_each_hook_moves_its_result_the_expected_way(study):
    ev0 = study.evaluate()
    c0 = {k: v.value for k, v in ev0.constraints.items()}

    def run(**kw):
        ev = study.evaluate(perturbation=Perturbation(**kw))
        assert ev.status == "ok"
        return ev, {k: v.value for k, v in ev.constraints.items()}

    ev, c = run(mass_factor=1.05)
    assert ev.mass_kg == pytest.approx(1.05 * ev0.mass_kg, rel=1e-12)
    _, c = run(stagnation_heating_factor=1.3)
    assert c["tps_outer_temperature"] > c0["tps_outer_temperature"]
    assert c["dynamic_pressure"] == c0["dynamic_pressure"]  # heating does not change the flight
    _, c = run(conductivity_factor=1.5)
    assert c["tps_inner_temperature"] > c0["tps_inner_temperature"]
    assert c["tps_outer_temperature"] == c0["tps_outer_temperature"]  # prescribed outer face
    ev, _ = run(cd_factor=1.1)
    assert ev.aero.CD[0] == pytest.approx(1.1 * ev0.aero.CD[0], rel=1e-14)
    _, c = run(velocity_offset_m_s=-100.0)
    assert c["dynamic_pressure"] != c0["dynamic_pressure"]
    _, c = run(flight_path_angle_offset_rad=math.radians(-0.3))
    assert c["normal_load_factor"] != c0["normal_load_factor"]


def test_wilson_and_order_statistic_intervals():
    lo, hi = wilson_interval(0, 100)
    assert lo == 0.0 and hi == pytest.approx(0.036995, abs=1e-5)  # 3.84 / (100 + 3.84)
    lo, hi = wilson_interval(50, 100)
    assert lo == pytest.approx(0.40383, abs=1e-4) and hi == pytest.approx(0.59617, abs=1e-4)
    x = np.arange(1.0, 1001.0)  # the order statistics 1..1000
    lo, hi = quantile_interval(x, 0.5)
    # binomial(1000, 0.5): 2.5 % and 97.5 % points 469 and 531
    assert (lo, hi) == (469.0, 532.0)
    assert np.isnan(quantile_interval(np.arange(1.0, 51.0), 0.99)[1])  # 50 samples cannot bound a 99th percentile


def test_scaled_correlations_keep_their_fast_paths_exact(study):
    """Each region's scaled correlation through its fast path equals the generic solve on the scaled
    flux (the leeward correlation solves its own equilibrium: called with eps / f)."""
    import rvw_framework.evaluation.heating as heating_module
    from rvw_framework.plugin.contracts import HeatingCapabilities

    p = Perturbation(stagnation_heating_factor=1.2, windward_heating_factor=0.8, leeward_heating_factor=1.3)
    fast = study.evaluate(perturbation=p).heating.per_set_wall_temperature_K
    original = heating_module._caps
    heating_module._caps = lambda corr: HeatingCapabilities()  # every fast path off: the generic iteration
    try:
        generic = study.evaluate(perturbation=p).heating.per_set_wall_temperature_K
    finally:
        heating_module._caps = original
    np.testing.assert_allclose(fast, generic, rtol=1e-6)
    assert not np.allclose(fast, study.evaluate().heating.per_set_wall_temperature_K, rtol=1e-3)


def test_sobol_indices_rank_the_dominant_input():
    """SALib's RBD-FAST first-order indices on a known function y = 4 x0 + x1 (x uniform): S1 of x0
    is 16/17, of x1 1/17."""
    pytest.importorskip("SALib")
    import pandas as pd

    from rvw_framework.uncertainty.statistics import sobol_rows

    rng = np.random.default_rng(3)
    x = rng.random((4000, 2))
    frame = pd.DataFrame({"a": x[:, 0], "b": x[:, 1], "c_value": 4 * x[:, 0] + x[:, 1], "status": "ok"})
    rows = {r["input"]: r["sobol_s1"] for r in sobol_rows(frame, ["a", "b"], ["c"])}
    assert rows["a"] == pytest.approx(16 / 17, abs=0.05) and rows["b"] == pytest.approx(1 / 17, abs=0.05)

"""'Did you mean' hints: misspelt study keys, plugin names, options, kinds and design variables are
reported with the close correct name, in `rvw validate`, study loading and the CLI."""
from pathlib import Path

import pytest
from typer.testing import CliRunner

from rvw_framework.cli.main import app
from rvw_framework.errors import StudyError, UnknownComponent
from rvw_framework.evaluation.study import load_study
from rvw_framework.plugin.registry import get_registry
from rvw_framework.suggest import close_matches, did_you_mean

STUDIES = Path(__file__).resolve().parents[3] / "studies"

MISSPELT = """
seed: 1
atmosphere: {use: ussa1976}
vehicle:
  shape: {use: coons-rvw, crew_layout: "2+2", n_stream: 16, n_girth: 10}
aero: {use: buildup, blend_mach_lo: 2.0}
trajectory: {use: planar-3dof}
heating:
  stagnation: {use: tauber-stagnation}
  windward: {use: tauber-flatplate}
  leeward: {use: laminar-boundary-layer}
tps:
  material: {use: li900}
  layout: {use: five-parameter}
  thermal: {use: implicit-1d}
  initial_temperature: 300
mass: {use: statistical}
constraints:
  dynamic_pressure: {limit: 14000.0, aggregat: max}
design:
  alpha_dg: {fixed: 40}
optimiser: {use: paper-ga, generatons: 3}
optimizer: {}
"""


def test_close_matches_ranks_spelling_then_prefix():
    assert close_matches("generatons", ["generations", "pop_size", "offspring"]) == ["generations"]
    assert close_matches("tps", ["tps_material", "thermal", "shape"]) == ["tps_material"]
    assert did_you_mean("zzz", ["alpha", "beta"]) == ""
    assert did_you_mean("alpha_dg", ["alpha_deg", "beta"]) == " (did you mean 'alpha_deg'?)"


def test_study_loading_suggests_every_misspelt_key(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(MISSPELT)
    with pytest.raises(StudyError) as info:
        load_study(f)
    problems = dict(info.value.problems)
    assert "did you mean 'initial_temperature_K'?" in problems["tps.initial_temperature"]
    assert "did you mean 'aggregate'?" in problems["constraints.dynamic_pressure.aggregat"]
    assert "did you mean 'optimiser'?" in problems["optimizer"]
    assert "did you mean 'blend_mach_low'" in problems["aero.blend_mach_lo"]
    assert "did you mean 'tauber-flat-plate'" in problems["heating.windward.use"]
    assert "did you mean 'generations'?" in problems["optimiser.generatons"]
    assert "did you mean 'alpha_deg'?" in problems["design.alpha_dg"]


def test_heating_section_option_suggested(tmp_path):
    text = (STUDIES / "quick.yaml").read_text().replace("time_step_s: 10.0", "time_step: 10.0")
    f = tmp_path / "s.yaml"
    f.write_text(text)
    with pytest.raises(StudyError) as info:
        load_study(f)
    assert "did you mean 'time_step_s'?" in dict(info.value.problems)["heating.time_step"]


def test_registry_suggests_names_and_kinds():
    with pytest.raises(UnknownComponent, match=r"did you mean 'planar-3dof'"):
        get_registry().get("trajectory", "planar3dof")
    with pytest.raises(UnknownComponent, match=r"thickness_law \(tps.layout\)"):
        get_registry().list("tps")


def test_validate_cli_prints_suggestions(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(MISSPELT)
    r = CliRunner().invoke(app, ["validate", str(f)])
    assert r.exit_code == 2
    assert "did you mean 'optimiser'?" in r.output and "did you mean 'generations'?" in r.output


def test_evaluate_cli_suggests_design_variable():
    r = CliRunner().invoke(app, ["evaluate", str(STUDIES / "quick.yaml"), "--set", "alpha_dg=40"])
    assert r.exit_code == 2
    assert "did you mean 'alpha_deg'?" in r.output


def test_plugins_cli_suggests_kind():
    r = CliRunner().invoke(app, ["plugins", "--kind", "thermall"])
    assert r.exit_code == 2 and "did you mean 'thermal'?" in r.output

"""`rvw sweep`: a grid or Latin hypercube of designs, evaluated through a run (archive, workers),
tabulated and plotted; each row is exactly what `study.evaluate` gives for that design."""
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

import rvw_framework as rvw
from rvw_framework.cli.main import app
from rvw_framework.errors import RvwError
from rvw_framework.optimisation.sweep import grid_points, lhs_points, parse_vary

ROOT = Path(__file__).resolve().parents[3]
QUICK = ROOT / "studies" / "quick.yaml"


@pytest.fixture(scope="module")
def study():
    return rvw.load_study(QUICK)


def test_parse_vary(study):
    v = parse_vary("alpha_deg=35:42:8", study.design_space)
    assert v.name == "alpha_deg" and len(v.values) == 8 and v.values[0] == 35.0 and v.values[-1] == 42.0
    assert parse_vary("rn=0.1,0.2", study.design_space).values == (0.1, 0.2)
    with pytest.raises(RvwError, match="outside the variable's bounds"):
        parse_vary("alpha_deg=30:42:3", study.design_space)
    with pytest.raises(RvwError, match="not a free design variable"):
        parse_vary("nope=1:2:3", study.design_space)
    with pytest.raises(RvwError, match="lower:upper:count"):
        parse_vary("rn=0.1:0.2:2.5", study.design_space)


def test_grid_and_lhs_points(study):
    space = study.design_space
    varies = [parse_vary("alpha_deg=35:42:3", space), parse_vary("rn=0.1,0.3", space)]
    X = grid_points(varies, space, space.defaults())
    names = space.free_names
    assert X.shape == (6, len(names))
    assert sorted(set(X[:, names.index("alpha_deg")])) == [35.0, 38.5, 42.0]
    other = [i for i, n in enumerate(names) if n not in ("alpha_deg", "rn")]
    assert np.all(X[:, other] == space.to_vector(space.defaults())[other])
    L = lhs_points(varies, 10, space, space.defaults(), seed=1)
    a = L[:, names.index("alpha_deg")]
    # a Latin hypercube: one point in each of the 10 equal strata of [35, 42]
    assert sorted(np.floor((a - 35.0) / 0.7).astype(int)) == list(range(10))


def test_sweep_command_writes_table_archive_and_report(tmp_path, study):
    out = tmp_path / "sw"
    r = CliRunner().invoke(app, ["sweep", str(QUICK), "--vary", "alpha_deg=36:40:2", "--vary", "rn=0.1,0.3",
                                 "--out", str(out), "--workers", "1"])
    assert r.exit_code == 0, r.output
    table = pd.read_csv(out / "sweep.csv")
    assert len(table) == 4 and (out / "archive.sqlite").exists() and (out / "sweep.html").exists()
    row = table[(table.alpha_deg == 40.0) & (table.rn == 0.3)].iloc[0]
    ev = study.evaluate({"alpha_deg": 40.0, "rn": 0.3})
    assert row.mass_kg == ev.mass_kg
    c = ev.constraints["tps_outer_temperature"]
    assert row.tps_outer_temperature_peak == c.peak and row.tps_outer_temperature_value == c.value
    assert bool(row.feasible) == ev.feasible
    assert "tps_outer_temperature (peak)" in (out / "sweep.html").read_text()


def test_sweep_set_overrides_a_study_key(tmp_path):
    """`rvw sweep --set constraints.dynamic_pressure.limit=...`: the limit used is the one set."""
    out = tmp_path / "sw"
    r = CliRunner().invoke(app, ["sweep", str(QUICK), "--vary", "rn=0.1,0.3", "--out", str(out), "--workers", "1",
                                 "--no-report", "--set", "constraints.dynamic_pressure.limit=1000.0"])
    assert r.exit_code == 0, r.output
    table = pd.read_csv(out / "sweep.csv")
    assert len(table) == 2 and not table["feasible"].any()  # a 1 kPa limit no design meets
    # margin = (limit - value) / limit: the limit behind each row's margin is the one set
    limit = table["dynamic_pressure_value"] / (1.0 - table["dynamic_pressure_margin"])
    np.testing.assert_allclose(limit, 1000.0, rtol=1e-9)

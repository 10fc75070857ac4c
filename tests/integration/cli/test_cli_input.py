"""The CLI turns bad input into a message and a non-zero exit code, never a traceback or a wrong
'ok' (issue 15)."""
from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from rvw_framework.cli.main import app

ROOT = Path(__file__).resolve().parents[3]
QUICK = str(ROOT / "studies" / "quick.yaml")
runner = CliRunner()


@pytest.mark.parametrize("assignment", ["alpha_deg=1000000", "tps_knee_station=1e308", "alpha_deg=nan", "l1=inf"])
def test_evaluate_refuses_out_of_bounds_and_garbage(assignment):
    r = runner.invoke(app, ["evaluate", QUICK, "--set", assignment])
    assert r.exit_code == 2, r.output
    assert assignment.split("=")[0] in r.output and "status" not in r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)


def test_evaluate_out_of_bounds_on_request():
    r = runner.invoke(app, ["evaluate", QUICK, "--set", "alpha_deg=44", "--allow-out-of-bounds", "--json"])
    assert r.exit_code in (0, 3), r.output
    assert '"alpha_deg": 44.0' in r.output


def test_evaluate_design_file_syntax_error(tmp_path):
    d = tmp_path / "d.yaml"
    d.write_text("l1: [2.5\n")
    r = runner.invoke(app, ["evaluate", QUICK, "--design", str(d)])
    assert r.exit_code == 2 and "not valid YAML" in r.output


def test_validate_binary_file(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_bytes(bytes(range(256)))
    r = runner.invoke(app, ["validate", str(p)])
    assert r.exit_code == 2 and "binary" in r.output


def test_evaluate_warms_up_like_run(monkeypatch):
    """rvw evaluate compiles through the same two-process warm-up as rvw run (a first evaluation in
    a new environment compiled in one process, about 1.5 times as long), and then evaluates the
    asked design."""
    import rvw_framework.cli.main as cli_main

    warmed = []
    monkeypatch.setattr(cli_main, "warm_up_kernels", lambda s: warmed.append(s.name))
    r = runner.invoke(app, ["evaluate", QUICK, "--set", "alpha_deg=41", "--json"])
    assert r.exit_code in (0, 3), r.output
    assert warmed == ["quick"] and '"alpha_deg": 41.0' in r.output

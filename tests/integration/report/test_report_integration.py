"""The report of a small run: every section and image, sizes, the CLI, benchmarks, and rendering in
a real headless browser (Debian's chromium; skipped with a message where it is absent)."""
from __future__ import annotations

import base64
import re
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

from rvw_framework.report.design_report import write_design_report
from rvw_framework.report.run_report import write_run_report

CHROMIUM = Path("/usr/bin/chromium")
REPO = Path(__file__).resolve().parents[3]

RUN_SECTIONS = ["overview", "convergence", "variables", "shapes", "optimum-design", "optimum-flight",
                "optimum-surface", "optimum-constraints"]
RUN_IMAGES = ["mass_history", "variable_histories", "shape_gen000", "shape_gen007", "shape_gen013", "shape_gen020",
              "optimum_variables", "optimum_mass_breakdown", "optimum_shape", "optimum_altitude_velocity",
              "optimum_flight_histories", "optimum_tps_thickness", "optimum_max_wall_temperature_K",
              "optimum_max_inner_temperature_K", "optimum_constraints"]


@pytest.fixture(scope="module")
def run_report(toy_module, tmp_path_factory):
    """A 21-generation toy run and its report (the study re-evaluates designs analytically)."""
    d = toy_module.write_toy_run(tmp_path_factory.mktemp("runs") / "run", n_generations=21, pop=6)
    study = toy_module.ToyStudy()
    path = write_run_report(d, study=study, svg=False)   # SVG files: see the CLI test below
    return d, path, path.read_text(), study


def _images(html: str) -> dict[str, bytes]:
    return {name: base64.b64decode(b) for name, b in
            re.findall(r'<figure id="fig-([^"]+)"><img alt="[^"]*" src="data:image/png;base64,([^"]+)"', html)}


def test_run_report_has_every_section_and_image(run_report):
    d, path, html, study = run_report
    assert path == d / "report.html"
    for s in RUN_SECTIONS:
        assert f'<section id="{s}">' in html, s
    imgs = _images(html)
    assert sorted(imgs) == sorted(RUN_IMAGES)
    for name, png in imgs.items():
        assert png[:8] == b"\x89PNG\r\n\x1a\n", name
        assert (d / "report" / f"{name}.png").read_bytes() == png
    # the optimum's shape is drawn once (generation 20's best is the optimum here)
    assert "Best individual at generation 20 (the optimum)" in html and "shape_optimum" not in imgs


def test_run_report_numbers(run_report, toy_module):
    d, _, html, study = run_report
    from rvw_framework.report.run_data import read_run

    run = read_run(d)
    best = run.generations[-1].best_feasible_mass_kg
    assert f"{best:.5g}" in html                                     # best mass in the overview
    assert "<td>paper-ga</td>" in html and "<td>penalty</td>" in html
    # every constraint of the optimum listed with its limit
    for c in toy_module.CONSTRAINTS:
        assert f"<td>{c.name}</td>" in html and f"<td>{c.limit:.5g}</td>" in html
    # each distinct design evaluated once: 4 milestones (the last is the optimum)
    assert study.calls == 4


def test_run_report_is_small_and_offline(run_report):
    _, path, html, _ = run_report
    assert path.stat().st_size < 5e6                                 # "a few MB at most"
    assert not re.search(r'(src|href)="(https?:)?//', html)
    assert "<script" not in html


def test_design_report(toy_module, tmp_path):
    ev = toy_module.toy_evaluation({"b": 1.9})
    p = write_design_report(toy_module.ToyStudy(), ev, tmp_path / "d.html")
    html = p.read_text()
    for s in ("design-design", "design-flight", "design-surface", "design-constraints", "timing"):
        assert f'<section id="{s}">' in html
    assert len(_images(html)) == 9
    assert p.stat().st_size < 3e6


def test_failed_evaluation_is_reported_not_raised(toy_module, tmp_path):
    from rvw_framework import Evaluation

    ev = Evaluation(design={"a": 4.0}, status="failed: shape: cabin does not fit")
    html = write_design_report(toy_module.ToyStudy(), ev, tmp_path / "f.html").read_text()
    assert "failed: shape: cabin does not fit" in html
    assert "No flight to show" in html and "No surface maps" in html


def test_report_without_loadable_study_still_written(toy_module, tmp_path):
    """rvw report on a run whose study cannot be composed: history figures, and a note saying why
    nothing was re-evaluated."""
    from typer.testing import CliRunner

    from rvw_framework.cli.main import app

    d = toy_module.write_toy_run(tmp_path / "run", n_generations=5)
    res = CliRunner().invoke(app, ["report", str(d)])
    assert res.exit_code == 0, res.output
    html = (d / "report.html").read_text()
    assert "the run&#x27;s study could not be loaded" in html
    assert {"mass_history", "variable_histories"} <= set(_images(html))
    for name in ("mass_history", "variable_histories"):                # PNG and SVG files by default
        assert (d / "report" / f"{name}.png").exists()
        assert b"<svg" in (d / "report" / f"{name}.svg").read_bytes()[:500]
    assert "wrote" in res.output


def test_report_cli_missing_folder(tmp_path):
    from typer.testing import CliRunner

    from rvw_framework.cli.main import app

    res = CliRunner().invoke(app, ["report", str(tmp_path / "nope")])
    assert res.exit_code == 2
    assert "does not" in res.output and "exist" in res.output and "nope" in res.output


def test_benchmark_folder_report(toy_module, tmp_path):
    """A folder of runs (one per optimiser and seed): convergence figure and the comparison table."""
    bench = tmp_path / "bench"
    for opt, seeds in (("paper-ga", (1, 2, 3)), ("de", (1, 2))):
        for s in seeds:
            toy_module.write_toy_run(bench / "runs" / f"{opt}-penalty-seed{s}", n_generations=6, seed=s, optimiser=opt)
    from rvw_framework.optimisation.run_folder import RunFolder

    RunFolder(bench, "benchmark").record([])  # what `rvw benchmark` writes: a benchmark manifest
    path = write_run_report(bench)
    html = path.read_text()
    assert '<section id="benchmark">' in html and "benchmark_convergence" in _images(html)
    rows = re.findall(r"<tr><td>(paper-ga|de)</td><td>(\d+)</td><td>([\d.]+)</td>", html)
    assert {(r[0], r[1]) for r in rows} == {("paper-ga", "3"), ("de", "2")}
    from rvw_framework.report.run_data import read_run

    finals = [read_run(p).generations[-1].best_feasible_mass_kg for p in sorted((bench / "runs").glob("paper-ga-*"))]
    med = dict((r[0], float(r[2])) for r in rows)["paper-ga"]
    assert med == pytest.approx(float(np.median(finals)), rel=1e-4)


def _screenshot(html_path: Path, out: Path, width: int, height: int) -> None:
    with tempfile.TemporaryDirectory() as profile:
        subprocess.run(
            [str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={profile}", f"--screenshot={out}", f"--window-size={width},{height}",
             html_path.resolve().as_uri()],
            check=True, capture_output=True, timeout=120,
        )


@pytest.mark.skipif(not CHROMIUM.exists(),
                    reason="headless browser test needs Debian's chromium at /usr/bin/chromium "
                           "(apt-get install -y chromium); not installed here")
def test_report_renders_in_headless_chromium(run_report, tmp_path):
    from PIL import Image

    _, path, _, _ = run_report
    W, H = 1200, 2400
    shot = tmp_path / "shot.png"
    _screenshot(path, shot, W, H)
    img = Image.open(shot)
    assert img.size == (W, H)
    a = np.asarray(img.convert("RGB"), dtype=float)
    # the page was laid out: the report's blue header spans the top rows
    assert np.allclose(a[5, W // 2], [0x1F, 0x4E, 0x79], atol=3)
    # not blank below the header: text and lines (dark pixels) cover a real share of the page
    body = a[150:]
    assert (body.min(axis=-1) < 100).mean() > 0.005
    assert body.std() > 10.0
    # the embedded PNGs were decoded: the feasible-fraction bars of Fig. 19 (COLOURS["second"] at
    # alpha 0.8 on white) appear, a colour the HTML itself never uses
    bar = 0.8 * np.array([0xC5, 0x5A, 0x11]) + 0.2 * 255.0
    assert (np.abs(body - bar).max(axis=-1) < 12).sum() > 2000


@pytest.mark.slow
@pytest.mark.skipif(not (REPO / "studies" / "quick.yaml").exists(), reason="studies/quick.yaml not written yet")
def test_quick_study_evaluate_report(tmp_path):
    """rvw evaluate studies/quick.yaml --report: the real plugins, every section."""
    from typer.testing import CliRunner

    from rvw_framework.cli.main import app

    out = tmp_path / "quick.html"
    res = CliRunner().invoke(app, ["evaluate", str(REPO / "studies" / "quick.yaml"), "--report", str(out)])
    assert res.exit_code in (0, 3), res.output
    html = out.read_text()
    for s in ("design-design", "design-flight", "design-surface", "design-constraints"):
        assert f'<section id="{s}">' in html
    assert out.stat().st_size < 5e6
    assert f"report: {out}" in "".join(res.output.split("\n"))  # says where it wrote the file (issue 19)
    res = CliRunner().invoke(app, ["evaluate", str(REPO / "studies" / "quick.yaml"), "--report", str(out), "--json"])
    import json

    assert json.loads(res.stdout[res.stdout.index("{"):])["report"] == str(out)


@pytest.mark.slow
@pytest.mark.skipif(not (REPO / "studies" / "quick.yaml").exists(), reason="studies/quick.yaml not written yet")
def test_quick_study_run_report(tmp_path):
    """rvw run studies/quick.yaml then its report: every section, the figures re-evaluated with the real plugins."""
    import rvw_framework as rvw

    study = rvw.load_study(REPO / "studies" / "quick.yaml")
    rvw.run_study(study, out_dir=tmp_path / "run", workers=1)
    path = write_run_report(tmp_path / "run", svg=False)
    html = path.read_text()
    for s in RUN_SECTIONS:
        assert f'<section id="{s}">' in html, s
    imgs = _images(html)
    assert {"mass_history", "variable_histories", "optimum_altitude_velocity", "optimum_max_wall_temperature_K",
            "optimum_max_inner_temperature_K", "optimum_tps_thickness", "optimum_constraints"} <= set(imgs)
    assert sum(k.startswith("shape_") for k in imgs) >= 4
    assert path.stat().st_size < 5e6

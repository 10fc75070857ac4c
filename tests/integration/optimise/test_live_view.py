"""`rvw run --live`: RUN/live.html is rewritten after every generation of a small toy run (a
running page reloads itself; the last one says the run finished, stops reloading and links the
report), and the page renders in a headless browser."""
import importlib.util
import json
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from rvw_framework.cli.main import app
from rvw_framework.optimisation.run_folder import RunFolder

TOY = Path(__file__).resolve().parents[2] / "fixtures" / "optimise_toy.py"
CHROMIUM = Path("/usr/bin/chromium")


def _toy_config():
    spec = importlib.util.spec_from_file_location("optimise_toy_for_live", TOY)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.config()


@pytest.fixture(scope="module")
def live_run(tmp_path_factory):
    """A toy run with --live; every version of live.html as it was written, and the run folder."""
    tmp = tmp_path_factory.mktemp("live")
    study = tmp / "toy.yaml"
    study.write_text(yaml.safe_dump(_toy_config()))  # 9 generations (0..8)
    pages: list[str] = []
    original = RunFolder.write_text

    def recording(self, name, text):
        path = original(self, name, text)
        if name == "live.html":
            pages.append(path.read_text())  # what a browser reloading now would get
        return path

    mp = pytest.MonkeyPatch()
    mp.setattr(RunFolder, "write_text", recording)
    try:
        r = CliRunner().invoke(app, ["run", str(study), "--out", str(tmp / "run"), "--plugin", str(TOY),
                                     "--workers", "1", "--live", "--json"])
    finally:
        mp.undo()
    assert r.exit_code == 0, r.output
    return tmp / "run", pages, r


def test_page_is_rewritten_every_generation(live_run):
    run_dir, pages, r = live_run
    gens = [int(re.search(r'id="generation">(\d+)<', p).group(1)) for p in pages]
    assert gens == list(range(9)) + [8]  # one page per generation, then the finished one
    evals = [int(re.search(r'id="evaluations">(\d+)<', p).group(1)) for p in pages]
    assert evals[0] == 40 and evals[-1] == 40 + 8 * 20
    assert all('http-equiv="refresh"' in p and ": running</h1>" in p for p in pages[:-1])
    final = (run_dir / "live.html").read_text()
    assert final == pages[-1] and 'http-equiv="refresh"' not in final and ": finished</h1>" in final
    assert '<a href="report.html">' in final and (run_dir / "report.html").exists()
    best = json.loads((run_dir / "best.json").read_text())
    assert f"mass {best['mass_kg']:.2f} kg" in final  # the page shows the run's best design
    assert "live.html" in json.loads((run_dir / "manifest.json").read_text())["files"]
    assert "live view: file://" in r.output and "live.html" in r.output


def test_nothing_feasible_yet_shows_the_least_violating_design(tmp_path):
    from rvw_framework.evaluation.study import Study
    from rvw_framework.optimisation.driver import run_study
    from rvw_framework.optimisation.execution import registry_with

    cfg = _toy_config()
    cfg["constraints"]["dynamic_pressure"]["limit"] = 9.0e3  # q = 1e4 (1 + 2 x1) Pa: never met
    res = run_study(Study.from_config(cfg, registry=registry_with([str(TOY)])), out_dir=tmp_path / "r", live=True)
    page = (tmp_path / "r" / "live.html").read_text()
    assert not res.best_feasible
    assert "Least-violating design so far (nothing feasible yet)" in page and 'id="best">-<' in page
    assert f"mass {res.best_mass_kg:.2f} kg" in page and ": finished</h1>" in page
    assert "report.html" not in page  # no report was asked for: no dead link


@pytest.mark.skipif(not CHROMIUM.exists(),
                    reason="headless browser test needs Debian's chromium at /usr/bin/chromium "
                           "(apt-get install -y chromium); not installed here")
def test_live_page_renders_in_headless_chromium(live_run, tmp_path):
    from PIL import Image

    run_dir, _, _ = live_run
    shot, W, H = tmp_path / "live.png", 1000, 900
    subprocess.run([str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                    "--disable-background-networking", "--disable-component-update", "--disable-sync",
                    f"--user-data-dir={tmp_path / 'profile'}", f"--screenshot={shot}", f"--window-size={W},{H}",
                    (run_dir / "live.html").resolve().as_uri()], check=True, capture_output=True, timeout=120)
    a = np.asarray(Image.open(shot).convert("RGB"), dtype=float)
    assert a.shape == (H, W, 3)
    assert np.allclose(a[5, W // 2], [0x1F, 0x4E, 0x79], atol=3)  # the header was laid out
    # the SVG convergence line (#1f4e79, 2 px) was drawn inside the chart's light box
    body = a[150:]
    assert (np.abs(body - [0x1F, 0x4E, 0x79]).max(axis=-1) < 10).sum() > 300
    assert (body.min(axis=-1) < 100).mean() > 0.003  # text is on the page

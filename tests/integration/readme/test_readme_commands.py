"""Every example of the README is checked: the command synopsis against typer's options (both
ways), every `rvw ...` example parsed by the real command line with its study and files validated
(the quick ones run), and the Python, YAML and TOML blocks executed or validated."""
from __future__ import annotations

import re
import shlex
import tomllib
from pathlib import Path

import pytest
import typer
import yaml
from typer.testing import CliRunner

from rvw_framework.cli.main import app

ROOT = Path(__file__).resolve().parents[3]
README = (ROOT / "README.md").read_text()
COMMAND = typer.main.get_command(app)


def _block_after(heading: str, lang: str = "", n: int = 0) -> str:
    """The n-th fenced block (of language ``lang``) after ``heading``."""
    part = README.split(heading, 1)[1]
    blocks = re.findall(r"```" + re.escape(lang) + r"\n(.*?)```", part, re.S)
    return blocks[n]


def _synopsis() -> dict[str, str]:
    """command name -> its synopsis text (continuation lines joined) from the Command line block."""
    out: dict[str, str] = {}
    name = None
    for line in _block_after("## Command line").splitlines():
        text = line.split(" #", 1)[0]
        if text.startswith("rvw "):
            name = text.split()[1]
            out[name] = text
        elif name and text.strip().startswith("["):
            out[name] += " " + text
    return out


def _is_option(p) -> bool:
    return p.param_type_name == "option"  # typer vendors its own click: no isinstance on click's classes


def _options(cmd) -> set[str]:
    return {o for p in cmd.params if _is_option(p) for o in [*p.opts, *p.secondary_opts]} - {"--help"}


def test_synopsis_lists_every_command():
    assert set(_synopsis()) == set(COMMAND.commands)


@pytest.mark.parametrize("name", sorted(COMMAND.commands))
def test_synopsis_options_match_typer(name):
    """Every option in the README exists, and every option of the command is in the README."""
    text = _synopsis()[name]
    written = set(re.findall(r"(?<![\w-])(--[a-z][a-z-]*|-[a-zA-Z])\b", text))
    cmd = COMMAND.commands[name]
    assert written - _options(cmd) == set(), f"README lists options rvw {name} does not have"
    for p in cmd.params:
        if _is_option(p) and "--help" not in p.opts:
            assert set(p.opts) & written, f"rvw {name} {p.opts[0]} is not in the README's synopsis"


def _inline_commands() -> list[str]:
    found = re.findall(r"`(rvw [^`]+)`", README)
    for block in re.findall(r"```bash\n(.*?)```", README, re.S):  # the install-and-run block at the top
        found += [c.strip() for line in block.splitlines() for c in line.split("&&") if c.strip().startswith("rvw ")]
    return sorted({" ".join(c.split()) for c in found})


def _placeholder(cmd: str) -> bool:
    """Mentions such as `rvw plugins --kind ...` or `rvw run --workers 2` without a study."""
    parts = shlex.split(cmd)
    if any(re.fullmatch(r"[A-Z_]+(\.[a-z]+)?", a) for a in parts):  # STUDY, RUN_DIR, FILE.html: a pattern
        return True
    return "..." in cmd or (len(parts) >= 2 and parts[1] in ("run", "evaluate", "report", "sweep", "benchmark",
                                                              "export-shape", "validate", "montecarlo")
                            and (len(parts) == 2 or parts[2].startswith("-")))


def test_inline_examples_found():
    cmds = _inline_commands()
    assert len(cmds) >= 12 and any(c.startswith("rvw sweep") for c in cmds) and any("--live" in c for c in cmds)
    assert "rvw run studies/quick.yaml" in cmds  # the first command of the README


@pytest.mark.parametrize("cmd", _inline_commands())
def test_inline_example_parses_and_its_inputs_validate(cmd, tmp_path, monkeypatch):
    """Parsed by the real command (options, arguments, types); the study it names validates with
    the example's --set values, its design file loads; a run folder it names is only needed at run time."""
    from rvw_framework.evaluation.overrides import split_overrides
    from rvw_framework.evaluation.study import StudySpec, load_study

    args = shlex.split(cmd)[1:]
    if _placeholder(cmd):
        assert args[0] in COMMAND.commands  # a mention of the command, not an example to run
        return
    monkeypatch.chdir(ROOT)
    if args[0].startswith("-"):  # rvw --version
        r = CliRunner().invoke(app, args)
        assert r.exit_code == 0, r.output
        return
    sub = COMMAND.commands[args[0]]
    ctx = sub.make_context(args[0], list(args[1:]), resilient_parsing=False)  # raises on a bad option
    study = ctx.params.get("study")
    if study is not None:
        study_set, _ = split_overrides(ctx.params.get("set_"), allow_design=args[0] in ("evaluate", "export-shape"),
                                        sections=list(StudySpec.model_fields))
        s = load_study(study, overrides=study_set)
        assert s.design_space.names
        if ctx.params.get("design"):
            assert s.load_design(ctx.params["design"])
    if args[0] in ("plugins", "validate", "schema"):  # quick: run them for real
        r = CliRunner().invoke(app, args)
        assert r.exit_code == 0, r.output
    if args[0] == "export-shape" and "--fields" not in args:  # the shape alone: no evaluation
        out = tmp_path / Path(ctx.params["output"]).name
        r = CliRunner().invoke(app, [*args[:-1], str(out)] if args[-2] == "-o" else args)
        assert r.exit_code == 0, r.output
        assert out.stat().st_size > 1000


def test_python_block_runs(monkeypatch):
    monkeypatch.chdir(ROOT)
    ns: dict = {}
    exec(compile(_block_after("## Python", "python"), "README:Python", "exec"), ns)
    assert ns["ev"].status == "ok" and ns["ev"].mass_kg > 1000.0
    assert len(ns["ev"].flight.to_frame()) > 10 and ns["atm"] is not None


def test_constraints_yaml_block_validates():
    from rvw_framework.evaluation.study import Study

    cfg = yaml.safe_load((ROOT / "studies" / "quick.yaml").read_text())
    block = yaml.safe_load(_block_after("## Constraints and objectives", "yaml"))
    cfg.update(block)
    s = Study.from_config(cfg)
    by_name = {c.name: c for c in s.constraints}
    assert set(by_name) == {"dynamic_pressure", "tps_outer_temperature", "hot_panels", "range"}
    assert by_name["range"].bound == "lower"


def test_quantity_plugin_block_defines_a_working_quantity():
    ns: dict = {}
    exec(compile(_block_after("## Constraints and objectives", "python"), "README:quantity", "exec"), ns)
    comps = list(ns["rvw_quantities"]())
    assert comps[0].name.replace("-", "_") == "total_heat_load" and ns["TotalHeatLoad"].unit == "J/m^2"


def test_plugin_example_blocks(tmp_path, monkeypatch):
    """The heating plugin's module runs through the conformance suite; its pyproject has a build
    system and the entry point; the study snippet of the text selects the component."""
    import importlib

    from rvw_framework.plugin.testing import check_component

    (tmp_path / "my_heating.py").write_text(_block_after("## Writing a plugin", "python", 0))
    monkeypatch.syspath_prepend(str(tmp_path))  # a real module: the suite pickles the component
    mod = importlib.import_module("my_heating")
    passed = check_component("heating", mod.ChapmanStagnation())
    assert "check_protocol" in passed
    toml = tomllib.loads(_block_after("## Writing a plugin", "toml"))
    assert toml["build-system"]["build-backend"] == "setuptools.build_meta"
    assert toml["project"]["entry-points"]["rvw"] == {"my_heating": "my_heating"}
    assert "heating: {stagnation: {use: chapman-stagnation}}" in README

"""The per-user kernel cache (rvw_framework/kernel_cache.py): one folder per set of source bytes,
shared by installations at different paths, never by different sources."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from rvw_framework import kernel_cache
from rvw_framework.physics import radiative_equilibrium as re_mod

ROOT = Path(__file__).resolve().parents[3]


def _tree(base: Path, body: str = "x = 1\n") -> dict[str, Path]:
    for name in ("rvw_framework", "rvw_plugins"):
        (base / name / "sub").mkdir(parents=True)
        (base / name / "__init__.py").write_text("")
        (base / name / "sub" / "k.py").write_text(body)
    return {n: base / n for n in ("rvw_framework", "rvw_plugins")}


def test_key_follows_the_bytes_not_the_path(tmp_path):
    a, b = _tree(tmp_path / "a"), _tree(tmp_path / "b")
    assert kernel_cache.tree_key(a) == kernel_cache.tree_key(b)  # another clone of the same code
    (tmp_path / "b" / "rvw_plugins" / "sub" / "k.py").write_text("x = 2\n")
    assert kernel_cache.tree_key(a) != kernel_cache.tree_key(b)  # any file changed: another folder
    c = _tree(tmp_path / "c")
    (tmp_path / "c" / "rvw_framework" / "new.py").write_text("")
    assert kernel_cache.tree_key(a) != kernel_cache.tree_key(c)  # a file added
    (tmp_path / "a" / "rvw_framework" / "sub" / "__pycache__").mkdir()
    (tmp_path / "a" / "rvw_framework" / "sub" / "__pycache__" / "k.py").write_text("stale")
    assert kernel_cache.tree_key(a) == kernel_cache.tree_key(b | {"rvw_plugins": tmp_path / "a" / "rvw_plugins"})


def _locator():
    from numba.core import caching
    cls = caching.CacheImpl._locator_classes[0]
    assert cls.__name__ == "SharedCacheLocator"
    return cls


def test_rvw_kernels_cache_in_the_shared_folder(tmp_path, monkeypatch):
    from numba.core import config
    monkeypatch.setenv("RVW_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(config, "CACHE_DIR", "")
    loc = _locator()
    fn = re_mod._linear_equilibrium_kernel.py_func
    got = loc.from_function(fn, re_mod.__file__)
    assert Path(got.get_cache_path()) == tmp_path / "cache" / "numba" / kernel_cache.key() / "rvw_framework" / "physics"
    assert loc.from_function(test_key_follows_the_bytes_not_the_path, __file__) is None  # not rvw's code
    monkeypatch.setenv("RVW_SHARED_CACHE", "0")
    assert loc.from_function(fn, re_mod.__file__) is None
    monkeypatch.delenv("RVW_SHARED_CACHE")
    monkeypatch.setattr(config, "CACHE_DIR", str(tmp_path / "numba-own"))  # NUMBA_CACHE_DIR wins
    assert loc.from_function(fn, re_mod.__file__) is None


@pytest.mark.skipif(bool(os.environ.get("NUMBA_CACHE_DIR")), reason="NUMBA_CACHE_DIR chooses numba's own folder")
def test_every_loaded_rvw_kernel_uses_the_shared_folder():
    import importlib
    from numba.core.registry import CPUDispatcher
    for name in ("rvw_framework.physics.radiative_equilibrium", "rvw_plugins.trajectory.integrators",
                 "rvw_plugins.heating._bl_kernel", "rvw_plugins.tps._conduction"):
        mod = importlib.import_module(name)
        kernels = [v for v in vars(mod).values() if isinstance(v, CPUDispatcher) and v._cache is not None
                   and hasattr(v._cache, "_impl")]
        assert kernels, name
        assert {type(k._cache._impl._locator).__name__ for k in kernels} == {"SharedCacheLocator"}, name


def test_old_key_folders_are_pruned(tmp_path):
    numba_dir = tmp_path / "numba"
    for i in range(6):
        d = numba_dir / f"k{i}"
        d.mkdir(parents=True)
        os.utime(d, (1000 + i, 1000 + i))
    (numba_dir / "current").mkdir()
    kernel_cache._prune(numba_dir, "current")
    assert sorted(p.name for p in numba_dir.iterdir()) == ["current", "k3", "k4", "k5"]


CHILD = textwrap.dedent("""
    import numpy as np
    from numba.core import event
    from rvw_framework.physics.radiative_equilibrium import linear_radiative_equilibrium
    compiled = []
    class L(event.Listener):
        def on_start(self, ev): compiled.append(1)
        def on_end(self, ev): pass
    with event.install_listener("numba:compile", L()):
        t, q = linear_radiative_equilibrium(np.full((3, 4), 2e5), np.full((3, 4), -20.0), None, None, 0.85, 200.0, (3, 4))
    print(len(compiled), repr(float(t[0, 0])))
""")


def test_a_second_installation_loads_what_the_first_compiled(tmp_path):
    """Two copies of the sources at different paths (two clones or environments), one cache folder:
    the second compiles nothing and gets the same number."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for env in ("env1", "env2"):
        shutil.copytree(ROOT / "rvw_framework", tmp_path / env / "rvw_framework", ignore=ignore)
        shutil.copytree(ROOT / "plugins", tmp_path / env / "rvw_plugins", ignore=ignore)
    base = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "RVW_SHARED_CACHE")}
    out = []
    for env in ("env1", "env2"):
        run = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True, timeout=300,
                             cwd=tmp_path, env=dict(base, PYTHONPATH=str(tmp_path / env),
                                                    RVW_CACHE_DIR=str(tmp_path / "cache")))
        assert run.returncode == 0, run.stderr[-2000:]
        out.append(run.stdout.split())
    assert int(out[0][0]) >= 1 and int(out[1][0]) == 0
    assert out[0][1] == out[1][1]
    # T_w^4 eps sigma = q0 + s T_w at the root (eq. 4 with a linear flux)
    t = float(out[1][1])
    assert abs(0.85 * 5.670374419e-8 * t ** 4 - (2e5 - 20.0 * t)) < 1e-6 * 2e5


def test_use_marks_the_key_folder_as_recent(tmp_path, monkeypatch):
    """A process that uses a key folder touches it, so pruning removes the least recently used."""
    from numba.core import config
    monkeypatch.setenv("RVW_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(config, "CACHE_DIR", "")
    monkeypatch.setattr(kernel_cache, "_touched", False)
    folder = tmp_path / "cache" / "numba" / kernel_cache.key()
    folder.mkdir(parents=True)
    os.utime(folder, (1000, 1000))
    _locator().from_function(re_mod._linear_equilibrium_kernel.py_func, re_mod.__file__)
    assert folder.stat().st_mtime > 1e9

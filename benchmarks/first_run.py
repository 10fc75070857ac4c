"""A first run as a new user meets it (prints figures; never asserts).

    python benchmarks/first_run.py [--repeat N] [--keep DIR]

Clones this checkout's HEAD twice into a temporary folder, each with a fresh virtual environment
(``pip install -e .``, not timed), then times the whole command

    rvw run studies/quick.yaml --set optimiser.generations=2 --set optimiser.refine_evaluations=0

(200 evaluations, report included) in that new environment, in turn:

- *cold*: in the first clone, with an empty per-user kernel cache (``RVW_CACHE_DIR`` a new empty
  folder): a machine on which these sources were never compiled;
- *new environment*: in the second clone, with the cache the cold run just filled, as another
  clone or virtual environment of the same user finds it.

Each repeat uses a new empty cache, so a machine whose speed drifts slows both alike.
"""
from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SMALL = ["studies/quick.yaml", "--set", "optimiser.generations=2", "--set", "optimiser.refine_evaluations=0"]


def _install(base: Path, name: str) -> Path:
    """A clone of HEAD in ``base/name`` with its own venv; returns the venv's ``rvw``."""
    clone = base / name
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
    subprocess.run([sys.executable, "-m", "venv", str(clone / ".venv")], check=True)
    py = clone / ".venv" / "bin" / "python"
    subprocess.run([str(py), "-m", "pip", "install", "-q", "-e", str(clone)], check=True,
                   stdout=subprocess.DEVNULL)
    return clone / ".venv" / "bin" / "rvw"


def _timed(rvw: Path, clone: Path, cache: Path, out: Path) -> float:
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "RVW_SHARED_CACHE")}
    env["RVW_CACHE_DIR"] = str(cache)
    t0 = time.perf_counter()
    run = subprocess.run([str(rvw), "run", *SMALL, "--out", str(out)], cwd=clone, env=env,
                         capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if run.returncode != 0:
        raise SystemExit(f"rvw run failed ({run.returncode}):\n{run.stderr[-2000:]}")
    return wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--keep", default=None, help="build the clone here and keep it (default: a temporary folder)")
    args = ap.parse_args()
    base = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="rvw-first-run-"))
    base.mkdir(parents=True, exist_ok=True)
    try:
        t0 = time.perf_counter()
        envs = [_install(base, name) for name in ("clone1", "clone2")]
        print(f"two clones and installs: {time.perf_counter() - t0:.1f} s (not part of the figures)")
        cold, warm = [], []
        for k in range(args.repeat):
            cache = base / f"cache{k}"
            shutil.rmtree(cache, ignore_errors=True)
            cold.append(_timed(envs[0], envs[0].parents[2], cache, base / f"run_cold{k}"))
            warm.append(_timed(envs[1], envs[1].parents[2], cache, base / f"run_warm{k}"))
            print(f"repeat {k + 1}: cold {cold[-1]:.2f} s, new environment {warm[-1]:.2f} s")
        print(f"median of {args.repeat}: cold {statistics.median(cold):.2f} s, "
              f"new environment {statistics.median(warm):.2f} s")
    finally:
        if not args.keep:
            shutil.rmtree(base, ignore_errors=True)


if __name__ == "__main__":
    main()

"""Constraint handlings side by side: seed x handling -> feasible?, best mass, evaluations to first feasible.

Usage:
  python benchmarks/constraint_handling.py [STUDY.yaml] --handlings penalty:sum,native:max,deb:max
      [--seeds 1,2,3] [--budget 4100] [--workers 2] [--optimiser paper-ga] [--json OUT.json]

Each variant is ``handling:aggregate``; the aggregate (``sum``: eq. (10)'s element sum, ``max``: the
peak ratio; same feasible set) is applied to both temperature constraints. Runs go in parallel over
``--workers`` processes, each run evaluating serially (the figures are per-run wall times on a
possibly busy machine; prints, never asserts).
"""
from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TEMPERATURES = ("tps_outer_temperature", "tps_inner_temperature")


def main() -> None:
    from rvw_framework.evaluation.study import Study, load_study
    from rvw_framework.optimisation.archive import dumps
    from rvw_framework.benchmark.runner import run_benchmark

    ap = argparse.ArgumentParser()
    ap.add_argument("study", nargs="?", default=str(ROOT / "studies" / "paper.yaml"))
    ap.add_argument("--handlings", default="penalty:sum,native:max,deb:max")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--budget", type=int, default=4100)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--optimiser", default=None, help="default: the study's optimiser")
    ap.add_argument("--json", default=None)
    ap.add_argument("--out", default=None, help="folder for each variant's benchmark (default: a temporary one)")
    args = ap.parse_args()
    base = load_study(args.study)
    seeds = [int(s) for s in args.seeds.split(",")]
    rows = []
    tmp = tempfile.TemporaryDirectory()
    for variant in args.handlings.split(","):
        handling, _, aggregate = variant.partition(":")
        cfg = json.loads(json.dumps(base.config))
        for name in TEMPERATURES:
            if aggregate and name in cfg.get("constraints", {}):
                cfg["constraints"][name]["aggregate"] = aggregate
        if args.optimiser:
            cfg["optimiser"] = {"use": args.optimiser, "m_teo_kg": cfg["optimiser"].get("m_teo_kg", 1e5)}
        study = Study.from_config(cfg, source=args.study)
        t0 = time.perf_counter()

        def on_cell(cell, info, variant=variant):
            from rvw_framework.benchmark.measures import read_cell

            m = read_cell(info["run_dir"])
            row = {"variant": variant, "seed": m.seed, "feasible": m.best_feasible_objective is not None,
                   "best_mass_kg": m.best_feasible_objective, "evals_to_feasible": m.evals_to_first_feasible,
                   "n_evals": m.n_evals, "wall_time_s": round(float(info.get("wall_time_s") or 0.0), 1),
                   "least_violation": m.least_violation}
            rows.append(row)
            mass = "-" if row["best_mass_kg"] is None else f"{row['best_mass_kg']:.1f}"
            print(f"{variant:28s} seed {row['seed']}: feasible {row['feasible']!s:5s} best {mass:>8s} kg  "
                  f"first feasible @ {row['evals_to_feasible']}  least violation {row['least_violation']:.4f}  "
                  f"{row['n_evals']} evals  {row['wall_time_s']} s", flush=True)
            if args.json:  # as each run ends, so a long benchmark loses nothing when stopped
                Path(args.json).write_text(dumps(rows) + "\n")

        out = Path(args.out) / variant.replace(":", "-") if args.out else Path(tmp.name) / variant.replace(":", "-")
        run_benchmark(study, [cfg["optimiser"]["use"]], seeds, args.budget, out_dir=out, handlings=[handling],
                      workers=args.workers, on_cell=on_cell, report=False)
        print(f"  ({variant}: {time.perf_counter() - t0:.0f} s for {len(seeds)} seeds)", flush=True)


if __name__ == "__main__":
    main()

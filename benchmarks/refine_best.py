"""Local refinement of a run's best design: a compass search (Deb's rules) from the lightest feasible
design among the given ``best.json`` files, to establish a best-known optimum (prints; no assertions).

Usage: python benchmarks/refine_best.py STUDY.yaml RUN/best.json [RUN2/best.json ...]
           [--budget 1500] [--step 0.02] [--epsilon 0] [--epsilon-fraction 0.4] [--model-radii 0.5,1,2,4,8]
           [--workers 2] [--out DIR]

--epsilon: the compass's epsilon level (see plugins/optimisers/refinement.py); 0 is Deb's rules.
--model-radii: the model search step's radii, multiples of the step (default: none).
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path


def main() -> None:
    from rvw_framework.evaluation.study import Study, load_study
    from rvw_framework.optimisation.driver import run_study

    ap = argparse.ArgumentParser()
    ap.add_argument("study")
    ap.add_argument("best", nargs="+")
    ap.add_argument("--budget", type=int, default=1500)
    ap.add_argument("--step", type=float, default=0.02)
    ap.add_argument("--epsilon", type=float, default=0.0)
    ap.add_argument("--epsilon-fraction", type=float, default=0.4)
    ap.add_argument("--model-radii", default="", help="comma-separated multiples of the step (default: none)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    starts = [json.loads(Path(p).read_text()) for p in args.best]
    feasible = [b for b in starts if b.get("feasible")] or starts
    start = min(feasible, key=lambda b: b["mass_kg"])
    print(f"start: {start['mass_kg']:.2f} kg (feasible {start['feasible']}) from {len(starts)} runs")
    cfg = json.loads(json.dumps(load_study(args.study).config))
    cfg["optimiser"] = {"use": "compass-search", "constraint_handling": cfg["optimiser"].get("constraint_handling", "deb"),
                        "x0": start["design"], "max_evaluations": args.budget, "step": args.step,
                        "epsilon": args.epsilon, "epsilon_fraction": args.epsilon_fraction,
                        "model_radii": [float(r) for r in args.model_radii.split(",") if r.strip()]}
    study = Study.from_config(cfg, source=args.study)
    t0 = time.perf_counter()
    res = run_study(study, out_dir=args.out, workers=args.workers, write_files=args.out is not None)
    print(f"refined: {res.best_mass_kg:.2f} kg, feasible {res.best_feasible}, {res.n_evals} evaluations "
          f"({res.n_new} new), {time.perf_counter() - t0:.0f} s")
    for k, v in res.best["design"].items():
        print(f"  {k} = {v:.6g}")
    for k, c in res.best["constraints"].items():
        print(f"  {k}: {c['value']:.6g} {c.get('unit', '')} (limit {c['limit']:.6g}, margin {c['margin']:.5f})")


if __name__ == "__main__":
    main()

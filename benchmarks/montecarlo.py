"""Throughput of `rvw montecarlo` and the numbers behind its scaling to many workers.

    python benchmarks/montecarlo.py [--study studies/paper.yaml] [--samples 10000] [--backends 1,2,dask]
                                    [--out benchmarks/results/montecarlo.json]

Measures, for the paper study's Table 4 design with studies/dispersions/typical.yaml:
- samples/s of a run (archive written, no report) on 1 worker (in-process), 2 (process pool) and a
  local Dask cluster of 2 workers;
- the archive writer alone: rows/s of ``Archive.add_evaluation`` (one committed transaction per
  row, as ``rvw run``) and of ``add_evaluations`` with 64 rows per transaction (as ``rvw montecarlo``);
- the serialised size of a task (the design mapping with the sample's inputs) and of a result record
  (pickle, what the pool and Dask move);
- Dask's per-task overhead: a trivial function submitted 2,000 times to the local cluster.
It prints the machine's load average next to every figure (the machine is shared).
"""
from __future__ import annotations

import argparse
import json
import os
import pickle
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _load() -> float:
    return round(os.getloadavg()[0], 2)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--study", default=str(ROOT / "studies" / "paper.yaml"))
    ap.add_argument("--design", default=str(ROOT / "studies" / "designs" / "table4_optimum.yaml"))
    ap.add_argument("--dispersions", default=str(ROOT / "studies" / "dispersions" / "typical.yaml"))
    ap.add_argument("--samples", type=int, default=10000)
    ap.add_argument("--backends", default="1,2,dask")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "montecarlo.json"))
    args = ap.parse_args()

    import rvw_framework as rvw
    from rvw_framework.optimisation.archive import Archive
    from rvw_framework.optimisation.execution import evaluate_record
    from rvw_framework.uncertainty.montecarlo import (
        load_dispersions_file, run_montecarlo, sample_designs, with_dispersions,
    )

    study = with_dispersions(rvw.load_study(args.study), load_dispersions_file(args.dispersions), args.dispersions)
    design = study.load_design(args.design)
    out: dict = {"study": args.study, "samples": args.samples, "cpus": os.cpu_count(), "runs": []}
    tmp = Path(tempfile.mkdtemp(prefix="rvw-mc-bench-"))
    try:
        # serialisation and the archive writer, from real records
        full = study.design_space.complete(design)
        X = study.dispersions.sample(200, study.seed)
        designs = sample_designs(study, full, X)
        records = [evaluate_record(study, d) for d in designs[:50]]
        out["task_bytes"] = len(pickle.dumps(designs[0], protocol=pickle.HIGHEST_PROTOCOL))
        out["record_bytes"] = len(pickle.dumps(records[0], protocol=pickle.HIGHEST_PROTOCOL))
        arch = Archive(tmp / "insert.sqlite")
        n_rows = 2000
        t0 = time.perf_counter()
        for i in range(n_rows):
            arch.add_evaluation(0, i, [float(i)], {**records[i % len(records)], "design": designs[i % len(designs)]})
        dt = time.perf_counter() - t0
        arch.close()
        out["archive_rows_per_s"] = n_rows / dt
        arch = Archive(tmp / "insert_batched.sqlite")
        t0 = time.perf_counter()
        for start in range(0, n_rows, 64):  # as rvw montecarlo writes: 64 rows per transaction
            arch.add_evaluations([(0, i, [float(i)], {**records[i % len(records)], "design": designs[i % len(designs)]})
                                  for i in range(start, min(n_rows, start + 64))])
        out["archive_rows_per_s_batched_64"] = n_rows / (time.perf_counter() - t0)
        arch.close()
        out["archive_bytes_per_row"] = (tmp / "insert.sqlite").stat().st_size / n_rows
        out["archive_load"] = _load()
        print(f"task {out['task_bytes']} B, record {out['record_bytes']} B (pickle); archive {out['archive_rows_per_s']:.0f} "
              f"rows/s one per commit, {out['archive_rows_per_s_batched_64']:.0f} rows/s 64 per commit, {out['archive_bytes_per_row']:.0f} B/row (load {out['archive_load']})", flush=True)

        for b in args.backends.split(","):
            kw = {"dask": True, "workers": 2} if b == "dask" else {"workers": int(b)}
            load0 = _load()
            res = run_montecarlo(study, design, args.samples, out_dir=tmp / f"run-{b}", **kw)
            n_ok = sum(r["status"] == "ok" for r in res.records)
            row = {"backend": res.backend, "workers": res.workers, "samples": args.samples, "ok": n_ok,
                   "wall_time_s": res.wall_time_s, "samples_per_s": args.samples / res.wall_time_s,
                   "load_before": load0, "load_after": _load()}
            out["runs"].append(row)
            print(json.dumps(row), flush=True)

        if "dask" in args.backends:
            from distributed import Client, LocalCluster

            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
                    Client(cluster) as client:
                n = 2000
                client.gather(client.map(abs, range(100), pure=False))  # warm up
                t0 = time.perf_counter()
                client.gather(client.map(abs, range(n), pure=False))
                out["dask_overhead_ms_per_task"] = (time.perf_counter() - t0) / n * 1e3
                out["dask_overhead_load"] = _load()
            print(f"dask: {out['dask_overhead_ms_per_task']:.2f} ms per trivial task (load {out['dask_overhead_load']})")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    print(f"-> {args.out}")


if __name__ == "__main__":
    sys.exit(main())

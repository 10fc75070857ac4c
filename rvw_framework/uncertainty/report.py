"""The Monte Carlo outputs: the tidy CSV tables, the JSON summary and the self-contained HTML page
(histograms of every constraint with its limit, the convergence of the probabilities with N, the
rank sensitivities)."""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from rvw_framework.uncertainty.montecarlo import (  # noqa: F401 (constraint_limits: re-exported)
    constraint_limits, MC_CONVERGENCE, MC_JSON, MC_REPORT, MC_SENSITIVITY, MC_SUMMARY, MC_TABLE, MonteCarloResult,
)
from rvw_framework.uncertainty.statistics import (
    convergence_rows, sample_frame, sensitivity_rows, sobol_rows, summary_rows,
)


@dataclass
class MonteCarloAnalysis:
    """The tables of a run (pandas DataFrames) and the constraints' (name, limit, unit)."""

    samples: Any
    summary: Any
    convergence: Any
    sensitivity: Any
    sobol: Any
    constraints: list[tuple[str, float, str]]

    def estimate(self, constraint: str, statistic: str) -> tuple[float, float, float]:
        """(estimate, ci_low, ci_high) of one summary row."""
        row = self.summary[(self.summary["constraint"] == constraint) & (self.summary["statistic"] == statistic)]
        if not len(row):
            raise KeyError(f"no statistic {statistic!r} of {constraint!r}")
        r = row.iloc[0]
        return float(r["estimate"]), float(r["ci_low"]), float(r["ci_high"])


def analyse(result: MonteCarloResult, constraints: Sequence[tuple[str, float, str]], sobol: bool = True) -> MonteCarloAnalysis:
    import pandas as pd

    names = [c[0] for c in constraints]
    frame = sample_frame(result.records, result.X, result.columns, names)
    return MonteCarloAnalysis(
        samples=frame,
        summary=pd.DataFrame(summary_rows(frame, constraints)),
        convergence=pd.DataFrame(convergence_rows(frame, names)),
        sensitivity=pd.DataFrame(sensitivity_rows(frame, result.columns, names)),
        sobol=pd.DataFrame(sobol_rows(frame, result.columns, names) if sobol else []),
        constraints=list(constraints),
    )


def write_tables(run_dir: str | Path, analysis: MonteCarloAnalysis, result: MonteCarloResult) -> list[Path]:
    """The CSV tables and the JSON summary (listed in the folder's manifest)."""
    from rvw_framework.jsonsafe import json_safe
    from rvw_framework.optimisation.run_folder import RunFolder

    folder = RunFolder(run_dir, "montecarlo")
    out = []
    for name, frame in ((MC_TABLE, analysis.samples), (MC_SUMMARY, analysis.summary),
                        (MC_CONVERGENCE, analysis.convergence), (MC_SENSITIVITY, analysis.sensitivity)):
        out.append(folder.write_text(name, frame.to_csv(index=False)))
    doc = {"design": result.design, "method": result.method, "samples": len(result.records), "inputs": result.columns,
           "summary": analysis.summary.to_dict(orient="records"),
           "sensitivity": analysis.sensitivity.to_dict(orient="records"),
           "sobol": analysis.sobol.to_dict(orient="records") if len(analysis.sobol) else []}
    out.append(folder.write_text(MC_JSON, json.dumps(json_safe(doc), indent=1, allow_nan=False) + "\n"))
    return out


def write_report(run_dir: str | Path, analysis: MonteCarloAnalysis, result: MonteCarloResult, study: Any) -> Path:
    """The self-contained HTML page ``montecarlo.html``."""
    from rvw_framework.optimisation.run_folder import RunFolder
    from rvw_framework.report.html import HtmlReport
    from rvw_framework.report.style import new_figure

    run_dir = Path(run_dir)
    n = len(result.records)
    p, lo, hi = analysis.estimate("all", "p_meet_all")
    n_failed = int(analysis.estimate("all", "n_failed")[0])
    rep = HtmlReport(f"rvw montecarlo: {study.name}",
                     [f"{n} samples ({result.method}, seed {study.seed}) of one design; "
                      f"{len(result.columns)} dispersed inputs"], svg=False)
    rep.section("overview", "Overview")
    rep.cards([("samples", n), ("P(meet every constraint)", f"{p:.4f}"), ("95 % interval (Wilson)", f"[{lo:.4f}, {hi:.4f}]"),
               ("failed evaluations", n_failed)])
    if n_failed:
        rep.note(f"{n_failed} samples failed to evaluate; they count as violating every constraint.")
    rep.paragraph("Confidence intervals: Wilson score for probabilities, distribution-free order statistics for "
                  "quantiles (plain Monte Carlo intervals, conservative for Latin hypercube and Sobol samples).")
    rep.table(["input", "unit", "distribution"], study.dispersions.describe(), caption="dispersed inputs")
    rep.table(["variable", "value"], [[k, v] for k, v in result.design.items()], caption="the design (YAML units)")

    rep.section("constraints", "Constraints")
    rows = []
    for name, limit, unit in analysis.constraints:
        pv = analysis.estimate(name, "p_violation")
        try:
            q50, q99 = analysis.estimate(name, "q50"), analysis.estimate(name, "q99")
        except KeyError:
            q50 = q99 = (math.nan,) * 3
        rows.append([name, unit, limit, q50[0], q99[0], f"[{q99[1]:.5g}, {q99[2]:.5g}]", pv[0], f"[{pv[1]:.4f}, {pv[2]:.4f}]"])
    rep.table(["constraint", "unit", "limit", "median", "99th percentile", "its 95 % interval", "P(violation)",
               "its 95 % interval"], rows)
    ok = analysis.samples[analysis.samples["status"] == "ok"]
    for name, limit, unit in analysis.constraints:
        v = ok[f"{name}_value"].to_numpy()
        v = v[np.isfinite(v)]
        if not v.size:
            continue
        fig = new_figure(height_in=3.0)
        ax = fig.add_subplot()
        ax.hist(v, bins=min(60, max(10, int(np.sqrt(v.size)))), color="#1f4e79", alpha=0.8)
        ax.axvline(limit, color="#c62828", ls="--", lw=1.5, label="limit")
        ax.set_xlabel(f"{name} ({unit})")
        ax.set_ylabel("samples")
        ax.legend(fontsize=8)
        rep.figure(fig, f"hist_{name}", f"{name}: distribution over {v.size} samples; dashed: the limit")

    rep.section("convergence", "Convergence with N")
    conv = analysis.convergence
    fig = new_figure(height_in=3.6)
    ax = fig.add_subplot()
    for (cname, stat), g in conv[conv["statistic"].isin(["p_meet_all", "p_violation"])].groupby(["constraint", "statistic"], sort=False):
        label = "P(meet all)" if stat == "p_meet_all" else f"P({cname} violated)"
        line = ax.plot(g["n"], g["estimate"], marker="o", ms=3, label=label, lw=2 if stat == "p_meet_all" else 1)[0]
        ax.fill_between(g["n"], g["ci_low"], g["ci_high"], color=line.get_color(), alpha=0.15)
    ax.set_xscale("log")
    ax.set_xlabel("samples N")
    ax.set_ylabel("probability")
    ax.legend(fontsize=7)
    rep.figure(fig, "convergence", "estimates on the first N samples with their 95 % Wilson intervals")

    rep.section("sensitivity", "Sensitivities", "Spearman rank correlation of each constraint's value with each input "
                "(samples that evaluated); |rho| near 1: the input drives the constraint monotonically.")
    sens = analysis.sensitivity
    if len(sens):
        piv = sens.pivot_table(index="input", columns="constraint", values="spearman_rho", sort=False)
        rep.table(["input", *piv.columns], [[i, *row] for i, row in zip(piv.index, piv.to_numpy().tolist())])
    if len(analysis.sobol):
        piv = analysis.sobol.pivot_table(index="input", columns="constraint", values="sobol_s1", sort=False)
        rep.table(["input", *piv.columns], [[i, *row] for i, row in zip(piv.index, piv.to_numpy().tolist())],
                  caption="first-order Sobol indices (SALib RBD-FAST on the same samples)")
    folder = RunFolder(run_dir, "montecarlo")
    folder.check_writable([MC_REPORT])
    folder.record([MC_REPORT])
    return rep.write(run_dir / MC_REPORT)

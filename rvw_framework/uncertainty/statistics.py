"""Statistics of a Monte Carlo run: per constraint the distribution of its value, the probability of
violating it, the joint probability of meeting all, 95 % confidence intervals, the convergence of
each estimate with N, and rank sensitivities to every input.

Conventions:
- a constraint's *value* is its reported value, the peak for per-panel constraints (K for the TPS
  temperatures), in the quantity's unit; it is violated when its margin is negative;
- a sample that failed to evaluate (status not ok) meets no constraint: it counts as a violation
  of every constraint and of the joint event, and is left out of the quantiles and correlations
  (their count is reported);
- probabilities: the fraction of samples, with the Wilson score interval (exact coverage is close
  to nominal even at p near 0 or 1, unlike the normal interval);
- quantiles: the sample quantile (linear interpolation), with the distribution-free order-statistic
  interval: ranks l, u from the binomial(N, q) quantiles 0.025, 0.975 (coverage >= 95 %); NaN
  where N is too small for the ranks to exist (e.g. q = 0.99 needs N >= 300 or so);
- for Latin hypercube and Sobol samples these intervals are those of plain Monte Carlo, so they
  are conservative (stratification only narrows the error);
- sensitivities: Spearman's rank correlation (``scipy.stats.spearmanr``) of each constraint's value
  with each input over the samples that evaluated.
"""
from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

QUANTILES = (0.01, 0.05, 0.5, 0.95, 0.99)
Z95 = 1.959963984540054


def wilson_interval(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion k/n (95 % for the default z)."""
    if n <= 0:
        return (math.nan, math.nan)
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    # the ends are exact: no sample below (above) means the interval starts at 0 (ends at 1)
    return (0.0 if k == 0 else max(0.0, centre - half), 1.0 if k == n else min(1.0, centre + half))


def quantile_interval(sorted_values: np.ndarray, q: float, level: float = 0.95) -> tuple[float, float]:
    """Distribution-free interval of the q-quantile from the order statistics (NaN if N is too small)."""
    from scipy.stats import binom

    n = sorted_values.size
    if n == 0:
        return (math.nan, math.nan)
    a = (1.0 - level) / 2.0
    lo_rank = int(binom.ppf(a, n, q))  # P(B <= lo_rank - 1) < a: x_(lo_rank) (1-based) is below the quantile
    hi_rank = int(binom.ppf(1.0 - a, n, q)) + 1
    lo = float(sorted_values[lo_rank - 1]) if lo_rank >= 1 else math.nan
    hi = float(sorted_values[hi_rank - 1]) if hi_rank <= n else math.nan
    return (lo, hi)


def sample_frame(records: Sequence[Mapping[str, Any]], X: np.ndarray, columns: Sequence[str],
                 constraint_names: Sequence[str]) -> Any:
    """The tidy sample table: one row per sample: index, the inputs, each constraint's value (peak for
    per-panel ones), margin and met, all_met, mass_kg, status."""
    import pandas as pd

    data: dict[str, Any] = {"sample": np.arange(len(records))}
    for j, c in enumerate(columns):
        data[c] = X[:, j]
    ok = np.array([r.get("status") == "ok" for r in records], dtype=bool)
    all_met = ok.copy()
    for name in constraint_names:
        v = np.full(len(records), np.nan)
        m = np.full(len(records), np.nan)
        for i, r in enumerate(records):
            c = (r.get("constraints") or {}).get(name)
            if c is None:
                continue
            peak = c.get("peak")
            val = peak if peak is not None else c.get("value")
            v[i] = np.nan if val is None else float(val)
            m[i] = np.nan if c.get("margin") is None else float(c["margin"])
        met = ok & np.isfinite(m) & (m >= 0.0)
        data[f"{name}_value"] = v
        data[f"{name}_margin"] = m
        data[f"{name}_met"] = met
        all_met &= met
    data["all_met"] = all_met
    data["mass_kg"] = [r.get("mass_kg", np.nan) for r in records]
    data["status"] = [r.get("status", "") for r in records]
    return pd.DataFrame(data)


def summary_rows(frame: Any, constraints: Sequence[tuple[str, float, str]]) -> list[dict[str, Any]]:
    """Tidy summary: (constraint, statistic, estimate, ci_low, ci_high, n, unit) rows.

    constraints: (name, limit, unit) of each. Statistics: mean, std, q01 ... q99 (over samples that
    evaluated), p_violation (over all samples); the row ``all`` / ``p_meet_all``."""
    n = len(frame)
    ok = (frame["status"] == "ok").to_numpy()
    rows: list[dict[str, Any]] = []
    for name, limit, unit in constraints:
        v = frame[f"{name}_value"].to_numpy()[ok]
        v = np.sort(v[np.isfinite(v)])
        if v.size:
            m = float(np.mean(v))
            s = float(np.std(v, ddof=1)) if v.size > 1 else math.nan
            half = Z95 * s / math.sqrt(v.size) if v.size > 1 else math.nan
            rows.append(dict(constraint=name, statistic="mean", estimate=m, ci_low=m - half, ci_high=m + half, n=int(v.size), unit=unit))
            rows.append(dict(constraint=name, statistic="std", estimate=s, ci_low=math.nan, ci_high=math.nan, n=int(v.size), unit=unit))
            for q in QUANTILES:
                lo, hi = quantile_interval(v, q)
                rows.append(dict(constraint=name, statistic=f"q{round(q * 100):02d}", estimate=float(np.quantile(v, q)),
                                 ci_low=lo, ci_high=hi, n=int(v.size), unit=unit))
        k = int(n - frame[f"{name}_met"].sum())
        lo, hi = wilson_interval(k, n)
        rows.append(dict(constraint=name, statistic="p_violation", estimate=k / n if n else math.nan, ci_low=lo,
                         ci_high=hi, n=n, unit="-"))
        rows.append(dict(constraint=name, statistic="limit", estimate=float(limit), ci_low=math.nan, ci_high=math.nan,
                         n=n, unit=unit))
    k = int(frame["all_met"].sum())
    lo, hi = wilson_interval(k, n)
    rows.append(dict(constraint="all", statistic="p_meet_all", estimate=k / n if n else math.nan, ci_low=lo, ci_high=hi,
                     n=n, unit="-"))
    rows.append(dict(constraint="all", statistic="n_failed", estimate=float(n - int(ok.sum())), ci_low=math.nan,
                     ci_high=math.nan, n=n, unit="-"))
    return rows


def convergence_steps(n: int) -> list[int]:
    """Growing sample sizes 10, 20, 50, 100, 200, ... up to n (n itself last)."""
    steps, base = [], 10
    while base < n:
        for m in (1, 2, 5):
            if base * m < n:
                steps.append(base * m)
        base *= 10
    return sorted(set(s for s in steps if s >= 1)) + [n]


def convergence_rows(frame: Any, names: Sequence[str], quantile: float = 0.99) -> list[dict[str, Any]]:
    """Estimates on the first N samples for growing N: p_violation of each constraint, p_meet_all
    (Wilson intervals) and the ``quantile`` of each constraint's value (order-statistic interval)."""
    rows: list[dict[str, Any]] = []
    ok_all = (frame["status"] == "ok").to_numpy()
    for n in convergence_steps(len(frame)):
        head = frame.iloc[:n]
        k = int(head["all_met"].sum())
        lo, hi = wilson_interval(k, n)
        rows.append(dict(n=n, constraint="all", statistic="p_meet_all", estimate=k / n, ci_low=lo, ci_high=hi))
        for name in names:
            k = int(n - head[f"{name}_met"].sum())
            lo, hi = wilson_interval(k, n)
            rows.append(dict(n=n, constraint=name, statistic="p_violation", estimate=k / n, ci_low=lo, ci_high=hi))
            v = head[f"{name}_value"].to_numpy()[ok_all[:n]]
            v = np.sort(v[np.isfinite(v)])
            if v.size:
                lo, hi = quantile_interval(v, quantile)
                rows.append(dict(n=n, constraint=name, statistic=f"q{round(quantile * 100):02d}",
                                 estimate=float(np.quantile(v, quantile)), ci_low=lo, ci_high=hi))
    return rows


def sensitivity_rows(frame: Any, columns: Sequence[str], names: Sequence[str]) -> list[dict[str, Any]]:
    """Spearman rank correlation (and its p-value) of each constraint's value with each input."""
    from scipy.stats import spearmanr

    ok = (frame["status"] == "ok").to_numpy()
    rows = []
    for name in names:
        y = frame[f"{name}_value"].to_numpy()
        keep = ok & np.isfinite(y)
        for c in columns:
            x = frame[c].to_numpy()
            if keep.sum() < 3 or np.ptp(x[keep]) == 0 or np.ptp(y[keep]) == 0:
                rho, p = math.nan, math.nan
            else:
                res = spearmanr(x[keep], y[keep])
                rho, p = float(res.statistic), float(res.pvalue)
            rows.append(dict(constraint=name, input=c, spearman_rho=rho, p_value=p, n=int(keep.sum())))
    return rows


def sobol_rows(frame: Any, columns: Sequence[str], names: Sequence[str]) -> list[dict[str, Any]]:
    """First-order Sobol indices per (constraint, input) from the given samples, by SALib's
    model-free estimator on a given sample (``SALib.analyze.rbd_fast``, which needs no special
    sampling design). Empty when SALib is not installed (``pip install 'rvw[sensitivity]'``)."""
    try:
        from SALib.analyze import rbd_fast
    except ImportError:
        return []
    ok = (frame["status"] == "ok").to_numpy()
    X = frame[list(columns)].to_numpy()[ok]
    if X.shape[0] < 50:
        return []
    bounds = [[float(X[:, j].min()), float(X[:, j].max())] for j in range(X.shape[1])]
    problem = {"num_vars": len(columns), "names": list(columns), "bounds": bounds}
    rows = []
    for name in names:
        y = frame[f"{name}_value"].to_numpy()[ok]
        if not np.all(np.isfinite(y)) or np.ptp(y) == 0:
            continue
        res = rbd_fast.analyze(problem, X, y, print_to_console=False, seed=1)
        for c, s1, conf in zip(columns, res["S1"], res["S1_conf"]):
            rows.append(dict(constraint=name, input=c, sobol_s1=float(s1), s1_conf=float(conf), n=int(X.shape[0])))
    return rows

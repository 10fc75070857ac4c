"""Optimiser benchmarks: optimisers x constraint handlings x seeds at an equal evaluation budget.

Modules: :mod:`~rvw_framework.benchmark.runner` (cells, resume, parallel runs),
:mod:`~rvw_framework.benchmark.measures` (per-cell measures read from each cell's archive),
:mod:`~rvw_framework.benchmark.statistics` (bands, fixed-target ECDF, rank tests with Holm
correction), :mod:`~rvw_framework.benchmark.analysis` (the tidy table, summaries, verdicts) and
:mod:`~rvw_framework.benchmark.report` (the self-contained HTML page).
"""

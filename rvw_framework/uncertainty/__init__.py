"""Uncertainty: declared dispersions of a design's inputs, their Monte Carlo propagation through the
pipeline, and the statistics of the constraints (see ``docs/uncertainty.md``).

- :mod:`~rvw_framework.uncertainty.dispersions`: the ``dispersions:`` study section, distributions,
  sampling (Monte Carlo, Latin hypercube, Sobol);
- :mod:`~rvw_framework.uncertainty.perturbation`: the perturbation of one sample, applied inside the
  pipeline as wrappers of component results;
- :mod:`~rvw_framework.uncertainty.montecarlo`: ``rvw montecarlo`` (archive, backends, resume);
- :mod:`~rvw_framework.uncertainty.statistics`: probabilities, quantiles, confidence intervals,
  convergence and rank sensitivities;
- :mod:`~rvw_framework.uncertainty.report`: the HTML page.
"""

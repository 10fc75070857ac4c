"""The ``dispersions:`` study section: which inputs are uncertain, their distributions, the sampling.

::

    dispersions:
      method: lhs                 # mc (default) | lhs | sobol: how rvw montecarlo samples (--method wins)
      crn_samples: 16             # the fixed common-random-number sample of the reliability quantities
      inputs:
        stagnation_heating_factor: {distribution: lognormal, mu: 0.0, sigma: 0.2}
        density_factor: {distribution: normal, mean: 1.0, std: 0.05,
                         altitude_knots_m: [0.0, 40000.0, 80000.0, 120000.0]}   # one factor per knot
        entry_flight_path_angle_offset_deg: {distribution: normal, mean: 0.0, std: 0.05}
        entry_velocity_offset_m_s: {distribution: uniform, lower: -20.0, upper: 20.0}
        mass_factor: {distribution: truncnormal, mean: 1.0, std: 0.03, lower: 0.95, upper: 1.1}

Inputs (:data:`INPUTS`): factors (1 = nominal) on the density, CL, CD, each heating region's flux,
the total mass and the TPS conductivity; additive offsets on the entry flight-path angle (degrees at
this edge, radians inside) and the entry velocity (m/s). Distributions: ``normal`` (mean, std),
``uniform`` (lower, upper), ``lognormal`` (mu, sigma of ln X; median e^mu), ``truncnormal`` (mean,
std and lower and/or upper: the normal restricted to [lower, upper]). A factor must stay positive:
a normal factor needs mean/std >= 6 (P(factor <= 0) < 1e-9), else use lognormal or truncnormal.

``density_factor`` with ``altitude_knots_m`` is a smooth altitude profile: an independent draw of
the distribution at every knot, linear in altitude between knots and constant outside, so the
density error can differ between the upper atmosphere (peak heating) and the lower (loads,
touchdown). Its sample columns are ``density_factor@<altitude>m``.

Sampling (:meth:`Dispersions.sample`): unit-hypercube points by Monte Carlo, Latin hypercube or
scrambled Sobol (``scipy.stats.qmc``), seeded by the study's seed, mapped through each
distribution's inverse CDF. Monte Carlo row i depends on (seed, i) only, and the first n Sobol
points do not depend on N, so both extend a run; a Latin hypercube is a design of its N points.
The samples are drawn once in the driving process and sent to workers as numbers, so every backend
evaluates bit-identical inputs.
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from rvw_framework.errors import short_repr
from rvw_framework.uncertainty.perturbation import Perturbation

#: input name -> (unit at the YAML edge, kind "factor" | "offset", what it perturbs)
INPUTS: dict[str, tuple[str, str, str]] = {
    "density_factor": ("-", "factor", "atmosphere density (constant, or per altitude knot with altitude_knots_m)"),
    "cl_factor": ("-", "factor", "lift coefficient CL along the whole flight"),
    "cd_factor": ("-", "factor", "drag coefficient CD along the whole flight"),
    "stagnation_heating_factor": ("-", "factor", "convective heat flux of the stagnation region"),
    "windward_heating_factor": ("-", "factor", "convective heat flux of the windward region"),
    "leeward_heating_factor": ("-", "factor", "convective heat flux of the leeward region"),
    "entry_flight_path_angle_offset_deg": ("deg", "offset", "added to the entry flight-path angle gamma0"),
    "entry_velocity_offset_m_s": ("m/s", "offset", "added to the trajectory's entry velocity"),
    "mass_factor": ("-", "factor", "total vehicle mass (every item; canopies keep their nominal size)"),
    "conductivity_factor": ("-", "factor", "thermal conductivity k(T) of the conducted TPS materials"),
}

#: distribution -> its parameters (required, optional)
DISTRIBUTIONS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "normal": (("mean", "std"), ()),
    "uniform": (("lower", "upper"), ()),
    "lognormal": (("mu", "sigma"), ()),
    "truncnormal": (("mean", "std"), ("lower", "upper")),
}
METHODS = ("mc", "lhs", "sobol")
#: a normal factor must have mean/std at least this (P(factor <= 0) = Phi(-6) ~ 1e-9)
MIN_NORMAL_FACTOR_Z = 6.0
#: the smallest probability a truncation must keep
MIN_TRUNCATED_MASS = 1e-12


def did_you_mean(name: str, choices: Sequence[str]) -> str:
    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    return f"did you mean {close[0]!r}? " if close else ""


@dataclass(frozen=True)
class Distribution:
    """One validated distribution (YAML units of its input) with its inverse CDF."""

    kind: str
    params: Mapping[str, float]

    def frozen(self) -> Any:
        from scipy import stats

        p = self.params
        if self.kind == "normal":
            return stats.norm(loc=p["mean"], scale=p["std"])
        if self.kind == "uniform":
            return stats.uniform(loc=p["lower"], scale=p["upper"] - p["lower"])
        if self.kind == "lognormal":
            return stats.lognorm(s=p["sigma"], scale=math.exp(p["mu"]))
        lo, hi = p.get("lower", -math.inf), p.get("upper", math.inf)
        return stats.truncnorm(a=(lo - p["mean"]) / p["std"], b=(hi - p["mean"]) / p["std"], loc=p["mean"], scale=p["std"])

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The inverse CDF at u in (0, 1) (clipped 1e-15 from the ends so no draw is infinite)."""
        return np.asarray(self.frozen().ppf(np.clip(u, 1e-15, 1.0 - 1e-15)), dtype=float)

    def describe(self) -> str:
        return self.kind + "(" + ", ".join(f"{k}={v:g}" for k, v in self.params.items()) + ")"


@dataclass(frozen=True)
class DispersedInput:
    """One declared input: its name, distribution and (density only) the altitude knots (m)."""

    name: str
    distribution: Distribution
    altitude_knots_m: tuple[float, ...] | None = None

    @property
    def columns(self) -> list[str]:
        """The sample columns: one, or one per altitude knot."""
        if self.altitude_knots_m is None:
            return [self.name]
        return [f"{self.name}@{k:g}m" for k in self.altitude_knots_m]


@dataclass(frozen=True)
class Dispersions:
    """The validated ``dispersions:`` section (see the module)."""

    inputs: tuple[DispersedInput, ...]
    method: str = "mc"
    crn_samples: int = 16

    @property
    def columns(self) -> list[str]:
        return [c for i in self.inputs for c in i.columns]

    def unit_sample(self, n: int, seed: int, method: str | None = None) -> np.ndarray:
        """(n, d) points in the unit hypercube (see the module for what depends on what)."""
        from scipy.stats import qmc

        method = method or self.method
        d = len(self.columns)
        if method == "mc":
            rows = [np.random.default_rng(np.random.SeedSequence([int(seed), 0x6D63, i])).random(d) for i in range(n)]
            return np.array(rows, dtype=float).reshape(n, d)
        if method == "lhs":
            return qmc.LatinHypercube(d=d, seed=np.random.default_rng([int(seed), 0x6C68])).random(n)
        if method == "sobol":
            import warnings

            with warnings.catch_warnings():  # N not a power of 2: the balance is approximate, still valid
                warnings.simplefilter("ignore", UserWarning)
                return qmc.Sobol(d=d, scramble=True, seed=np.random.default_rng([int(seed), 0x736F])).random(n)
        raise ValueError(f"sampling method {method!r} is not allowed: {', '.join(METHODS)}")

    def sample(self, n: int, seed: int, method: str | None = None) -> np.ndarray:
        """(n, d) input values in YAML units, columns :attr:`columns`."""
        u = self.unit_sample(n, seed, method)
        out = np.empty_like(u)
        j = 0
        for inp in self.inputs:
            k = len(inp.columns)
            out[:, j:j + k] = inp.distribution.ppf(u[:, j:j + k])
            j += k
        return out

    def perturbation(self, values: Mapping[str, float]) -> Perturbation:
        """The SI perturbation of one sample row ``{column: value}`` (YAML units)."""
        kw: dict[str, Any] = {}
        for inp in self.inputs:
            if inp.name == "density_factor":
                if inp.altitude_knots_m is None:
                    kw["density_knots_m"], kw["density_knot_factors"] = (0.0,), (float(values[inp.name]),)
                else:
                    kw["density_knots_m"] = inp.altitude_knots_m
                    kw["density_knot_factors"] = tuple(float(values[c]) for c in inp.columns)
            elif inp.name == "entry_flight_path_angle_offset_deg":
                kw["flight_path_angle_offset_rad"] = math.radians(float(values[inp.name]))
            elif inp.name == "entry_velocity_offset_m_s":
                kw["velocity_offset_m_s"] = float(values[inp.name])
            else:
                kw[inp.name] = float(values[inp.name])
        return Perturbation(**kw)

    def describe(self) -> list[tuple[str, str, str]]:
        """(input, unit, distribution) rows for reports."""
        return [(i.name + (f" at {len(i.altitude_knots_m)} knots" if i.altitude_knots_m else ""),
                 INPUTS[i.name][0], i.distribution.describe()) for i in self.inputs]


# --------------------------------------------------------------------------------------------
# Validation: every problem with its YAML path, the value and what is allowed
# --------------------------------------------------------------------------------------------
def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _check_distribution(name: str, raw: Any, path: str, problems: list[tuple[str, str]]) -> Distribution | None:
    if not isinstance(raw, Mapping):
        problems.append((path, f"value {short_repr(raw)} is not allowed: a mapping such as "
                               "{distribution: normal, mean: 1.0, std: 0.05}"))
        return None
    kind = raw.get("distribution")
    if kind not in DISTRIBUTIONS:
        hint = did_you_mean(str(kind), list(DISTRIBUTIONS)) if isinstance(kind, str) else ""
        problems.append((f"{path}.distribution", f"{short_repr(kind)} is not allowed: {hint}one of "
                                                 f"{', '.join(DISTRIBUTIONS)}"))
        return None
    required, optional = DISTRIBUTIONS[kind]
    allowed = set(required) | set(optional) | {"distribution"} | ({"altitude_knots_m"} if name == "density_factor" else set())
    n_before = len(problems)
    for key in raw:
        if key not in allowed:
            problems.append((f"{path}.{key}", f"unknown key for a {kind} distribution of {name}; "
                                              f"{did_you_mean(str(key), sorted(allowed))}allowed: {', '.join(sorted(allowed))}"))
    params: dict[str, float] = {}
    for key in required + optional:
        if key not in raw:
            if key in required:
                problems.append((f"{path}.{key}", f"required for a {kind} distribution"))
            continue
        if not _number(raw[key]):
            problems.append((f"{path}.{key}", f"value {short_repr(raw[key])} is not allowed: a finite number"))
            continue
        params[key] = float(raw[key])
    if len(problems) > n_before:
        return None
    unit, kind_of_input, _ = INPUTS[name]
    factor = kind_of_input == "factor"
    for key in ("std", "sigma"):
        if key in params and not params[key] > 0:
            problems.append((f"{path}.{key}", f"{params[key]:g} is not allowed: a positive standard deviation"
                                              + (" (of ln X)" if key == "sigma" else "" if unit == "-" else f" in {unit}")))
    if len(problems) > n_before:
        return None
    if kind == "uniform":
        if not params["lower"] < params["upper"]:
            problems.append((f"{path}.upper", f"{params['upper']:g} is not allowed: greater than lower ({params['lower']:g})"))
        elif factor and not params["lower"] > 0:
            problems.append((f"{path}.lower", f"{params['lower']:g} is not allowed: a factor must stay positive (lower > 0)"))
    elif kind == "truncnormal":
        from scipy.stats import norm

        lo, hi = params.get("lower", -math.inf), params.get("upper", math.inf)
        if "lower" not in params and "upper" not in params:
            problems.append((path, "a truncnormal needs lower and/or upper (else use normal)"))
        elif not lo < hi:
            problems.append((f"{path}.upper", f"{hi:g} is not allowed: greater than lower ({lo:g}); the truncation "
                                              "leaves nothing"))
        else:
            mass = float(norm.cdf((hi - params["mean"]) / params["std"]) - norm.cdf((lo - params["mean"]) / params["std"]))
            if not mass > MIN_TRUNCATED_MASS:
                problems.append((path, f"the truncation [{lo:g}, {hi:g}] leaves nothing of normal(mean={params['mean']:g}, "
                                       f"std={params['std']:g}): probability {mass:.3g} inside; move the bounds "
                                       "towards the mean"))
            elif factor and not lo > 0:
                problems.append((f"{path}.lower", f"{short_repr(params.get('lower'))} is not allowed: a factor must stay "
                                                  "positive (give lower > 0)"))
    elif kind == "normal" and factor and not params["mean"] >= MIN_NORMAL_FACTOR_Z * params["std"]:
        problems.append((f"{path}.std", f"{params['std']:g} is not allowed for a normal factor of mean {params['mean']:g}: "
                                        f"the factor must stay positive (mean/std >= {MIN_NORMAL_FACTOR_Z:g}); use "
                                        "lognormal, or truncnormal with lower > 0"))
    if len(problems) > n_before:
        return None
    return Distribution(kind, params)


def build_dispersions(raw: Any, path: str = "dispersions") -> tuple[Dispersions | None, list[tuple[str, str]]]:
    """Validate the raw section: (Dispersions or None, problems as (YAML path, message))."""
    problems: list[tuple[str, str]] = []
    if raw is None:
        return None, problems
    if not isinstance(raw, Mapping):
        return None, [(path, f"value {short_repr(raw)} is not allowed: a mapping with 'inputs' (and optionally "
                             "'method', 'crn_samples')")]
    for key in raw:
        if key not in ("inputs", "method", "crn_samples"):
            problems.append((f"{path}.{key}", f"unknown key; {did_you_mean(str(key), ['inputs', 'method', 'crn_samples'])}"
                                              "allowed: inputs, method, crn_samples"))
    method = raw.get("method", "mc")
    if method not in METHODS:
        problems.append((f"{path}.method", f"{short_repr(method)} is not allowed: one of {', '.join(METHODS)}"))
    crn = raw.get("crn_samples", 16)
    if not (isinstance(crn, int) and not isinstance(crn, bool) and 2 <= crn <= 10000):
        problems.append((f"{path}.crn_samples", f"{short_repr(crn)} is not allowed: an integer in [2, 10000]"))
    inputs_raw = raw.get("inputs")
    if not isinstance(inputs_raw, Mapping) or not inputs_raw:
        problems.append((f"{path}.inputs", f"value {short_repr(inputs_raw)} is not allowed: a mapping of input name -> "
                                           f"distribution; inputs: {', '.join(INPUTS)}"))
        return None, problems
    inputs: list[DispersedInput] = []
    for name, spec in inputs_raw.items():
        p = f"{path}.inputs.{name}"
        if name not in INPUTS:
            problems.append((p, f"unknown input; {did_you_mean(str(name), list(INPUTS))}inputs: {', '.join(INPUTS)}"))
            continue
        dist = _check_distribution(name, spec, p, problems)
        knots = None
        if isinstance(spec, Mapping) and "altitude_knots_m" in spec and name == "density_factor":
            k = spec["altitude_knots_m"]
            if not (isinstance(k, list) and len(k) >= 2 and all(_number(v) for v in k)
                    and all(b > a for a, b in zip(k, k[1:])) and k[0] >= -5000.0):
                problems.append((f"{p}.altitude_knots_m", f"value {short_repr(k)} is not allowed: two or more increasing "
                                                          "geometric altitudes in m (>= -5000)"))
                continue
            knots = tuple(float(v) for v in k)
        if dist is not None:
            inputs.append(DispersedInput(name, dist, knots))
    if problems:
        return None, problems
    return Dispersions(tuple(inputs), method, int(crn)), problems


def check_against_study(dispersions: Dispersions, design_names: Sequence[str], trajectory: Any,
                        has_heating: bool) -> list[tuple[str, str]]:
    """Inputs the study cannot apply (no gamma0_deg variable, no heating stage, ...)."""
    problems = []
    names = {i.name for i in dispersions.inputs}
    if "entry_flight_path_angle_offset_deg" in names and "gamma0_deg" not in design_names:
        problems.append(("dispersions.inputs.entry_flight_path_angle_offset_deg",
                         "the study has no design variable gamma0_deg (entry flight-path angle) to offset"))
    if "entry_velocity_offset_m_s" in names and not hasattr(trajectory, "entry_velocity_m_s"):
        problems.append(("dispersions.inputs.entry_velocity_offset_m_s",
                         f"the trajectory model {type(trajectory).__name__} has no entry_velocity_m_s option to offset"))
    needs_heating = {"stagnation_heating_factor", "windward_heating_factor", "leeward_heating_factor", "conductivity_factor"}
    for n in sorted(names & needs_heating):
        if not has_heating:
            problems.append((f"dispersions.inputs.{n}", "the study has no 'heating' and 'tps' sections to disperse"))
    return problems


#: Keys of a design mapping that carry a dispersed sample's inputs to a worker:
#: ``"dispersion:<column>"`` (YAML units); never a design variable name (those are identifiers).
SAMPLE_PREFIX = "dispersion:"


def split_sample(study: Any, design: Mapping[str, float]) -> tuple[dict[str, float], Perturbation | None, dict[str, float]]:
    """(design variables, perturbation or None, the sample's inputs) of a design mapping that may
    carry ``dispersion:`` keys (see :data:`SAMPLE_PREFIX`)."""
    inputs = {k[len(SAMPLE_PREFIX):]: float(v) for k, v in design.items() if k.startswith(SAMPLE_PREFIX)}
    if not inputs:
        return dict(design), None, {}
    if study.dispersions is None:
        raise ValueError("a dispersed sample was given to a study without a 'dispersions' section")
    missing = [c for c in study.dispersions.columns if c not in inputs]
    if missing:
        raise ValueError(f"the dispersed sample lacks the input(s) {', '.join(missing)}")
    plain = {k: v for k, v in design.items() if not k.startswith(SAMPLE_PREFIX)}
    return plain, study.dispersions.perturbation(inputs), inputs

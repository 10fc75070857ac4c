"""Named design variables with bounds and units, and conversion between vectors and dicts.

Variables are declared by plugins (shape model, thickness law, trajectory) in the unit their name
or ``unit`` states (metres for lengths, degrees for the ``*_deg`` angles at the YAML edge; the
plugin converts to radians inside). A study may narrow bounds, change defaults or fix variables.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from rvw_framework.errors import InvalidDesign, UnknownDesignVariable, short_repr


@dataclass(frozen=True)
class Variable:
    """One design variable: name, bounds [lower, upper], default, unit and a short description."""

    name: str
    lower: float
    upper: float
    default: float
    unit: str = ""
    description: str = ""

    def __post_init__(self) -> None:
        if not (np.isfinite(self.lower) and np.isfinite(self.upper)) or self.lower > self.upper:
            raise ValueError(
                f"variable {self.name!r}: bounds must be finite with lower <= upper; "
                f"got lower={self.lower}, upper={self.upper}"
            )
        if not self.lower <= self.default <= self.upper:
            raise ValueError(
                f"variable {self.name!r}: default {self.default} lies outside [{self.lower}, {self.upper}]"
            )


@dataclass(frozen=True)
class DesignSpace:
    """An ordered set of variables; ``free`` ones are optimised, the others are held at ``fixed``."""

    variables: tuple[Variable, ...]
    fixed: Mapping[str, float]

    @classmethod
    def from_variables(cls, variables: Iterable[Variable]) -> "DesignSpace":
        seen: dict[str, Variable] = {}
        for v in variables:
            if v.name in seen:
                raise ValueError(f"design variable {v.name!r} is declared twice")
            seen[v.name] = v
        return cls(tuple(seen.values()), {})

    @property
    def names(self) -> list[str]:
        return [v.name for v in self.variables]

    @property
    def free(self) -> list[Variable]:
        return [v for v in self.variables if v.name not in self.fixed]

    @property
    def free_names(self) -> list[str]:
        return [v.name for v in self.free]

    @property
    def lower(self) -> np.ndarray:
        return np.array([v.lower for v in self.free], dtype=float)

    @property
    def upper(self) -> np.ndarray:
        return np.array([v.upper for v in self.free], dtype=float)

    def __getitem__(self, name: str) -> Variable:
        for v in self.variables:
            if v.name == name:
                return v
        raise KeyError(f"unknown design variable {name!r}; available: {', '.join(self.names)}")

    def defaults(self) -> dict[str, float]:
        return {v.name: float(self.fixed.get(v.name, v.default)) for v in self.variables}

    def with_overrides(self, overrides: Mapping[str, Mapping[str, float]]) -> "DesignSpace":
        """New space with bounds/defaults changed or variables fixed: ``{name: {lower, upper, default, fixed}}``."""
        by_name = {v.name: v for v in self.variables}
        fixed = dict(self.fixed)
        for name, o in overrides.items():
            if name not in by_name:
                raise KeyError(f"unknown design variable {name!r}; available: {', '.join(self.names)}")
            v = by_name[name]
            changes = {k: float(o[k]) for k in ("lower", "upper", "default") if o.get(k) is not None}
            if "default" not in changes and ("lower" in changes or "upper" in changes):
                lo, hi = changes.get("lower", v.lower), changes.get("upper", v.upper)
                changes["default"] = float(np.clip(v.default, lo, hi))
            by_name[name] = v = replace(v, **changes)
            if o.get("fixed") is not None:
                value = float(o["fixed"])
                if not (np.isfinite(value) and v.lower <= value <= v.upper):
                    raise ValueError(f"fixed value {value} lies outside the bounds [{v.lower}, {v.upper}] of "
                                     f"{name!r}; widen them with lower/upper if this is intended")
                fixed[name] = value
        return DesignSpace(tuple(by_name[v.name] for v in self.variables), fixed)

    def complete(self, design: Mapping[str, float] | None) -> dict[str, float]:
        """The full design: given values, the rest from defaults. Unknown names are an error."""
        out = self.defaults()
        for k, val in (design or {}).items():
            if k not in out:
                raise KeyError(f"unknown design variable {k!r}; available: {', '.join(self.names)}")
            out[k] = float(val)
        return out

    def check(self, design: Mapping[str, Any] | None, check_bounds: bool = True) -> dict[str, float]:
        """The full design (:meth:`complete`) after checking every given value: a finite real number
        (not a string, bool, None, NaN or inf) and, unless ``check_bounds`` is False, inside the
        variable's bounds. Raises :class:`InvalidDesign` naming every bad variable, the value and what
        is allowed; an unknown name raises :class:`UnknownDesignVariable` (also a KeyError)."""
        if design is None:
            design = {}
        if not isinstance(design, Mapping):
            raise InvalidDesign(f"a design is a mapping of variable name -> value; got {short_repr(design)}")
        unknown = [str(k) for k in design if k not in self.names]
        if unknown:
            from rvw_framework.suggest import did_you_mean

            raise UnknownDesignVariable(
                "unknown design variable(s) " + ", ".join(short_repr(k) + did_you_mean(k, self.names) for k in unknown)
                + f"; available: {', '.join(self.names)}")
        problems, outside = [], False
        for k, val in design.items():
            v = self[k]
            if isinstance(val, (bool, np.bool_, str, bytes)) or not _finite_real(val):
                problems.append(f"{k} = {short_repr(val)} is not a finite number")
            elif check_bounds and not _inside(float(val), v.lower, v.upper):
                outside = True
                problems.append(f"{k} = {float(val):.10g} lies outside its bounds [{v.lower:.10g}, {v.upper:.10g}]"
                                + (f" {v.unit}" if v.unit else ""))
        if problems:
            hint = " (check_bounds=False, or --allow-out-of-bounds, evaluates outside the bounds)" if outside else ""
            raise InvalidDesign("invalid design: " + "; ".join(problems) + hint)
        return self.complete({k: float(val) for k, val in design.items()})

    def to_dict(self, x: Sequence[float]) -> dict[str, float]:
        """Vector of the free variables -> full design dict (fixed ones included)."""
        x = np.asarray(x, dtype=float).ravel()
        if x.size != len(self.free):
            raise ValueError(f"design vector has {x.size} values; the space has {len(self.free)} free variables")
        out = self.defaults()
        out.update(dict(zip(self.free_names, map(float, x))))
        return out

    def to_vector(self, design: Mapping[str, float]) -> np.ndarray:
        full = self.complete(design)
        return np.array([full[n] for n in self.free_names], dtype=float)

    def out_of_bounds(self, design: Mapping[str, float]) -> list[str]:
        """Names of the variables of ``design`` outside their bounds (fixed ones are not checked)."""
        bad = []
        for v in self.free:
            if v.name in design and not (v.lower - 1e-12 <= design[v.name] <= v.upper + 1e-12):
                bad.append(f"{v.name}={design[v.name]} outside [{v.lower}, {v.upper}]")
        return bad


def _finite_real(value: Any) -> bool:
    try:
        return bool(np.isfinite(float(value))) and np.ndim(value) == 0
    except (TypeError, ValueError, OverflowError):
        return False


def _inside(value: float, lower: float, upper: float) -> bool:
    """lower <= value <= upper, up to rounding (a relative 1e-12 of the range or the bound)."""
    tol = 1e-12 * max(upper - lower, abs(lower), abs(upper), 1.0)
    return lower - tol <= value <= upper + tol

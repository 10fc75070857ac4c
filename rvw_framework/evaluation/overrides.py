"""``--set section.key=value``: override any key of a study file from the command line.

A path is dotted from the study's root (``optimiser.generations``, ``heating.time_step_s``,
``constraints.dynamic_pressure.limit``); the value is parsed as YAML (``10`` is an integer,
``5.0`` a float, ``max`` a string, ``{use: li900}`` a mapping). A path whose first part is not a
study section (the caller passes them: this module does not import the study's schema) is a design variable (``l1=2.5``), where the command takes a design. The study is
then validated as a whole, so a misspelt key further down is reported with its close matches.
"""
from __future__ import annotations

import copy
from typing import Any, Iterable, Mapping, Sequence

from rvw_framework.errors import StudyError
from rvw_framework.evaluation.safe_yaml import InputRefused, parse_yaml, short_repr
from rvw_framework.suggest import did_you_mean




def split_assignment(item: str) -> tuple[str, str]:
    """``"a.b=1"`` -> ``("a.b", "1")``; ValueError naming the item without ``=`` or a name."""
    if "=" not in item:
        raise ValueError(f"--set takes name=value (a study key such as optimiser.generations=10, or a design "
                         f"variable); got {item!r}")
    key, value = item.split("=", 1)
    key = key.strip()
    if not key:
        raise ValueError(f"--set {item!r}: the name before '=' is empty")
    return key, value


def is_study_key(key: str, sections: Sequence[str]) -> bool:
    """Whether ``key`` (a --set name) addresses the study file rather than a design variable: dotted,
    or a top-level section name (``seed``) of ``sections`` (the study's top-level keys)."""
    return "." in key or key in sections


def parse_value(key: str, text: str) -> Any:
    """The YAML value of ``text`` (empty text is refused: say ``null`` to clear a key)."""
    if not text.strip():
        raise ValueError(f"--set {key}: the value is empty (write null to clear the key)")
    try:
        return parse_yaml(text)
    except InputRefused as exc:
        raise ValueError(f"--set {key}: value {short_repr(text)} is not valid YAML: {exc}") from None


def apply_overrides(config: Mapping[str, Any], items: Iterable[str], sections: Sequence[str],
                    source: str = "--set") -> dict[str, Any]:
    """A copy of ``config`` with every ``path=value`` of ``items`` set (missing mappings created);
    ``sections``: the study's top-level keys. Raises StudyError listing every bad item: a first part
    that is not a study section, a path through a value that is not a mapping (each with the close keys)."""
    out = copy.deepcopy(dict(config))
    problems: list[tuple[str, str]] = []
    for item in items:
        try:
            key, text = split_assignment(item)
            value = parse_value(key, text)
        except ValueError as exc:
            problems.append(("--set", str(exc)))
            continue
        parts = key.split(".")
        if any(not p for p in parts):
            problems.append((f"--set {key}", "a path is names joined by single dots (e.g. optimiser.generations)"))
            continue
        if parts[0] not in sections:
            design = "" if len(parts) > 1 else " (design variables are set with rvw evaluate --set)"
            problems.append((f"--set {key}", f"{parts[0]!r} is not a study section{did_you_mean(parts[0], sections)}; "
                                             f"sections: {', '.join(sections)}{design}"))
            continue
        node: Any = out
        for depth, part in enumerate(parts[:-1]):
            nxt = node.get(part)
            if nxt is None:
                nxt = node[part] = {}
            elif not isinstance(nxt, dict):
                where = ".".join(parts[: depth + 1])
                problems.append((f"--set {key}", f"{where} is {short_repr(nxt)}, not a mapping, so it has no key "
                                                 f"{parts[depth + 1]!r}"))
                break
            node = nxt
        else:
            node[parts[-1]] = value
    if problems:
        raise StudyError(problems, source)
    return out


def split_overrides(items: Iterable[str] | None, allow_design: bool, sections: Sequence[str]
                    ) -> tuple[list[str], list[str]]:
    """(study-key items, design items) of the --set values. Without ``allow_design`` (a command that
    takes no design) every item is a study key, so a design name is refused by :func:`apply_overrides`
    together with the other bad items."""
    study_items, design_items = [], []
    for item in items or []:
        key = item.split("=", 1)[0].strip()
        (study_items if is_study_key(key, sections) or not allow_design else design_items).append(item)
    return study_items, design_items

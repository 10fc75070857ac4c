"""'Did you mean ...?' hints for misspelt names (study keys, plugin names, design variables)."""
from __future__ import annotations

import difflib
from typing import Iterable


def close_matches(word: str, candidates: Iterable[str], n: int = 3) -> list[str]:
    """The candidates closest to ``word``: difflib's close matches (case-insensitive), then those
    that start with it or contain it (``tps`` -> ``tps_material``), at most ``n``."""
    cands = sorted({str(c) for c in candidates})
    low = {c.lower(): c for c in cands}
    w = str(word).lower()
    found = [low[m] for m in difflib.get_close_matches(w, list(low), n=n, cutoff=0.6)]
    if len(w) >= 2:
        for c in cands:
            if c not in found and (c.lower().startswith(w) or w in c.lower()):
                found.append(c)
    return found[:n]


def did_you_mean(word: str, candidates: Iterable[str]) -> str:
    """``" (did you mean 'x'?)"`` (or ``'x' or 'y'``), or ``""`` when nothing is close."""
    found = close_matches(word, candidates)
    if not found:
        return ""
    return " (did you mean " + " or ".join(repr(f) for f in found) + "?)"

"""Shared by the compass-search tests: driving a CompassSearch on a plain Python problem."""
from __future__ import annotations

from typing import Callable

import numpy as np
import pytest


def drive_compass(s, x0, f: Callable[[np.ndarray], float], g: Callable[[np.ndarray], float] | None,
                  budget: int) -> tuple[np.ndarray, int]:
    """Run the CompassSearch ``s`` from ``x0`` on objective ``f`` and constraint ``g`` (<= 0
    feasible; None: unconstrained) for at most ``budget`` evaluations: (final x, evaluations)."""
    x0 = np.asarray(x0, dtype=float)

    def G(X: np.ndarray) -> np.ndarray:
        return np.array([[g(x)] for x in X]) if g is not None else np.zeros((len(X), 0))

    s.start(x0[None], np.array([[f(x0)]]), G(x0[None]))
    n = 0
    while n < budget:
        X = s.propose()[: budget - n]
        if len(X) == 0:
            break
        s.update(X, np.array([[f(x)] for x in X]), G(X))
        n += len(X)
    return s.x, n


@pytest.fixture
def drive():
    """:func:`drive_compass`."""
    return drive_compass

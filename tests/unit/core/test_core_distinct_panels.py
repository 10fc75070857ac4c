"""Per-panel histories stored once per distinct panel: what is read equals the panel-by-panel arrays."""
from __future__ import annotations

import pickle

import numpy as np
import pytest

from rvw_framework import DistinctPanels, SurfaceHeating, ThermalHistory


def _shared():
    # five panels in three sets: {0, 3}, {1, 4}, {2}
    d = DistinctPanels(columns=np.array([0, 1, 2]), inverse=np.array([0, 1, 2, 0, 1]))
    times = np.array([0.0, 10.0])
    per_set = np.array([[300.0, 400.0, 500.0], [900.0, 800.0, 700.0]])
    return d, times, per_set


def test_distinct_panels_expand_and_same_as():
    d, _, per_set = _shared()
    assert d.same_as.tolist() == [0, 1, 2, 0, 1]
    assert d.expand(per_set).tolist() == [[300, 400, 500, 300, 400], [900, 800, 700, 900, 800]]


def test_surface_heating_reads_every_panel_and_keeps_the_stored_columns():
    d, times, per_set = _shared()
    region = np.array([0, 1, 2, 0, 1], dtype=np.int8)
    h = SurfaceHeating(times, 1e3 * per_set, per_set, region, distinct=d)
    assert h.wall_temperature_K.shape == (2, 5)
    assert np.array_equal(h.wall_temperature_K, d.expand(per_set))
    assert h.wall_temperature_K is h.wall_temperature_K  # expanded once
    assert h.stored_arrays()["wall_temperature_K"] is per_set
    assert h.max_heat_flux_W_m2 == 9.0e5
    assert h.same_as.tolist() == [0, 1, 2, 0, 1]
    plain = SurfaceHeating(times, 1e3 * d.expand(per_set), d.expand(per_set), region)
    assert plain.same_as is None and np.array_equal(plain.wall_temperature_K, h.wall_temperature_K)
    with pytest.raises(AttributeError, match="immutable"):
        h.region = region


def test_thermal_history_maxima_per_panel_and_pickling():
    d, times, per_set = _shared()
    th = ThermalHistory(times, per_set, per_set - 100.0, distinct=d)
    assert th.max_wall_temperature_K.tolist() == [900, 800, 700, 900, 800]
    assert th.max_inner_temperature_K.tolist() == [800, 700, 600, 800, 700]
    assert th.heat_flux_W_m2 is None
    assert th.summary()["hottest_wall_panel"] == 0
    back = pickle.loads(pickle.dumps(th))
    assert np.array_equal(back.inner_temperature_K, th.inner_temperature_K)
    assert np.array_equal(back.distinct.inverse, d.inverse)

"""Summary key names carry the unit of their value (a time is ``_s``); archives written with the
old names still read under the new ones; an event altitude that is a locating residual is 0."""
import json
import sqlite3

import numpy as np

from rvw_framework.model import FlightEvent, FlightHistory
from rvw_framework.optimisation.archive import Archive, upgrade_summary


def _flight() -> FlightHistory:
    t = np.array([0.0, 10.0, 20.0])
    q = np.array([1.0e3, 5.0e3, 2.0e3])
    n = np.array([0.5, 1.0, 2.0])
    z = np.zeros(3)
    return FlightHistory(time_s=t, altitude_m=np.array([1.0e5, 5.0e4, 0.0]), velocity_m_s=np.array([7e3, 3e3, 10.0]),
                         flight_path_angle_rad=z, downrange_m=np.array([0.0, 1e5, 2e5]), density_kg_m3=z,
                         temperature_K=z, pressure_Pa=z, mach=np.array([25.0, 10.0, 0.03]), dynamic_pressure_Pa=q,
                         alpha_rad=z, normal_load_factor=n, axial_load_factor=z, total_load_factor=n, mass_kg=1000.0,
                         events=(FlightEvent("touchdown", 20.0, -5.2e-15, 10.0, 0.03),))


def test_flight_summary_names_times_in_seconds():
    s = _flight().summary()
    assert s["max_dynamic_pressure_Pa"] == 5.0e3 and s["time_of_max_dynamic_pressure_s"] == 10.0
    assert s["time_of_max_normal_load_factor_s"] == 20.0
    assert not [k for k in s if k.endswith("_Pa_s")]


def test_touchdown_altitude_residual_is_zero():
    e = FlightEvent("touchdown", 20.0, -5.2e-15, 10.0, 0.03)
    assert e.altitude_m == 0.0 and str(e.altitude_m / 1e3) == "0.0"
    assert FlightEvent("mach_2", 1.0, 3.2e4, 600.0, 2.0).altitude_m == 3.2e4  # a real altitude is kept


def test_old_archive_summary_reads_under_the_new_names(tmp_path):
    old = {"flight": {"max_dynamic_pressure_Pa": 6700.0, "time_of_max_dynamic_pressure_Pa_s": 1520.5}, "mass_kg": 3.0}
    new = upgrade_summary(old)
    assert new["flight"] == {"max_dynamic_pressure_Pa": 6700.0, "time_of_max_dynamic_pressure_s": 1520.5}
    assert upgrade_summary(new) == new and new["mass_kg"] == 3.0
    # as stored by an archive of an older version
    a = Archive(tmp_path / "archive.sqlite")
    a.add_evaluation(0, 0, np.array([0.5]), {"design": {"x": 0.5}, "mass_kg": 3.0, "objectives": {}, "constraints": {},
                                             "g": [], "feasible": True, "status": "ok", "summary": old})
    a.close()
    with sqlite3.connect(tmp_path / "archive.sqlite") as db:
        stored = json.loads(db.execute("SELECT summary_json FROM evaluations").fetchone()[0])
    assert upgrade_summary(stored)["flight"]["time_of_max_dynamic_pressure_s"] == 1520.5

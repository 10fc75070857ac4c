"""The best-known feasible design of the paper study (studies/designs/best_known_paper.yaml, found
from `rvw run studies/paper.yaml --set seed=5` and a compass search; README "Constraint handling")
is feasible under the shipped study, on both temperature limits, at the mass that run recorded.

Why a pinned mass: the README's comparison of runs against the best-known optimum is only true
while the model gives this design this mass; a change of the physics or of the mesh shows here."""
from pathlib import Path

import pytest
import yaml

import rvw_framework as rvw

ROOT = Path(__file__).resolve().parents[3]


def test_best_known_design_is_feasible_on_both_temperature_limits():
    study = rvw.load_study(ROOT / "studies" / "paper.yaml")
    design = yaml.safe_load((ROOT / "studies" / "designs" / "best_known_paper.yaml").read_text())
    ev = study.evaluate(design)
    assert ev.feasible
    assert ev.mass_kg == pytest.approx(3389.7519, abs=0.01)
    limits = ev.constraints
    # both temperature limits active: within 0.01 % of the limit, on the safe side
    assert 0.0 <= limits["tps_outer_temperature"].margin < 1e-4
    assert 0.0 <= limits["tps_inner_temperature"].margin < 1e-4

"""The planar arm: it loads in both engines, and its scripted scenario strikes the bottle."""

import json
from pathlib import Path

import numpy as np

from body import load_body
from cosim.master import run
from cosim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]


def test_planar_arm_loads_in_both_engines_alike():
    a = load_body(ROOT / "body/models/planar_arm.yaml", "pymunk")
    b = load_body(ROOT / "body/models/planar_arm.yaml", "dart")
    assert a.n_muscles == b.n_muscles == 6 and a.dofs == b.dofs == 2
    np.testing.assert_allclose(a.muscle_state()[0], b.muscle_state()[0], atol=1e-9)
    T = np.array([100.0, 0, 50.0, 0, 0, 0])
    for _ in range(100):
        a.step(T, 0.003)
        b.step(T, 0.003)
    np.testing.assert_allclose(a.positions(), b.positions(), atol=0.01)


def test_planar_reach_scripted(tmp_path):
    s = run(load_scenario(ROOT / "scenarios/planar_reach_scripted.yaml"), tmp_path, progress=False, rrd=False)
    assert s["status"] == "completed"
    m = s["metrics"]
    assert m["min_hand_target_distance_m"] <= 0.05, m
    assert m["contact"] is not None and m["contact"]["hand"] == "hand" and m["contact"]["speed_m_s"] > 0.1, m
    assert json.loads((tmp_path / "summary.json").read_text())["metrics"]["contact"] == m["contact"]

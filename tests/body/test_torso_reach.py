"""The scripted torso reach: two designed co-activation stages bring the right hand to the bottle."""

from pathlib import Path

from cosim.master import run
from cosim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]


def test_torso_reach_scripted(tmp_path):
    s = run(load_scenario(ROOT / "scenarios/torso_reach_scripted.yaml"), tmp_path, progress=False, rrd=False)
    assert s["status"] == "completed" and s["body"]["dofs"] >= 50
    m = s["metrics"]
    assert m["min_hand_target_distance_m"] <= 0.10, m
    assert m["contact"] is not None and m["contact"]["hand"] == "hand_r", m
    assert m["contact"]["speed_m_s"] > 0.1, m  # a strike

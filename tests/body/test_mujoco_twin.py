"""The MuJoCo twin of bench/realtime.py --mujoco is the same body: MuJoCo's spatial tendons, through
the same points and round the same spheres and cylinders, have the platform's path lengths and
lengthening speeds (a second implementation of the path geometry, MuJoCo's own)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from body import load_body

MODELS = Path(__file__).resolve().parents[2] / "body" / "models"

pytest.importorskip("mujoco")

from bench.mujoco_twin import MujocoTwin  # noqa: E402


@pytest.mark.parametrize("model", ["torso", "planar_arm", "forearm"])
def test_tendons_are_the_platforms_paths(model):
    """At 50 random poses and speeds: lengths and speeds agree to 1e-12 (m, m/s)."""
    body = load_body(MODELS / f"{model}.yaml")
    body.reset()
    twin = MujocoTwin(body, 0.003)
    rng = np.random.default_rng(3)
    q0 = body.skel.getPositions()
    for _ in range(50):
        q, qd = q0 + rng.uniform(-0.4, 0.4, len(q0)), rng.normal(size=len(q0))
        body.skel.setPositions(q)
        body.skel.setVelocities(qd)
        body.moved()
        twin.set_state(q, qd)
        L, v = body.muscle_state()
        assert np.abs(twin.data.ten_length - L).max() < 1e-12
        assert np.abs(twin.data.ten_velocity - v).max() < 1e-12

"""Muscle path geometry: straight and wrapped lengths and moment arms against hand-computed
geometry, continuity as a wrap engages, analytic speed vs finite differences, no pushing."""

import numpy as np
import pytest
import yaml

from body.model import BodyModel
from body.paths import MusclePaths

MODEL = """
name: t
bones:
 - {name: a, parent: world, joint: {type: weld}, mass: 1, shape: {type: sphere, radius: 0.1}}
 - {name: b, parent: a, joint: {type: revolute, axis: [0, 0, 1]}, mass: 1, shape: {type: sphere, radius: 0.1}}
muscles:
 - name: straight
   path: [{bone: a, at: [0.3, 0.1, 0]}, {bone: b, at: [0.2, -0.05, 0]}]
 - name: cyl
   path:
    - {bone: a, at: [0.4, 0.0, 0.0]}
    - wrap: {bone: a, type: cylinder, center: [0, 0, 0], radius: 0.05, axis: [0, 0, 1]}
    - {bone: b, at: [0.3, 0.0, 0.1]}
 - name: sph
   path:
    - {bone: a, at: [0.4, 0.0, 0.0]}
    - wrap: {bone: b, type: sphere, center: [0, 0, 0], radius: 0.05}
    - {bone: b, at: [0.3, 0.0, 0.0]}
"""


@pytest.fixture(scope="module")
def paths():
    return MusclePaths(BodyModel.model_validate(yaml.safe_load(MODEL)))


def state(paths, q, qd=0.0):
    c, s = np.cos(q), np.sin(q)
    R = np.array([np.eye(3), [[c, -s, 0], [s, c, 0], [0, 0, 1]]])
    return paths.evaluate(R, np.zeros((2, 3)), np.zeros((2, 3)), np.array([[0, 0, 0], [0, 0, qd]]))


def wrapped(da, db, r, angle, dh=0.0):
    """Hand-computed: tangent lines, arc of (angle - acos(r/da) - acos(r/db)), helix if dh."""
    phi = angle - np.arccos(r / da) - np.arccos(r / db)
    if phi <= 0:
        return None
    L2 = np.sqrt(da * da - r * r) + np.sqrt(db * db - r * r) + r * phi
    return np.hypot(L2, dh)


@pytest.mark.parametrize("q", [0.3, 1.0, 2.0, 2.9])
def test_straight_length_and_moment_arm(paths, q):
    a = np.array([0.3, 0.1, 0])
    bq = np.array([0.2 * np.cos(q) + 0.05 * np.sin(q), 0.2 * np.sin(q) - 0.05 * np.cos(q), 0])
    s = state(paths, q)
    assert s.length[0] == pytest.approx(np.linalg.norm(bq - a), abs=1e-12)
    # dL/dq = (b - a).(z x b) / L = (a x b)_z / L (minus the moment arm), = the speed at unit rate
    dLdq = np.cross(a, bq)[2] / np.linalg.norm(bq - a)
    assert state(paths, q, 1.0).speed[0] == pytest.approx(dLdq, abs=1e-12)


@pytest.mark.parametrize("q", [2.9, 3.0, 3.1])
def test_wrapped_lengths_and_moment_arm(paths, q):
    s = state(paths, q, 1.0)
    assert s.active.all()
    assert s.length[1] == pytest.approx(wrapped(0.4, 0.3, 0.05, q, dh=0.1), abs=1e-12)
    assert s.length[2] == pytest.approx(wrapped(0.4, 0.3, 0.05, q), abs=1e-12)
    # wrapped around a circle at the joint: the moment arm is the radius (scaled by the helix)
    L2 = s.length[1] * np.cos(np.arctan2(0.1, np.sqrt(s.length[1] ** 2 - 0.01)))
    assert s.speed[2] == pytest.approx(0.05, abs=1e-12)
    assert s.speed[1] == pytest.approx(0.05 * L2 / s.length[1], rel=1e-9)


def test_continuous_as_wrap_engages(paths):
    qs = np.linspace(2.0, 3.1, 2001)
    L = np.array([state(paths, q).length for q in qs])
    act = np.array([state(paths, q).active for q in qs])
    assert (~act[0]).all() and act[-1].all()  # it starts and stops wrapping in this range
    step = np.abs(np.diff(L, axis=0)).max(axis=0)
    assert (step < 2 * 0.4 * (qs[1] - qs[0])).all()  # no jump: bounded by the largest moment arm
    for w, m in ((0, 1), (1, 2)):  # wrap w belongs to muscle m
        k = np.argmax(act[:, w])
        assert abs(L[k, m] - L[k - 1, m]) < 1e-4


@pytest.mark.parametrize("q", np.linspace(0.2, 3.1, 12))
def test_speed_is_the_derivative_of_length(paths, q):
    e = 1e-6
    fd = (state(paths, q + e).length - state(paths, q - e).length) / (2 * e)
    np.testing.assert_allclose(state(paths, q, 1.0).speed, fd, atol=1e-7)


def test_tension_never_pushes(paths):
    s = state(paths, 2.9)
    f, t = paths.wrench(np.array([-5.0, -1.0, -3.0]), s)
    assert not f.any() and not t.any()
    f, _ = paths.wrench(np.array([5.0, 0.0, 0.0]), s)
    d = s.x[1] - s.x[0]  # straight muscle: pulls its origin toward its insertion
    assert np.dot(f[0], d) > 0


def test_drawing_includes_arc_samples(paths):
    s = state(paths, 3.0)
    lines = paths.polylines(s)
    assert [len(p) for p in lines] == [2, 10, 10]
    arc = lines[2][1:-1]
    np.testing.assert_allclose(np.linalg.norm(arc, axis=1), 0.05, atol=1e-12)  # on the sphere

"""The torso model in DART: size, virtual work of the applied muscle forces, clean ready pose."""

from pathlib import Path

import numpy as np
import pytest

from body import load_body
from body.model import Target, load_model, rest_kinematics

TORSO = Path(__file__).resolve().parents[2] / "body" / "models" / "torso.yaml"


@pytest.fixture(scope="module")
def body():
    b = load_body(TORSO, target=Target(zone_center=(0.35, 0.0, 1.0), zone_radius=0.1), seed=3)
    b.reset()
    return b


def test_size(body):
    assert body.dofs >= 50 and body.skel.getNumDofs() == body.dofs
    assert body.n_muscles == 36
    assert body.paths.n_wraps >= 8


def test_numpy_kinematics_match_dart(body):
    R, p, _, _ = body.kinematics()
    R0, p0, _, _ = rest_kinematics(body.model)
    np.testing.assert_allclose(R, R0, atol=1e-12)
    np.testing.assert_allclose(p, p0, atol=1e-12)


def test_virtual_work(body):
    """Generalized force of the applied tensions = -(dL/dq)^T T, J_L by finite differences."""
    rng = np.random.default_rng(0)
    q0 = body.positions().copy()
    q = q0 + rng.uniform(-0.08, 0.08, q0.shape)
    T = rng.uniform(1.0, 50.0, body.n_muscles)

    def lengths(x, along=None, dt=0.0):
        """Lengths after moving dt along generalized velocity `along` (ball joints: body spin, not
        the rate of their rotation-vector positions, so step with DART's own integrator)."""
        body.skel.setPositions(x)
        if along is not None:
            body.skel.setVelocities(along)
            body.skel.integratePositions(dt)
            body.skel.setVelocities(np.zeros(len(x)))
        body.moved()
        return body.muscle_state()[0].copy()

    e = 1e-6
    J = np.stack([(lengths(q, d, e) - lengths(q, d, -e)) / (2 * e) for d in np.eye(len(q))], axis=1)
    lengths(q)
    force, torque = body.paths.wrench(T, body.path_state())
    gen = np.zeros(len(q))
    for node, f, t in zip(body.nodes, force, torque):  # sum of J_b^T F_b, force at the bone origin
        Jw = np.asarray(node.getWorldJacobian(np.zeros(3)))  # rows: angular (3), linear (3)
        idx = [node.getDependentGenCoordIndex(k) for k in range(node.getNumDependentGenCoords())]
        gen[idx] += Jw[:3].T @ t + Jw[3:].T @ f
    body.skel.setPositions(q0)
    body.moved()
    np.testing.assert_allclose(gen, -J.T @ T, atol=1e-6)


def test_ready_pose_has_no_body_contacts(body):
    body.reset()
    body.step(np.zeros(body.n_muscles), 0.003)
    bones = set(body.bone_names)
    assert not [c for c in body.contacts() if c[0] in bones and c[1] in bones]
    assert body.finite()


def test_target_placed_in_zone_by_seed():
    t = Target(zone_center=(0.35, 0.0, 1.0), zone_radius=0.1)
    a, b = t.place(3), t.place(3)
    np.testing.assert_array_equal(a, b)
    assert np.linalg.norm(a - np.array([0.35, 0, 1.0])) <= 0.1
    assert not np.array_equal(t.place(4), a)


def test_model_loads():
    m = load_model(TORSO)
    assert m.task.head == "head" and m.task.hands == ["hand_l", "hand_r"]


def test_no_collide_pairs_never_touch():
    """Under 20 N in every muscle for 0.6 s the humeri press into the ribcage their capsules start
    in: named as `no_collide` pairs, they never touch; as the model ships, they do."""
    from body.dart_body import DartBody

    model = load_model(TORSO)
    shoulders = [("humerus_l", "ribcage"), ("humerus_r", "ribcage")]

    def touching(m) -> set:
        b = DartBody(m)
        b.reset()
        seen = set()
        for _ in range(200):
            b.step(np.full(b.n_muscles, 20.0), 0.003)
            seen |= {tuple(sorted(c)) for c in b.contacts()}
        return seen

    apart = model.model_copy(update={"no_collide": model.no_collide + shoulders})
    assert not touching(apart) & {tuple(sorted(p)) for p in apart.no_collide}
    assert touching(model) & set(shoulders)

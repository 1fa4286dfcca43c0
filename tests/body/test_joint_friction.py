"""Joint Coulomb friction solved in C (body/joint_friction.py, body/src/friction.c): the mass matrix
against DART's, the impulses against their optimality conditions, a single damped hinge against
the implicit-Euler solution, and a torso run against DART's own friction solve."""

from pathlib import Path

import numpy as np
import pytest

from body.dart_body import DartBody
from body.joint_friction import JointFriction
from body.model import load_model

MODELS = Path(__file__).resolve().parents[2] / "body" / "models"
H = 0.003


def with_joints(model, **joint):
    """A copy of the model with every joint's fields replaced (e.g. damping=0.0)."""
    bones = [b.model_copy(update={"joint": b.joint.model_copy(update=joint)}) for b in model.bones]
    return model.model_copy(update={"bones": bones})


@pytest.mark.parametrize("name", ["torso", "planar_arm", "forearm"])
def test_mass_matrix_is_darts_augmented_mass_matrix(name):
    model = load_model(MODELS / f"{name}.yaml")
    body = DartBody(model)
    body.world.setTimeStep(H)
    jf, rng = JointFriction(model), np.random.default_rng(3)
    for _ in range(5):
        body.skel.setPositions(body._q0 + 0.3 * rng.normal(size=model.dofs))
        R, p, _, _ = body.kinematics()
        expected = body.skel.getAugMassMatrix()
        assert np.abs(jf.mass_matrix(R, p, H) - expected).max() <= 1e-12 * np.abs(expected).max()


def kkt_violation(M, v_free, lam, bound):
    """Largest violation of: u = v* + M^-1 lam; |lam_i| < b_i -> u_i = 0; lam_i = -b_i -> u_i >= 0;
    lam_i = +b_i -> u_i <= 0; |lam_i| <= b_i. Zero (to round-off) only at the unique solution."""
    u = v_free + np.linalg.solve(M, lam)
    scale_u, worst = 1.0 + np.abs(v_free).max(), 0.0
    for ui, li, bi in zip(u, lam, bound):
        worst = max(worst, (abs(li) - bi) / bi)
        if li <= -bi * (1 - 1e-9):
            worst = max(worst, -ui / scale_u)
        elif li >= bi * (1 - 1e-9):
            worst = max(worst, ui / scale_u)
        else:
            worst = max(worst, abs(ui) / scale_u)
    return worst


def test_impulses_are_the_unique_solution():
    """Torso mass matrices at random poses, velocities from all-stuck to all-sliding: the impulses
    satisfy the optimality conditions, without the fallback, warm-started or not."""
    model = load_model(MODELS / "torso.yaml")
    body, jf = DartBody(model), JointFriction(model)
    bound = H * jf.friction
    rng = np.random.default_rng(7)
    for k in range(60):
        body.skel.setPositions(body._q0 + 0.2 * rng.normal(size=model.dofs))
        R, p, _, _ = body.kinematics()
        M = jf.mass_matrix(R, p, H)
        scale = [1e-4, 1e-3, 1e-2, 0.1, 1.0][k % 5]
        v_free = scale * rng.normal(size=model.dofs)
        if k % 2:
            jf.reset()
        lam = jf.impulses(M, v_free, H)
        assert kkt_violation(M, v_free, lam, bound) < 1e-9
    assert jf.fallbacks == 0


def hinge(friction, damping, gravity):
    """The forearm alone (no muscle pull), half-way up its range."""
    model = load_model(MODELS / "forearm.yaml")
    model = with_joints(model.model_copy(update={"gravity": gravity}), friction=friction, damping=damping)
    body = DartBody(model)
    body.skel.setPositions(np.array([0.5]))
    body._q0 = body.skel.getPositions().copy()
    return body


def test_damped_hinge_stops_as_implicit_euler_says():
    """No gravity: (I + h c) w' = I w - h F sign(w) each step, until the hinge stops dead at w = 0
    and stays there (to round-off: the impulse goes through DART as a force)."""
    F, c, w = 0.02, 0.05, 0.8
    body = hinge(F, c, (0.0, 0.0, 0.0))
    I = body.skel.getMassMatrix()[0, 0]
    body.skel.setVelocities(np.array([w]))
    steps = 0
    while w > 0:
        w = max(0.0, I * w - H * F) / (I + H * c)
        body.step(np.zeros(1), H)
        assert body.velocities()[0] == pytest.approx(w, rel=1e-10, abs=1e-15)
        steps += 1
    assert 10 < steps < 1000
    q = body.positions()[0]
    for _ in range(50):
        body.step(np.zeros(1), H)
    assert abs(body.velocities()[0]) < 1e-15 and abs(body.positions()[0] - q) < 1e-15


@pytest.mark.parametrize("g,moves", [(0.1, False), (0.25, True)])
def test_hinge_under_gravity_holds_below_the_friction_and_slides_above(g, moves):
    """Gravity torque below F: stuck (to round-off). Above: the first step's speed is
    h (tau_g - F) / (I + h c) (friction opposes the fall)."""
    F, c = 0.02, 0.05
    body = hinge(F, c, (0.0, 0.0, -g))
    body.world.setTimeStep(H)
    tau_g = -body.skel.getGravityForces()[0]  # DART: M a + C + g = tau
    I = body.skel.getMassMatrix()[0, 0]
    assert (abs(tau_g) > F) == moves
    q0 = body.positions()[0]
    body.step(np.zeros(1), H)
    if moves:
        assert body.velocities()[0] == pytest.approx(H * (tau_g - np.sign(tau_g) * F) / (I + H * c), rel=1e-9)
    else:
        for _ in range(100):
            body.step(np.zeros(1), H)
        assert abs(body.velocities()[0]) < 1e-15 and abs(body.positions()[0] - q0) < 1e-15


def test_torso_matches_darts_friction_without_dampers_springs_limits_or_contacts():
    """DART's friction impulses act through M^-1, ours through M + h D + h^2 K (consistent with its
    implicit dampers and springs); with none of those, nor limits or contacts, the problems are
    the same and so are the trajectories, up to DART's Dantzig tolerance (it leaves stuck DOFs at
    ~5e-8 rad/s, where ours are stuck to round-off; over longer runs a stick/slip decision taken
    differently grows the gap)."""
    model = with_joints(load_model(MODELS / "torso.yaml"), damping=0.0, stiffness=0.0, lower=None, upper=None)
    model = model.model_copy(update={"bones": [b.model_copy(update={"collide": False}) for b in model.bones]})
    ours, dart = DartBody(model), DartBody(model, friction="dart")
    tension = 3.0 + 2.0 * np.random.default_rng(5).random(len(model.muscles))
    stuck = 0
    for k in range(120):
        for body in (ours, dart):
            body.step(tension if k < 60 else 0.0 * tension, H)
        stuck += int((np.abs(ours.velocities()) < 1e-12).sum())
        assert np.abs(ours.positions() - dart.positions()).max() < 1e-7
        assert np.abs(ours.velocities() - dart.velocities()).max() < 2e-6
    assert ours.joint_friction.fallbacks == 0
    assert 0 < stuck < 120 * model.dofs  # both regimes were exercised


def test_step_forces_are_the_python_composition_bit_for_bit():
    """jf_step (the body's one call a step) gives exactly tau + impulses(mass_matrix, v + h a) / h,
    warm start included (two solvers fed the same sequence)."""
    model = load_model(MODELS / "torso.yaml")
    body, one, apart = DartBody(model), JointFriction(model), JointFriction(model)
    rng = np.random.default_rng(11)
    for k in range(20):
        body.skel.setPositions(body._q0 + 0.2 * rng.normal(size=model.dofs))
        R, p, _, _ = body.kinematics()
        v, a, tau = [s * rng.normal(size=model.dofs) for s in ([1e-3, 0.1, 1.0][k % 3], 5.0, 2.0)]
        want = tau + apart.impulses(apart.mass_matrix(R, p, H), v + H * a, H) / H
        assert np.array_equal(one.step_forces(R, p, v, a, tau, H), want)

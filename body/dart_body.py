"""The DART backend (dartpy 6.20): builds the skeleton of a model file and steps it.

With the compiled path kernel (the default, body/src/paths.c) the bones' poses and velocities
come from forward kinematics of skel.getPositions()/getVelocities(), and the muscle forces enter
as one generalized force J^T F (skel.setForces, cleared by DART every step). A step makes three C
calls around DART's: the muscles' J^T F; the joint friction; kinematics, paths and finiteness at
the new pose (computed once per pose, read by muscle_state, path_state and finite). With
`MusclePaths(compiled=False)` (the reference) poses are DART's per-bone readings and the forces
one external force and torque per bone; the two agree to round-off (tests/body/test_cpaths.py).

Joint Coulomb friction is solved by body.joint_friction and applied as a generalized force before
DART's step (docs/decisions/joint-friction-in-c.md); `friction="dart"` keeps DART's own (and a model
without joint friction needs neither). Bones of mass 0 (the frames between a multi-axis joint's
axes) are massless DART body nodes. Limits
and contacts are DART's constraint solver's, by its Dantzig LCP alone, without the PGS fallback,
so a trial depends on its target and action only (docs/decisions/contacts-dantzig-alone.md).

Collisions use DART's own detector (FCL in dartpy 6.20 silently turns capsules into spheres).
Only bones marked `collide` get collision geometry; self-collision is on, with every parent/child
pair and the model's `no_collide` pairs filtered out (overlapping bones would give NaN states).
An optional target (a bottle on a static base) lives in its own skeletons; the task tracker
(body.task) reads head drift, hand-target distance and hand-bottle contacts after every step.
"""

from __future__ import annotations

import contextlib
import os
import sys

import dartpy as dart
import numpy as np

from body.base import Body
from body.model import BodyModel, Bone, Target, rpy_matrix


def _shape(bone: Bone):
    s = bone.shape
    if s.type == "capsule":
        return dart.dynamics.CapsuleShape(s.radius, s.length)
    if s.type == "cylinder":
        return dart.dynamics.CylinderShape(s.radius, s.length)
    if s.type == "sphere":
        return dart.dynamics.SphereShape(s.radius)
    return dart.dynamics.BoxShape(np.array(s.size))


def _shape_rotation(axis) -> np.ndarray:
    """DART's capsules and cylinders run along local z; turn z onto the requested axis."""
    if axis == "x":
        return np.array([[0.0, 0, 1], [0, 1, 0], [-1, 0, 0]])
    if axis == "y":
        return np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])
    if axis == "z":
        return np.eye(3)
    return z_onto(np.asarray(axis, dtype=float) / np.linalg.norm(axis))


def z_onto(a: np.ndarray) -> np.ndarray:
    """A rotation taking +z onto the unit vector a (the shortest one; a half turn about x for -z)."""
    c = float(a[2])
    if c < -1 + 1e-12:
        return np.diag([1.0, -1.0, -1.0])
    v = np.array([-a[1], a[0], 0.0])  # z x a
    K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + K + K @ K / (1 + c)


@contextlib.contextmanager
def _quiet_stderr():
    """Hold back DART's warnings on standard error (it warns of every massless body node it builds)."""
    sys.stderr.flush()
    saved, null = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)


class DartBody(Body):
    engine = "dart"

    def __init__(
        self,
        model: BodyModel,
        target: Target | None = None,
        seed: int = 0,
        friction: str = "solve",
        substeps: int = 1,
    ):
        super().__init__(model)
        self.substeps = int(substeps)
        if friction not in ("solve", "dart"):
            raise ValueError(f"friction must be 'solve' or 'dart', not {friction!r}")
        self.joint_friction = None
        if friction == "solve" and any(b.joint.friction > 0 for b in model.bones):
            from body.joint_friction import JointFriction

            self.joint_friction = JointFriction(model)
        self.world = dart.simulation.World()
        self.world.setGravity(np.array(model.gravity, dtype=float))
        solver = self.world.getConstraintSolver()
        solver.setCollisionDetector(dart.collision.DARTCollisionDetector())
        solver.setSecondaryBoxedLcpSolver(None)  # no history-dependent PGS fallback (module docstring)
        self.skel = dart.dynamics.Skeleton(model.name)
        self.nodes: list = []
        self.joints: list = []
        for bone in model.bones:
            self._add(bone)
        self.skel.setSelfCollisionCheck(True)
        self.skel.setAdjacentBodyCheck(False)
        self.limits = self.couplers = None
        if model.limit_forces:
            from body.limits import CoordinateLimits

            self.limits = CoordinateLimits(model)
        if model.couplers:
            from body.couplers import Couplers

            self.couplers = Couplers(model)
        # the solver's own filter (getCollisionOption hands back a copy of the option: a filter set
        # on that copy would never be used)
        self._filter = solver.getCollisionOption().collisionFilter
        for a, b in model.no_collide:
            self._filter.addBodyNodePairToBlackList(
                self.nodes[self.bone_names.index(a)], self.nodes[self.bone_names.index(b)]
            )
        self.world.addSkeleton(self.skel)
        self.target_spec = target
        self.bottle = None
        if target is not None:
            self._add_target(target, target.place(seed))
        self._q0 = self.skel.getPositions().copy()
        self._time_step = None
        self._shape_names: dict = {}  # for contacts()
        self._kin = None  # the present pose's flat kinematics (Kernel.state_at), with _buf
        self._qd = None  # and its velocities (DART's, as read for it)
        self._at = None  # the data addresses of that pose's R, p and buffer (Kernel.state_at's at)
        self._finite = True
        self.joint_forces = True  # muscle wrenches as one J^T generalized force (compiled paths only)
        if self.paths.kernel is not None and self.paths.kernel.n_dofs != self.skel.getNumDofs():
            raise RuntimeError("the path kernel's joint tree does not match the DART skeleton")
        from body.task import Tracker

        self.tracker = Tracker(self)

    def _add_target(self, t: Target, center: np.ndarray) -> None:
        """A static base (box welded to the world) with a free bottle standing on it, centred at `center`."""
        base = dart.dynamics.Skeleton("target_base")
        _, bn = base.createWeldJointAndBodyNodePair()
        bn.setName("target_base")
        sn = bn.createShapeNode(dart.dynamics.BoxShape(np.array(t.base_size, dtype=float)))
        sn.setName("target_base/shape")
        for aspect in (sn.createVisualAspect, sn.createCollisionAspect, sn.createDynamicsAspect):
            aspect()
        self._base_shape = sn
        bottle = dart.dynamics.Skeleton("target")
        joint, node = bottle.createFreeJointAndBodyNodePair()
        node.setName("target")
        i_across = t.mass * (3 * t.radius**2 + t.height**2) / 12
        node.setInertia(
            dart.dynamics.Inertia(
                t.mass, np.zeros(3), np.diag([i_across, i_across, 0.5 * t.mass * t.radius**2])
            )
        )
        sn = node.createShapeNode(dart.dynamics.CylinderShape(t.radius, t.height))
        sn.setName("target/shape")
        for aspect in (sn.createVisualAspect, sn.createCollisionAspect, sn.createDynamicsAspect):
            aspect()
        self.world.addSkeleton(base)
        self.world.addSkeleton(bottle)
        self.bottle = bottle
        self._place_target(center)

    def _place_target(self, center) -> None:
        t = self.target_spec
        center = np.array(center, dtype=float).reshape(3)
        top = center[2] - t.height / 2
        self._base_shape.setRelativeTransform(
            dart.math.Isometry3(np.eye(3), np.array([center[0], center[1], top - t.base_size[2] / 2]))
        )
        self.bottle.getJoint(0).setTransform(dart.math.Isometry3(np.eye(3), center))
        self.bottle.setVelocities(np.zeros(6))
        self.target_center = center
        self._bottle_q0 = self.bottle.getPositions().copy()

    def set_target(self, center) -> None:
        """Move the base and the bottle (upright, at rest) so the bottle's centre is at `center`."""
        if self.bottle is None:
            super().set_target(center)
        self._place_target(center)
        self.tracker.reset()

    def _add(self, bone: Bone) -> None:
        j = bone.joint
        parent = None if bone.parent == "world" else self.nodes[self.bone_names.index(bone.parent)]
        create = {
            "weld": self.skel.createWeldJointAndBodyNodePair,
            "revolute": self.skel.createRevoluteJointAndBodyNodePair,
            "prismatic": self.skel.createPrismaticJointAndBodyNodePair,
            "ball": self.skel.createBallJointAndBodyNodePair,
            "universal": self.skel.createUniversalJointAndBodyNodePair,
        }[j.type]
        joint, node = create(parent) if parent is not None else create()
        joint.setName(f"{bone.name}_joint")
        node.setName(bone.name)
        joint.setTransformFromParentBodyNode(
            dart.math.Isometry3(rpy_matrix(j.rpy), np.array(j.origin, dtype=float))
        )
        if j.type in ("revolute", "prismatic"):
            axis = np.array(j.axis, dtype=float)
            joint.setAxis(axis / np.linalg.norm(axis))
        elif j.type == "universal":
            joint.setAxis1(np.array(j.axis, dtype=float) / np.linalg.norm(j.axis))
            joint.setAxis2(np.array(j.axis2, dtype=float) / np.linalg.norm(j.axis2))
        for d in range(j.dofs):
            q0 = j.q0 if isinstance(j.q0, float) else j.q0[d]
            joint.setPosition(d, float(q0))
            joint.setSpringStiffness(d, j.stiffness)
            joint.setRestPosition(d, float(q0) if j.stiffness > 0 else 0.0)
            joint.setDampingCoefficient(d, j.damping)
            joint.setCoulombFriction(d, j.friction if self.joint_friction is None else 0.0)
            if j.lower is not None:
                joint.setPositionLowerLimit(d, j.lower)
            if j.upper is not None:
                joint.setPositionUpperLimit(d, j.upper)
        if j.dofs and (j.lower is not None or j.upper is not None):
            joint.setLimitEnforcement(True)
        inertia = dart.dynamics.Inertia  # (a massless node: DART warns, and works)
        with _quiet_stderr() if bone.mass == 0 else contextlib.nullcontext():
            node.setInertia(inertia(bone.mass, np.array(bone.com, dtype=float), bone.inertia_matrix()))
        self.nodes.append(node)
        self.joints.append(joint)
        if bone.shape is None:
            return
        sn = node.createShapeNode(_shape(bone))
        sn.setName(f"{bone.name}/shape")
        sn.setRelativeTransform(
            dart.math.Isometry3(_shape_rotation(bone.shape.axis), np.array(bone.shape.center, dtype=float))
        )
        sn.createVisualAspect()
        if bone.collide:
            sn.createCollisionAspect()
            sn.createDynamicsAspect()

    def kinematics(self):
        """Compiled: forward kinematics from the skeleton's q, qd along the joint tree (two dartpy
        calls, one C call); otherwise (and as the reference) DART's per-bone readings."""
        k = self.paths.kernel
        if k is None:
            return self.kinematics_dart()
        return k.fk(self.skel.getPositions(), self.skel.getVelocities())

    def kinematics_dart(self):
        n = len(self.nodes)
        R, p, v, w = np.empty((n, 3, 3)), np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
        for i, node in enumerate(self.nodes):
            m = node.getWorldTransform().matrix()
            R[i], p[i] = m[:3, :3], m[:3, 3]
            v[i] = node.getLinearVelocity()
            w[i] = node.getAngularVelocity()
        return R, p, v, w

    def _now(self):
        """Compiled: the bones' kinematics and the path kernel's buffer at the present pose, from
        q and qd in one C call (fk and evaluate), computed once per pose."""
        if self._buf is None:
            self._q, self._qd = self.skel.getPositions(), self.skel.getVelocities()
            self._kin, self._buf, self._finite, self._at = self.paths.kernel.state_at(self._q, self._qd)
        return self._buf

    def _pose(self):
        """R and p of the present pose (views of `_now`'s kinematics; a step passes their addresses)."""
        return self.paths.kernel.kinematics(self._kin)[:2]

    def finite(self) -> bool:
        """No NaN or infinity in q or qd (compiled: read by the path kernel's pass over them)."""
        if self.paths.kernel is None:
            return super().finite()
        self._now()
        return self._finite

    def step(self, tension, h):
        """One step of h, or `substeps` DART steps of h / substeps with the tensions held (the paths
        and their pulls follow the pose at each)."""
        if self.substeps > 1:
            for _ in range(self.substeps):
                self._step(tension, h / self.substeps)
            return
        self._step(tension, h)

    def _step(self, tension, h):
        k = self.paths.kernel
        if k is None or not self.joint_forces:
            return super().step(tension, h)
        # compiled: the muscles' J^T generalized force in one C call, set in one dartpy call (DART
        # clears it, like external forces, after the step)
        buf = self._now()
        self._set_time_step(h)
        # with the coordinates' limit springs, at the state the step starts from
        tau = k.generalized_forces(
            np.asarray(tension, dtype=float), buf, None, None, self._at, limits=self.limits is not None
        )
        if self.couplers is not None:
            tau = self.couplers.forces(self.skel, tau, h)
        self.skel.setForces(tau)
        self._advance(h, tau)
        self.moved()
        self.observe(h)

    def _set_time_step(self, h):
        if self._time_step != h:
            self.world.setTimeStep(h)
            self._time_step = h

    def _apply_and_advance(self, force, torque, h):
        self._set_time_step(h)
        k = self.paths.kernel
        if k is not None and self.joint_forces:
            # one generalized force J^T (force, torque) instead of two dartpy calls per bone; DART
            # clears it (like external forces) after the step
            R, p = self._pose()
            self.skel.setForces(self._with_limits(k.joint_forces(R, p, force, torque)))
        else:
            if self.limits is not None:
                self.skel.setForces(self._with_limits(np.zeros(self.skel.getNumDofs())))
            zero = np.zeros(3)
            for node, f, t in zip(self.nodes, force, torque):
                if f.any() or t.any():
                    node.addExtForce(f, zero, False, True)
                    node.addExtTorque(t, False)
        if self.couplers is not None:  # the impulse for every force set, external ones included
            self.skel.setForces(self.couplers.forces(self.skel, self.skel.getForces(), h))
        self._advance(h)

    def _with_limits(self, tau: np.ndarray) -> np.ndarray:
        if self.limits is None:
            return tau
        q, qd = self.skel.getPositions(), self.skel.getVelocities()
        k = self.paths.kernel
        return self.limits.add_to(tau, q, qd) if k is None else k.add_limit_forces(tau, q, qd)

    def _advance(self, h, tau=None):
        """DART's step, after the joint friction impulses (for the velocities the step would reach
        without them) are added to the generalized forces (`tau`, as set) as impulse / h."""
        jf = self.joint_friction
        if jf is not None:
            skel = self.skel
            skel.computeForwardDynamics()
            if self.paths.kernel is not None and self._kin is not None:  # M, v*, impulses: one C call
                tau = skel.getForces() if tau is None else tau
                # the velocities forward dynamics starts from are the pose's, read by _now
                skel.setForces(
                    jf.step_forces(None, None, self._qd, skel.getAccelerations(), tau, h, self._at)
                )
            else:
                v_free = skel.getVelocities() + h * skel.getAccelerations()
                skel.setForces(skel.getForces() + jf.impulses(skel.getAugMassMatrix(), v_free, h) / h)
        self.world.step()

    def reset(self):
        self.skel.setPositions(self._q0)
        self.skel.setVelocities(np.zeros(self.skel.getNumDofs()))
        self.skel.clearExternalForces()
        if self.bottle is not None:
            self.bottle.setPositions(self._bottle_q0)
            self.bottle.setVelocities(np.zeros(6))
        self.world.setTime(0.0)
        self.moved()
        if self.joint_friction is not None:
            self.joint_friction.reset()
        self.tracker.reset()

    def observe(self, h: float) -> None:
        self.tracker.observe(self.world.getTime())

    def metrics(self) -> dict:
        return self.tracker.metrics()

    def target_position(self) -> np.ndarray | None:
        if self.bottle is None:
            return None
        return self.bottle.getPositions()[3:]  # a free joint's translation: the bottle's origin, its centre

    def in_contact(self, i: int) -> bool:
        """Bone i touched anything at the last step (one dartpy call; the bottle always stands on
        its base, so listing contacts() costs a loop over them every step a hand is near)."""
        return self.world.getLastCollisionResult().inCollision(self.nodes[i])

    def contacts(self) -> list[tuple[str, str]]:
        """Pairs of body-node names in contact after the last step."""
        out = []
        names = self._shape_names  # shape -> bone name, cached: getName() is slow in dartpy
        for c in self.world.getLastCollisionResult().getContacts():
            pair = []
            for obj in (c.collisionObject1, c.collisionObject2):
                shape = obj.getShape()  # a shared_ptr: holding it is safe, and hands back the same object
                name = names.get(shape)
                if name is None:
                    if len(names) > 256:  # shapes not handed back as the same objects: don't grow
                        names.clear()
                    name = names[shape] = obj.getShapeFrame().getName().split("/")[0]
                pair.append(name)
            out.append((pair[0], pair[1]))
        return out

    def bone_velocity(self, i: int) -> np.ndarray:
        return np.asarray(self.nodes[i].getCOMLinearVelocity())

    def bone_com(self, i: int) -> np.ndarray:
        return np.asarray(self.nodes[i].getCOM())

    def positions(self):
        return np.asarray(self.skel.getPositions())

    def velocities(self):
        return np.asarray(self.skel.getVelocities())

    def set_positions(self, q) -> None:
        """Put the skeleton at joint positions q, at rest."""
        self.skel.setPositions(np.asarray(q, dtype=float))
        self.skel.setVelocities(np.zeros(self.skel.getNumDofs()))
        self.moved()

    def generalized_forces(self, tension) -> np.ndarray:
        """The muscles' generalized force (n DOF) at the present pose for tensions (N): J^T of their
        pulls, from the path kernel or (the reference) DART's body Jacobians."""
        tension = np.asarray(tension, dtype=float)
        k = self.paths.kernel
        if k is not None:
            buf = self._now()
            return k.generalized_forces(tension, buf, None, None, self._at)
        force, torque = self.paths.wrench(tension, self.path_state())
        tau = np.zeros(self.skel.getNumDofs())
        for node, f, t in zip(self.nodes, force, torque):
            tau += node.getWorldJacobian(np.zeros(3)).T @ np.concatenate([t, f])
        return tau

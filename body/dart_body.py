"""The DART backend (dartpy 6.20): builds the skeleton of a model file and steps it.

Muscle forces enter as one external force and torque per bone (cleared by DART every step).
Joint friction is DART's Coulomb friction, limits are enforced by its constraint solver.
"""

from __future__ import annotations

import dartpy as dart
import numpy as np

from body.base import Body
from body.model import Bone, BodyModel, rpy_matrix

def _shape(bone: Bone):
    s = bone.shape
    if s.type == "capsule":
        return dart.dynamics.CapsuleShape(s.radius, s.length)
    if s.type == "cylinder":
        return dart.dynamics.CylinderShape(s.radius, s.length)
    if s.type == "sphere":
        return dart.dynamics.SphereShape(s.radius)
    return dart.dynamics.BoxShape(np.array(s.size))


def _shape_rotation(axis: str) -> np.ndarray:
    """DART's capsules and cylinders run along local z; turn z onto the requested axis."""
    if axis == "x":
        return np.array([[0.0, 0, 1], [0, 1, 0], [-1, 0, 0]])
    if axis == "y":
        return np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])
    return np.eye(3)


class DartBody(Body):
    engine = "dart"

    def __init__(self, model: BodyModel):
        super().__init__(model)
        self.world = dart.simulation.World()
        self.world.setGravity(np.array(model.gravity, dtype=float))
        self.skel = dart.dynamics.Skeleton(model.name)
        self.nodes: list = []
        self.joints: list = []
        for bone in model.bones:
            self._add(bone)
        self.skel.setSelfCollisionCheck(False)
        self.world.addSkeleton(self.skel)
        self._q0 = self.skel.getPositions().copy()
        self._time_step = None

    def _add(self, bone: Bone) -> None:
        j = bone.joint
        parent = None if bone.parent == "world" else self.nodes[self.bone_names.index(bone.parent)]
        create = {"weld": self.skel.createWeldJointAndBodyNodePair,
                  "revolute": self.skel.createRevoluteJointAndBodyNodePair,
                  "ball": self.skel.createBallJointAndBodyNodePair}[j.type]
        joint, node = create(parent) if parent is not None else create()
        joint.setName(f"{bone.name}_joint")
        node.setName(bone.name)
        joint.setTransformFromParentBodyNode(dart.math.Isometry3(rpy_matrix(j.rpy), np.array(j.origin, dtype=float)))
        if j.type == "revolute":
            axis = np.array(j.axis, dtype=float)
            joint.setAxis(axis / np.linalg.norm(axis))
        for d in range(j.dofs):
            q0 = j.q0 if isinstance(j.q0, float) else j.q0[d]
            joint.setPosition(d, float(q0))
            joint.setSpringStiffness(d, j.stiffness)
            joint.setRestPosition(d, float(q0) if j.stiffness > 0 else 0.0)
            joint.setDampingCoefficient(d, j.damping)
            joint.setCoulombFriction(d, j.friction)
            if j.lower is not None:
                joint.setPositionLowerLimit(d, j.lower)
            if j.upper is not None:
                joint.setPositionUpperLimit(d, j.upper)
        if j.dofs and (j.lower is not None or j.upper is not None):
            joint.setLimitEnforcement(True)
        moments = np.diag(bone.moments())
        node.setInertia(dart.dynamics.Inertia(bone.mass, np.array(bone.com, dtype=float), moments))
        sn = node.createShapeNode(_shape(bone))
        sn.setRelativeTransform(dart.math.Isometry3(_shape_rotation(bone.shape.axis), np.array(bone.shape.center, dtype=float)))
        sn.createVisualAspect()
        if bone.collide:
            sn.createCollisionAspect()
            sn.createDynamicsAspect()
        self.nodes.append(node)
        self.joints.append(joint)

    def kinematics(self):
        n = len(self.nodes)
        R, p, v, w = np.empty((n, 3, 3)), np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
        for i, node in enumerate(self.nodes):
            m = node.getWorldTransform().matrix()
            R[i], p[i] = m[:3, :3], m[:3, 3]
            v[i] = node.getLinearVelocity()
            w[i] = node.getAngularVelocity()
        return R, p, v, w

    def _apply_and_advance(self, force, torque, h):
        if self._time_step != h:
            self.world.setTimeStep(h)
            self._time_step = h
        zero = np.zeros(3)
        for node, f, t in zip(self.nodes, force, torque):
            if f.any() or t.any():
                node.addExtForce(f, zero, False, True)
                node.addExtTorque(t, False)
        self.world.step()

    def reset(self):
        self.skel.setPositions(self._q0)
        self.skel.setVelocities(np.zeros(self.skel.getNumDofs()))
        self.skel.clearExternalForces()
        self.world.setTime(0.0)
        self._state = None

    def positions(self):
        return np.asarray(self.skel.getPositions())

    def velocities(self):
        return np.asarray(self.skel.getVelocities())

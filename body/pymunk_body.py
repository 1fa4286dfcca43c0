"""The pymunk backend: the same model file, simulated in the x-z plane.

It accepts models whose revolute axes are ±y and whose points lie in the x-z plane (the planar
arm). World x, z map to pymunk x, y; a rotation a in pymunk is a rotation of −a about world y.
Bones welded to the world are static. Joint damping is applied as a torque; Coulomb friction is a
zero-rate motor with the friction as its maximum torque (pymunk's idiom for it).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pymunk

from body.base import Body
from body.model import BodyModel, rpy_matrix
from cosim.errors import InputError


class PymunkBody(Body):
    engine = "pymunk"

    def __init__(self, model: BodyModel, source: Path | str = "model"):
        super().__init__(model)
        self.check_planar(model, source)
        self.space = pymunk.Space()
        self.space.gravity = (model.gravity[0], model.gravity[2])
        self.bodies: list[pymunk.Body] = []
        self._joints: list[tuple[int, int, float, float, object]] = []  # child, parent, sign, damping
        n = len(model.bones)
        R = np.zeros((n, 3, 3))
        p = np.zeros((n, 3))
        for i, bone in enumerate(model.bones):
            j = bone.joint
            par = None if bone.parent == "world" else self.bone_names.index(bone.parent)
            Rp, pp = (np.eye(3), np.zeros(3)) if par is None else (R[par], p[par])
            R[i] = Rp @ rpy_matrix(j.rpy)
            if j.type == "revolute":
                sign = -1.0 if j.axis[1] > 0 else 1.0  # pymunk angle per unit of joint angle
                q0 = float(j.q0 if isinstance(j.q0, float) else j.q0[0])
                R[i] = R[i] @ _roty(-sign * q0)
            p[i] = pp + Rp @ np.array(j.origin)
            static = par is None and j.type == "weld" or (par is not None and j.type == "weld"
                                                          and self.bodies[par].body_type == pymunk.Body.STATIC)
            if static:
                body = pymunk.Body(body_type=pymunk.Body.STATIC)
            else:
                body = pymunk.Body(bone.mass, bone.moments()[1])
                body.center_of_gravity = (bone.com[0], bone.com[2])
            body.angle = float(np.arctan2(R[i][2, 0], R[i][0, 0]))  # before position: pymunk turns about the cog
            body.position = (p[i][0], p[i][2])
            self.space.add(body)
            self.bodies.append(body)
            if par is None:
                continue
            parent = self.bodies[par]
            world_anchor = (p[i][0], p[i][2])
            if j.type == "weld":
                if not static:
                    self.space.add(pymunk.PivotJoint(parent, body, world_anchor),
                                   pymunk.GearJoint(parent, body, body.angle - parent.angle, 1.0))
                continue
            pivot = pymunk.PivotJoint(parent, body, world_anchor)
            pivot.collide_bodies = False
            self.space.add(pivot)
            rest = body.angle - parent.angle - sign * q0
            if j.lower is not None or j.upper is not None:
                lo = -1e3 if j.lower is None else j.lower
                hi = 1e3 if j.upper is None else j.upper
                lo_a, hi_a = sorted((rest + sign * lo, rest + sign * hi))
                self.space.add(pymunk.RotaryLimitJoint(parent, body, lo_a, hi_a))
            if j.friction > 0:
                motor = pymunk.SimpleMotor(parent, body, 0.0)
                motor.max_force = j.friction
                self.space.add(motor)
            self._joints.append((i, par, sign, j.damping, rest))
        self._init = [(b.position, b.angle) for b in self.bodies]

    @staticmethod
    def check_planar(model: BodyModel, source) -> None:
        """Refuse (as bad input) what a planar engine cannot simulate."""
        for i, b in enumerate(model.bones):
            j = b.joint
            if j.type == "ball":
                raise InputError(source, f"bones[{i}].joint.type", "the pymunk engine is planar: expected weld or revolute, got ball")
            if j.type == "revolute" and (abs(j.axis[0]) > 1e-12 or abs(j.axis[2]) > 1e-12):
                raise InputError(source, f"bones[{i}].joint.axis", f"the pymunk engine is planar: expected an axis along y, got {list(j.axis)}")
            if any(abs(a) > 1e-12 for a in (j.rpy[0], j.rpy[2])):
                raise InputError(source, f"bones[{i}].joint.rpy", "the pymunk engine is planar: expected rotation about y only")

    def kinematics(self):
        n = len(self.bodies)
        R, p, v, w = np.zeros((n, 3, 3)), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
        for i, b in enumerate(self.bodies):
            R[i] = _roty(-b.angle)
            p[i] = (b.position.x, 0.0, b.position.y)
            vel = b.velocity_at_local_point((0.0, 0.0))
            v[i] = (vel.x, 0.0, vel.y)
            w[i] = (0.0, -b.angular_velocity, 0.0)
        return R, p, v, w

    def _apply_and_advance(self, force, torque, h):
        for i, b in enumerate(self.bodies):
            if b.body_type != pymunk.Body.DYNAMIC:
                continue
            # A force F at the origin plus torque τ about it: pymunk applies forces at the centre of
            # gravity, so move F there and correct the torque.
            fx, fz = force[i][0], force[i][2]
            b.apply_force_at_local_point((fx * np.cos(-b.angle) - fz * np.sin(-b.angle),
                                          fx * np.sin(-b.angle) + fz * np.cos(-b.angle)), (0.0, 0.0))
            b.torque += -torque[i][1]
        for child, par, sign, damping, _ in self._joints:
            if damping:
                c, pa = self.bodies[child], self.bodies[par]
                t = -damping * (c.angular_velocity - pa.angular_velocity)
                c.torque += t
                if pa.body_type == pymunk.Body.DYNAMIC:
                    pa.torque -= t
        self.space.step(h)

    def reset(self):
        for b, (pos, ang) in zip(self.bodies, self._init):
            b.angle, b.position = ang, pos
            b.velocity, b.angular_velocity = (0.0, 0.0), 0.0
            b.force, b.torque = (0.0, 0.0), 0.0
        self._state = None

    def positions(self):
        q = []
        for child, par, sign, _, rest in self._joints:
            q.append((self.bodies[child].angle - self.bodies[par].angle - rest) / sign)
        return np.array(q)

    def velocities(self):
        return np.array([(self.bodies[c].angular_velocity - self.bodies[p].angular_velocity) / s
                         for c, p, s, _, _ in self._joints])


def _roty(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])

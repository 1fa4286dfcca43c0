"""The pymunk backend: the same model file, simulated in the x-z plane.

It accepts models whose revolute axes are ±y and whose points lie in the x-z plane (the planar
arm). World x, z map to pymunk x, y; a rotation a in pymunk is a rotation of −a about world y.
Bones welded to the world are static. Joint damping is applied as a torque; Coulomb friction is a
zero-rate motor with the friction as its maximum torque (pymunk's idiom for it).

Collisions: bones marked `collide` get their shape's side view (capsule -> rounded segment, box
-> box, sphere -> circle, a cylinder -> its rectangle, or a circle if along y); the robot's
shapes never collide with each other (one shape group), only with the target. The target is the
bottle-on-base idea in 2D: a free box 2 radius x height standing on a static box, in y = 0.
`reset()` rebuilds the whole space (a few bodies: well under a millisecond), so no cached
contact or solver state survives from the previous trial: resets are bit-exact.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pymunk

from body.base import Body
from body.cpaths import kinematics_views
from body.model import BodyModel, Target, rpy_matrix
from common.errors import InputError


class PymunkBody(Body):
    engine = "pymunk"

    def __init__(
        self, model: BodyModel, source: Path | str = "model", target: Target | None = None, seed: int = 0
    ):
        super().__init__(model)
        self.check_planar(model, source)
        self.target_spec = target
        self.target_center = None if target is None else self._planar(target.place(seed, planar=True))
        self._trig = None  # the bones' cos and sin of -angle at the present pose (_pose)
        self._build()
        from body.task import Tracker

        self.tracker = Tracker(self)

    @staticmethod
    def _planar(center) -> np.ndarray:
        c = np.array(center, dtype=float).reshape(3)
        c[1] = 0.0
        return c

    def _build(self) -> None:
        model = self.model
        self.space = pymunk.Space()
        self.space.gravity = (model.gravity[0], model.gravity[2])
        self.time = 0.0
        self.bodies: list[pymunk.Body] = []
        self._joints: list[tuple[int, int, float, float, object]] = []  # child, parent, sign, damping
        self._shape_bone: dict = {}
        robot = pymunk.ShapeFilter(group=1)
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
            static = (
                par is None
                and j.type == "weld"
                or (par is not None and j.type == "weld" and self.bodies[par].body_type == pymunk.Body.STATIC)
            )
            if static:
                body = pymunk.Body(body_type=pymunk.Body.STATIC)
            else:
                body = pymunk.Body(bone.mass, bone.moments()[1])
                body.center_of_gravity = (bone.com[0], bone.com[2])
            body.angle = float(
                np.arctan2(R[i][2, 0], R[i][0, 0])
            )  # before position: pymunk turns about the cog
            body.position = (p[i][0], p[i][2])
            self.space.add(body)
            self.bodies.append(body)
            if bone.collide:
                shape = _bone_shape(body, bone)
                shape.filter = robot
                shape.friction = 0.8
                self.space.add(shape)
                self._shape_bone[shape] = bone.name
            if par is None:
                continue
            parent = self.bodies[par]
            world_anchor = (p[i][0], p[i][2])
            if j.type == "weld":
                if not static:
                    self.space.add(
                        pymunk.PivotJoint(parent, body, world_anchor),
                        pymunk.GearJoint(parent, body, body.angle - parent.angle, 1.0),
                    )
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
        self._dynamic = [i for i, b in enumerate(self.bodies) if b.body_type == pymunk.Body.DYNAMIC]
        self._dampers = [(c, par, d) for c, par, _, d, _ in self._joints if d]  # child, parent, damping
        self.bottle = None
        if self.target_spec is not None:
            self._add_target(self.target_spec, self.target_center)

    def _add_target(self, t: Target, center: np.ndarray) -> None:
        """A static base box with a free bottle (a 2 radius x height box) standing on it, centred at
        `center`."""
        cx, cz = float(center[0]), float(center[2])
        bx, bz = t.base_size[0], t.base_size[2]
        base = pymunk.Body(body_type=pymunk.Body.STATIC)
        base.position = (cx, cz - t.height / 2 - bz / 2)
        base_shape = pymunk.Poly.create_box(base, (bx, bz))
        w, hgt = 2 * t.radius, t.height
        bottle = pymunk.Body(t.mass, pymunk.moment_for_box(t.mass, (w, hgt)))
        bottle.position = (cx, cz)
        bottle_shape = pymunk.Poly.create_box(bottle, (w, hgt))
        for sh in (base_shape, bottle_shape):
            sh.friction = 0.8
        self.space.add(base, base_shape, bottle, bottle_shape)
        self._shape_bone[bottle_shape] = "target"
        self._shape_bone[base_shape] = "target_base"
        self.bottle = bottle

    def set_target(self, center) -> None:
        """Move the base and the bottle (upright, at rest) so the bottle's centre is at `center`
        (its y is dropped: the planar engine lives in y = 0)."""
        if self.target_spec is None:
            super().set_target(center)
        self.target_center = self._planar(center)
        self.reset()

    @staticmethod
    def check_planar(model: BodyModel, source) -> None:
        """Refuse (as bad input) what a planar engine cannot simulate."""
        for i, b in enumerate(model.bones):
            j = b.joint
            if j.type not in ("weld", "revolute"):
                raise InputError(
                    source,
                    f"bones[{i}].joint.type",
                    f"the pymunk engine is planar: expected weld or revolute, got {j.type}",
                )
            if b.shape is None or b.mass == 0:
                raise InputError(
                    source, f"bones[{i}]", "the pymunk engine needs a shape and a mass on every bone"
                )
            if j.type == "revolute" and (abs(j.axis[0]) > 1e-12 or abs(j.axis[2]) > 1e-12):
                raise InputError(
                    source,
                    f"bones[{i}].joint.axis",
                    f"the pymunk engine is planar: expected an axis along y, got {list(j.axis)}",
                )
            if any(abs(a) > 1e-12 for a in (j.rpy[0], j.rpy[2])):
                raise InputError(
                    source,
                    f"bones[{i}].joint.rpy",
                    "the pymunk engine is planar: expected rotation about y only",
                )

    def _pose(self) -> np.ndarray:
        """The bones' R, p, v, w in one flat array (body.cpaths.kinematics_views' layout), from one
        pass over the bodies' getters; a bone's R is _roty(-angle) with numpy's cos and sin, as
        _roty takes them, and the step's forces reuse those (`_trig`, until moved())."""
        bodies = self.bodies
        a = -np.array([b.angle for b in bodies])
        self._trig = cos, sin = np.cos(a).tolist(), np.sin(a).tolist()
        R, p, v, w = [], [], [], []
        for b, c, s in zip(bodies, cos, sin):
            R += (c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
            x, y = b.position
            p += (x, 0.0, y)
            x, y = b.velocity_at_local_point((0.0, 0.0))
            v += (x, 0.0, y)
            w += (0.0, -b.angular_velocity, 0.0)
        return np.array(R + p + v + w)

    def kinematics(self):
        return kinematics_views(self._pose(), len(self.bodies))

    def _now(self) -> np.ndarray:
        """The path kernel's buffer at the present pose, from the flat pose without four arrays' checks."""
        if self._buf is None:
            self._buf = self.paths.kernel.buffer_at(self._pose())
        return self._buf

    def moved(self) -> None:
        super().moved()
        self._trig = None

    def _apply_and_advance(self, force, torque, h):
        bodies = self.bodies
        force, torque = force.tolist(), torque.tolist()
        if self._trig is None:  # not read at this pose yet
            self._pose()
        cos, sin = self._trig
        tq = {}  # body -> its torque, summed here in the order pymunk's += summed it
        for i in self._dynamic:
            # A force F at the origin plus torque τ about it: pymunk applies forces at the centre of
            # gravity, so move F there and correct the torque.
            b, c, s = bodies[i], cos[i], sin[i]
            fx, fz = force[i][0], force[i][2]
            b.apply_force_at_local_point((fx * c - fz * s, fx * s + fz * c), (0.0, 0.0))
            tq[i] = b.torque + -torque[i][1]
        for child, par, damping in self._dampers:
            t = -damping * (bodies[child].angular_velocity - bodies[par].angular_velocity)
            if child in tq:  # a static or kinematic bone takes no torque
                tq[child] += t
            if par in tq:
                tq[par] -= t
        for i, t in tq.items():
            bodies[i].torque = t
        self.space.step(h)
        self._trig = None

    def reset(self):
        self._build()
        self.moved()
        self.tracker.reset()

    def observe(self, h: float) -> None:
        self.time += h
        self.tracker.observe(self.time)

    def metrics(self) -> dict:
        return self.tracker.metrics()

    def target_position(self) -> np.ndarray | None:
        if self.bottle is None:
            return None
        x, z = self.bottle.position
        return np.array([x, 0.0, z])

    def contacts(self) -> list[tuple[str, str]]:
        """Pairs of names (bones, 'target', 'target_base') of shapes touching the bottle after the last
        step."""
        out = []
        if self.bottle is None:
            return out

        def visit(arb):
            if arb.contact_point_set.points:
                a, b = arb.shapes
                out.append((self._shape_bone.get(a, "?"), self._shape_bone.get(b, "?")))

        self.bottle.each_arbiter(visit)
        return out

    def bone_com(self, i: int) -> np.ndarray:
        b = self.bodies[i]
        c = b.local_to_world(b.center_of_gravity)
        return np.array([c.x, 0.0, c.y])

    def bone_velocity(self, i: int) -> np.ndarray:
        v = self.bodies[i].velocity  # that of the centre of gravity
        return np.array([v.x, 0.0, v.y])

    def positions(self):
        q = []
        for child, par, sign, _, rest in self._joints:
            q.append((self.bodies[child].angle - self.bodies[par].angle - rest) / sign)
        return np.array(q)

    def velocities(self):
        return np.array(
            [
                (self.bodies[c].angular_velocity - self.bodies[p].angular_velocity) / s
                for c, p, s, _, _ in self._joints
            ]
        )


def _roty(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _bone_shape(body: pymunk.Body, bone) -> pymunk.Shape:
    """The side view (x-z) of a bone's shape, in the bone's frame (pymunk local = bone x, z)."""
    s = bone.shape
    cx, cz = s.center[0], s.center[2]
    if s.type == "sphere" or (s.type in ("capsule", "cylinder") and s.axis == "y"):
        return pymunk.Circle(body, s.radius, (cx, cz))
    if s.type == "capsule":
        d = (s.length / 2, 0.0) if s.axis == "x" else (0.0, s.length / 2)
        return pymunk.Segment(body, (cx - d[0], cz - d[1]), (cx + d[0], cz + d[1]), s.radius)
    if s.type == "cylinder":
        w, h = (s.length, 2 * s.radius) if s.axis == "x" else (2 * s.radius, s.length)
    else:
        w, h = s.size[0], s.size[2]
    return pymunk.Poly(
        body,
        [
            (cx - w / 2, cz - h / 2),
            (cx + w / 2, cz - h / 2),
            (cx + w / 2, cz + h / 2),
            (cx - w / 2, cz + h / 2),
        ],
    )

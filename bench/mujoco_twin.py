"""A body model as MuJoCo would step it: the same bones, joints, masses, limits, springs, dampers,
joint friction, contacts and target, the muscle paths as spatial tendons pulled by their tensions.

For `bench/realtime.py --mujoco`: a user's alternative, side by side. Where the two engines differ
by design it is said here: a ball joint's limit is MuJoCo's cone (the largest angle the platform's
per-component bound allows on every axis); a tendon wraps a sphere or cylinder the shorter way
(MuJoCo's choice without side sites); contacts are MuJoCo's soft ones. Needs `mujoco` (the `bench`
extra); weld, revolute and ball joints only.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from body.dart_body import z_onto
from body.model import BodyModel, rpy_matrix


def _vec(v) -> str:
    return " ".join(repr(float(x)) for x in v)


def _quat(R) -> str:
    import mujoco

    q = np.empty(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, dtype=float).reshape(9))
    return _vec(q)


def _geom(parent: ET.Element, shape, name: str, collide: bool) -> None:
    g = ET.SubElement(parent, "geom", name=name, pos=_vec(shape.center))
    g.set("contype", "1" if collide else "0")
    g.set("conaffinity", "1" if collide else "0")
    g.set("mass", "0")  # the bone's inertial holds its mass
    if shape.type == "sphere":
        g.set("type", "sphere")
        g.set("size", repr(shape.radius))
    elif shape.type == "box":
        g.set("type", "box")
        g.set("size", _vec(np.asarray(shape.size) / 2))
    else:  # capsule or cylinder: along the shape's axis
        g.set("type", shape.type)
        g.set("size", _vec((shape.radius, shape.length / 2)))
        g.set("quat", _quat(z_onto(np.asarray(shape.direction()))))


def mjcf(model: BodyModel, step: float, target=None, target_center=None) -> str:
    """The model as an MJCF document stepped at `step`, with the target (bottle and base) at its centre."""
    root = ET.Element("mujoco", model=model.name)
    ET.SubElement(root, "option", timestep=repr(step), gravity=_vec(model.gravity))
    world = ET.SubElement(root, "worldbody")
    bodies = {"world": world}
    for bone in model.bones:
        j = bone.joint
        if j.type not in ("weld", "revolute", "ball"):
            raise ValueError(f"bone {bone.name}: the MuJoCo twin takes weld, revolute and ball joints")
        el = ET.SubElement(
            bodies[bone.parent], "body", name=bone.name, pos=_vec(j.origin), quat=_quat(rpy_matrix(j.rpy))
        )
        bodies[bone.name] = el
        if bone.mass > 0:
            I_ = bone.inertia_matrix()
            six = (I_[0, 0], I_[1, 1], I_[2, 2], I_[0, 1], I_[0, 2], I_[1, 2])
            ET.SubElement(el, "inertial", pos=_vec(bone.com), mass=repr(bone.mass), fullinertia=_vec(six))
        if j.type != "weld":
            jt = ET.SubElement(
                el, "joint", name=f"{bone.name}_joint", type="hinge" if j.dofs == 1 else "ball"
            )
            if j.type == "revolute":
                jt.set("axis", _vec(np.asarray(j.axis) / np.linalg.norm(j.axis)))
            jt.set("damping", repr(j.damping))
            jt.set("stiffness", repr(j.stiffness))
            jt.set("frictionloss", repr(j.friction))
            if j.lower is not None or j.upper is not None:
                lo, hi = (
                    j.lower if j.lower is not None else -math.pi,
                    j.upper if j.upper is not None else math.pi,
                )
                jt.set("limited", "true")
                jt.set("range", _vec((lo, hi) if j.dofs == 1 else (0.0, min(abs(lo), abs(hi)))))
        if bone.shape is not None:
            _geom(el, bone.shape, f"{bone.name}/shape", bone.collide)
    contact = ET.SubElement(root, "contact")
    for a, b in model.no_collide:
        ET.SubElement(contact, "exclude", body1=a, body2=b)
    if target is not None:
        c = np.asarray(target_center, dtype=float)
        top = c[2] - target.height / 2
        base = np.array([c[0], c[1], top - target.base_size[2] / 2])
        ET.SubElement(world, "geom", name="target_base", type="box", pos=_vec(base),
                      size=_vec(np.asarray(target.base_size) / 2))  # fmt: skip
        bottle = ET.SubElement(world, "body", name="target", pos=_vec(c))
        ET.SubElement(bottle, "freejoint", name="target_joint")
        i_across = target.mass * (3 * target.radius**2 + target.height**2) / 12
        i_axis = 0.5 * target.mass * target.radius**2
        ET.SubElement(bottle, "inertial", pos="0 0 0", mass=repr(target.mass),
                      diaginertia=_vec((i_across, i_across, i_axis)))  # fmt: skip
        ET.SubElement(bottle, "geom", name="target/shape", type="cylinder", mass="0",
                      size=_vec((target.radius, target.height / 2)))  # fmt: skip
    _tendons(root, model, bodies)
    return ET.tostring(root, encoding="unicode")


def _tendons(root: ET.Element, model: BodyModel, bodies: dict) -> None:
    """Each muscle a spatial tendon through sites at its points, wrapping its wrap surfaces; a motor
    on each (its control the force along the tendon: minus the tension)."""
    tendons, actuators = ET.SubElement(root, "tendon"), ET.SubElement(root, "actuator")
    for m in model.muscles:
        sp = ET.SubElement(tendons, "spatial", name=m.name)
        for k, p in enumerate(m.path):
            if p.wrap is None:
                site = f"{m.name}/{k}"
                ET.SubElement(bodies[p.bone], "site", name=site, pos=_vec(p.at))
                ET.SubElement(sp, "site", site=site)
                continue
            w, geom = p.wrap, f"{m.name}/wrap{k}"
            g = ET.SubElement(bodies[w.bone], "geom", name=geom, pos=_vec(w.center), contype="0",
                              conaffinity="0", mass="0", group="3")  # fmt: skip
            if w.type == "sphere":
                g.set("type", "sphere")
                g.set("size", repr(w.radius))
            else:
                g.set("type", "cylinder")
                g.set("size", _vec((w.radius, 1.0)))  # the platform's cylinder is infinite
                g.set("quat", _quat(z_onto(np.asarray(w.axis) / np.linalg.norm(w.axis))))
            ET.SubElement(sp, "geom", geom=geom)
        ET.SubElement(actuators, "general", name=m.name, tendon=m.name, ctrllimited="false", gainprm="1")


class MujocoTwin:
    """A DART body's twin in MuJoCo, started where the DART skeleton stands."""

    def __init__(self, body, step: float):
        import mujoco

        self.mj = mujoco
        target = body.target_spec if body.bottle is not None else None
        center = body.target_center if target is not None else None
        self.model = mujoco.MjModel.from_xml_string(mjcf(body.model, step, target, center))
        self.data = mujoco.MjData(self.model)
        q0 = [
            np.broadcast_to(np.atleast_1d(np.asarray(j.q0, dtype=float)) * (j.stiffness > 0), (j.dofs,))
            for j in (b.joint for b in body.model.bones)
            if j.dofs
        ]
        self._set(self.model.qpos_spring, None, np.concatenate(q0), None)  # DART's rest positions
        self.set_state(body.skel.getPositions(), body.skel.getVelocities())

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        """The skeleton at DART's joint positions and velocities (the bottle where it stands)."""
        self._set(self.data.qpos, self.data.qvel, q, qd)
        self.mj.mj_forward(self.model, self.data)

    def _set(self, qpos, qvel, q: np.ndarray, qd: np.ndarray | None) -> None:
        """MuJoCo's qpos (and qvel) of the skeleton's joints from DART's q (rotation vectors for
        balls) and qd."""
        m, i = self.model, 0
        for jid in range(m.njnt):
            a, v = m.jnt_qposadr[jid], m.jnt_dofadr[jid]
            if m.jnt_type[jid] == self.mj.mjtJoint.mjJNT_HINGE:
                qpos[a] = q[i]
                if qvel is not None:
                    qvel[v] = qd[i]
                i += 1
            elif m.jnt_type[jid] == self.mj.mjtJoint.mjJNT_BALL:
                r = np.asarray(q[i : i + 3], dtype=float)
                angle = float(np.linalg.norm(r))
                quat = np.array([1.0, 0.0, 0.0, 0.0])
                if angle > 0:
                    self.mj.mju_axisAngle2Quat(quat, r / angle, angle)
                qpos[a : a + 4] = quat
                if qvel is not None:
                    qvel[v : v + 3] = qd[i : i + 3]
                i += 3

    def step(self, tension: np.ndarray) -> None:
        self.data.ctrl[:] = -np.asarray(tension)
        self.mj.mj_step(self.model, self.data)

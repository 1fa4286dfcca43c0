"""An OpenSim model as the platform's body model: `to_body_model(read_osim(path))`.

Each OpenSim joint becomes a chain of one-DOF joints, one per coordinate, as OpenSim composes a
joint's motion: the translations along their axes in the parent frame first, then the rotations
about their axes one after the other (each axis turned by the rotations before it); between two of
them a massless bone. A coordinate is its joint position times the |slope| of its linear function
(the axis flipped for a negative slope); intercepts, constant axes and locked coordinates are built
into the joint frames. The ground stands in the platform's z-up world (`standing`: OpenSim's y up
becomes z). A body's bone frame is its joint's child frame (after the chain), so its
centre of mass, inertia and path points are carried into that frame. Each body is drawn as a
capsule from its joint to its children's joints (or through its centre of mass).

What the platform cannot yet simulate as OpenSim does raises a one-line `InputError` naming the
file, the element and what is supported.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from pydantic import ValidationError

import body.osim.types as t
from body.model import (
    BodyModel,
    Bone,
    Condition,
    Coordinate,
    Coupler,
    Curve,
    Hill,
    Joint,
    LimitForce,
    Moving,
    Muscle,
    PathPoint,
    PathWrap,
    Surface,
    capsule_to,
    matrix_rpy,
    rotated_inertia,
)
from common.errors import InputError
from common.yamlio import validation_error

X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
#: The joints of fixed axes, as OpenSim defines them: per coordinate, rotation or translation and axis
STANDARD_AXES = {
    "WeldJoint": (),
    "PinJoint": (("rotation", Z),),
    "SliderJoint": (("translation", X),),
    "UniversalJoint": (("rotation", X), ("rotation", Y)),
    "GimbalJoint": (("rotation", X), ("rotation", Y), ("rotation", Z)),
    "PlanarJoint": (("rotation", Z), ("translation", X), ("translation", Y)),
    "BallJoint": (("rotation", X), ("rotation", Y), ("rotation", Z)),
    "FreeJoint": (("rotation", X), ("rotation", Y), ("rotation", Z))
    + (("translation", X), ("translation", Y), ("translation", Z)),
}
SUPPORTED_JOINTS = (*STANDARD_AXES, "CustomJoint")
#: Joints whose rotations' speeds are the angular velocity in the parent frame (Simbody's Ball, Free)
SPIN_JOINTS = ("BallJoint", "FreeJoint")
SUPPORTED_POINTS = ("PathPoint", "ConditionalPathPoint", "MovingPathPoint")
SUPPORTED_WRAPS = ("WrapCylinder", "WrapSphere", "WrapEllipsoid")


def to_body_model(m: t.OsimModel) -> BodyModel:
    """The platform's body model of an OpenSim model (bad or unsupported input: InputError)."""
    return _Translation(m).model()


def standing(gravity) -> np.ndarray:
    """The rotation standing a model up in the platform's z-up world: OpenSim's y up (x forward, z
    to the right) to z up, x kept forward; any other up (against gravity) turned the shortest way
    onto z; none without gravity."""
    g = np.asarray(gravity, dtype=float)
    n = float(np.linalg.norm(g))
    if n == 0.0:
        return np.eye(3)
    up = -g / n
    if up[1] > 1 - 1e-9:
        return np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    v, c = np.cross(up, (0.0, 0.0, 1.0)), float(up[2])
    if c < -1 + 1e-12:
        return np.diag([1.0, -1.0, -1.0])
    K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + K + K @ K / (1 + c)


def _rot(axis, angle: float) -> np.ndarray:
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def body_fixed_xyz(angles) -> np.ndarray:
    """OpenSim's orientation of a frame: body-fixed X, then Y, then Z rotations."""
    return _rot(X, angles[0]) @ _rot(Y, angles[1]) @ _rot(Z, angles[2])


class _Frame:
    """A rigid transform (R, p): a point x in the frame is R x + p outside it."""

    def __init__(self, R=None, p=None):
        self.R = np.eye(3) if R is None else np.asarray(R, dtype=float)
        self.p = np.zeros(3) if p is None else np.asarray(p, dtype=float)

    def __matmul__(self, other: _Frame) -> _Frame:
        return _Frame(self.R @ other.R, self.R @ other.p + self.p)

    def inverse(self) -> _Frame:
        return _Frame(self.R.T, -self.R.T @ self.p)

    def point(self, x) -> tuple[float, float, float]:
        return tuple(float(v) for v in self.R @ np.asarray(x, dtype=float) + self.p)


class _Translation:
    def __init__(self, m: t.OsimModel):
        self.m = m
        self.stand = _Frame(standing(m.gravity))  # the ground in the platform's z-up world
        self.bone_of: dict[str, tuple[str, _Frame]] = {"/ground": ("world", self.stand)}  # base -> bone, X
        self.bones: list[Bone] = []
        self.coordinates: list[Coordinate] = []
        self.locked: dict[str, float] = {}
        self.joint_origin: dict[str, list[np.ndarray]] = {}  # body -> its children's joints, in its bone
        self.axis_couplers: list[Coupler] = []  # the axes a function of a coordinate drives
        self.virtual: set[str] = set()  # coordinates of no DOF: their couplers' composites drive axes
        self.hidden: dict[str, tuple[str, str]] = {}  # their coordinates: name -> (kind, joint)

    def error(self, element: str, expected: str) -> InputError:
        return InputError(self.m.file, element, expected)

    def model(self) -> BodyModel:
        m = self.m
        self.check_supported()
        for j in self.tree_order():
            self.add_joint(j)
        muscles = [self.muscle(mu) for mu in m.muscles]
        bones = [self.with_shape(b) for b in self.bones]
        try:
            return self.body_model(m, bones, muscles)
        except ValidationError as e:  # what the translation cannot express (the first fault)
            raise validation_error(Path(m.file), e) from None

    def body_model(self, m: t.OsimModel, bones: list, muscles: list) -> BodyModel:
        couplers = self.couplers()
        bones, coordinates = self.assembled(bones, couplers)
        return BodyModel(
            name=m.name or "osim",
            gravity=tuple(float(v) for v in self.stand.R @ np.asarray(m.gravity, dtype=float)),
            bones=bones,
            muscles=muscles,
            coordinates=coordinates,
            locked=self.locked,
            limit_forces=self.limit_forces(),
            couplers=couplers,
        )

    def assembled(self, bones: list[Bone], couplers: list[Coupler]) -> tuple[list[Bone], list[Coordinate]]:
        """The bones and coordinates with each coupled coordinate's default on its coupler's line, as
        OpenSim assembles the default pose."""
        coords = {c.name: c for c in self.coordinates}
        for c in couplers:
            dep = coords[c.dependent]
            coords[c.dependent] = dep.model_copy(update={"default": c.at(coords[c.independent].default)[0]})
        by_bone = {b.name: i for i, b in enumerate(bones)}
        for c in couplers:
            dep = coords[c.dependent]
            i = by_bone[dep.bone]
            j = bones[i].joint
            q0 = list(j.q0) if isinstance(j.q0, tuple) else [j.q0]
            q0[dep.dof] = dep.scale * dep.default
            bones[i] = bones[i].model_copy(
                update={"joint": j.model_copy(update={"q0": tuple(q0) if len(q0) > 1 else q0[0]})}
            )
        return bones, list(coords.values())

    # -- what can be imported ------------------------------------------------------------------------

    def check_supported(self) -> None:
        m = self.m

        for j in m.joints:
            where = f"JointSet/{j.type}[{j.name}]"
            if j.type not in SUPPORTED_JOINTS:
                raise self.error(where, f"supported joints: {', '.join(SUPPORTED_JOINTS)}")
            for c in j.coordinates:
                if c.prescribed:
                    raise self.error(f"{where}/coordinates/Coordinate[{c.name}]/prescribed", "expected false")
        for mu in m.muscles:
            where = f"ForceSet/{mu.type}[{mu.name}]/GeometryPath"
            for p in mu.path.points:
                if p.type not in SUPPORTED_POINTS:
                    raise self.error(
                        f"{where}/PathPointSet/{p.type}[{p.name}]",
                        f"supported path points: {', '.join(SUPPORTED_POINTS)} (others not yet)",
                    )
            objects = {w.name: w for w in m.wrap_objects}
            for w in mu.path.wraps:
                o = objects.get(w.wrap_object)
                if o is None:
                    raise self.error(
                        f"{where}/PathWrapSet/PathWrap[{w.name}]/wrap_object", "expected a wrap object"
                    )
                if o.type not in SUPPORTED_WRAPS:
                    raise self.error(
                        f"{where}/PathWrapSet/PathWrap[{w.name}]",
                        f"wrapping over a {o.type} is not supported yet ({', '.join(SUPPORTED_WRAPS)} are)",
                    )

    def tree_order(self) -> list[t.Joint]:
        """The joints, each after the joint of its parent body."""
        m, placed, out = self.m, {"/ground"}, []
        pending = list(m.joints)
        while pending:
            ready = [j for j in pending if m.base_of(j.parent_frame).path in placed]
            if not ready:
                j = pending[0]
                raise self.error(
                    f"JointSet/{j.type}[{j.name}]", "expected the joints to form a tree rooted at the ground"
                )
            for j in ready:
                child = m.base_of(j.child_frame)
                if child.path in placed:
                    raise self.error(
                        f"JointSet/{j.type}[{j.name}]/socket_child_frame",
                        f"expected a body no other joint moves, got {child.path}",
                    )
                placed.add(child.path)
                out.append(j)
                pending.remove(j)
        return out

    # -- frames -------------------------------------------------------------------------------------

    def on_base(self, frame: str) -> _Frame:
        """A frame's transform in its body's (or the ground's) frame."""
        f = self.m.frames[frame]
        X_ = _Frame()
        while isinstance(f, t.PhysicalOffsetFrame):
            X_ = _Frame(body_fixed_xyz(f.orientation), f.translation) @ X_
            f = self.m.frames[f.parent]
        return X_

    def in_bone(self, frame: str) -> tuple[str, _Frame]:
        """The bone a frame is fixed to and the frame's transform in that bone's frame."""
        bone, X_bone_base = self.bone_of[self.m.base_of(frame).path]
        return bone, X_bone_base @ self.on_base(frame)

    # -- joints -------------------------------------------------------------------------------------

    def axes(self, j: t.Joint) -> list[tuple[str, tuple, str | None, float, float]]:
        """(rotation|translation, axis, coordinate or None, slope, intercept) in OpenSim's order of
        composition: translations (in the parent frame), then rotations (one after the other).

        A coordinate's own DOF is the first axis it drives by a line. Any other axis a coordinate
        drives (by a spline, say, or by a second line) gets a coordinate of its own, `<joint>_<axis>`,
        held on that function of the driving coordinate by a coupler (`self.axis_couplers`)."""
        from body.curves import evaluate

        where = f"JointSet/{j.type}[{j.name}]"
        if j.type != "CustomJoint":
            std = [
                (kind, axis, c.name, 1.0, 0.0)
                for (kind, axis), c in zip(STANDARD_AXES[j.type], j.coordinates)
            ]
            return [a for a in std if a[0] == "translation"] + [a for a in std if a[0] == "rotation"]
        own = {}  # coordinate -> the axis that is its DOF
        for a in j.spatial_transform:
            f = self.linear(a.function)
            if a.coordinates and isinstance(f, t.LinearFunction) and f.slope != 0.0:
                own.setdefault(a.coordinates[0], a.name)
        out = []
        for a in j.spatial_transform:
            here = f"{where}/SpatialTransform/{a.name}"
            kind = "rotation" if a.name.startswith("rotation") else "translation"
            if len(a.coordinates) > 1:
                raise self.error(f"{here}/coordinates", f"expected one coordinate, got {len(a.coordinates)}")
            if not a.coordinates:  # OpenSim takes the function at 0
                out.append((kind, a.axis, None, 0.0, self.curve(a.function, f"{here}/function", False).value))
                continue
            c = a.coordinates[0]
            if own.get(c) == a.name:
                f = self.linear(a.function)
                out.append((kind, a.axis, c, f.slope, f.intercept))
                continue
            function = self.curve(a.function, f"{here}/function", True)
            driver = next((k for k in j.coordinates if k.name == c), None)
            if driver is not None and driver.locked:  # a constant: the function at the locked value
                out.append((kind, a.axis, None, 0.0, evaluate(function, driver.default_value)[0]))
                continue
            if c not in own:  # a coordinate of no DOF of its own: the one a coupler makes it
                held = self.constraint_of(c)
                if held is None:
                    raise self.error(
                        f"{here}/function",
                        f"expected a line of {c} on one of the joint's axes, or a coupler of it",
                    )
                self.virtual.add(c)
                c, function = held[0], Curve(type="composite", outer=function, inner=held[1])
            hidden = f"{j.name}_{a.name}"
            self.axis_couplers.append(Coupler(dependent=hidden, independent=c, function=function))
            self.hidden[hidden] = (kind, j.name)
            out.append((kind, a.axis, hidden, 1.0, 0.0))
        return [a for a in out if a[0] == "translation"] + [a for a in out if a[0] == "rotation"]

    @staticmethod
    def linear(f):
        """A function as a LinearFunction or a Constant where it is one (a MultiplierFunction of
        one included), else as it is."""
        scale = 1.0
        while isinstance(f, t.MultiplierFunction):
            scale, f = scale * f.scale, f.function
        if isinstance(f, t.LinearFunction):
            return t.LinearFunction((scale * f.slope, scale * f.intercept))
        if isinstance(f, t.Constant):
            return t.Constant(scale * f.value)
        return f

    def add_joint(self, j: t.Joint) -> None:
        parent_bone, X_ = self.in_bone(j.parent_frame)
        axes = self.axes(j)
        coords = {c.name: c for c in j.coordinates}
        for name, (kind, joint) in self.hidden.items():
            if joint == j.name:
                motion = "rotational" if kind == "rotation" else "translational"
                coords[name] = t.Coordinate(name=name, joint=joint, motion_type=motion)
        where = f"JointSet/{j.type}[{j.name}]"
        chain = []  # (kind, unit axis, free coordinate or None, slope, value: the intercept or the constant)
        for kind, axis, cname, slope, intercept in axes:
            axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
            c = coords.get(cname)
            if c is not None and slope == 0.0:
                raise self.error(f"{where}/SpatialTransform", f"expected a non-zero slope for {cname}")
            if c is not None and c.locked and j.type in SPIN_JOINTS and kind == "rotation":
                raise self.error(
                    f"{where}/coordinates/Coordinate[{c.name}]/locked",
                    f"a locked rotation of a {j.type} is not supported yet",
                )
            if c is not None and c.locked:
                self.locked[c.name] = c.default_value
                chain.append((kind, axis, None, 0.0, intercept + slope * c.default_value))
            else:
                chain.append((kind, axis, c, slope, intercept))
        child = self.m.base_of(j.child_frame)
        specs, rest = self.joint_specs(chain, X_, j.type in SPIN_JOINTS)
        for k, (frame, kind, axes, dofs) in enumerate(specs):
            last = k == len(specs) - 1
            name = child.name if last else self.unique(f"{j.name}_{dofs[0][0].name}")
            q0 = tuple(scale * c.default_value for c, scale, _ in dofs)
            joint = Joint(
                type=kind,
                origin=tuple(frame.p),
                rpy=matrix_rpy(frame.R),
                axis=tuple(axes[0]),
                axis2=tuple(axes[1]) if kind == "universal" else None,
                q0=q0 if kind == "universal" else q0[0],
            )
            for d, (c, scale, speed) in enumerate(dofs):
                motion = "translational" if kind == "prismatic" else "rotational"
                self.coordinates.append(
                    Coordinate(
                        name=c.name,
                        bone=name,
                        dof=d,
                        scale=scale,
                        motion=motion,
                        default=c.default_value,
                        range=None if c.name in self.hidden else c.range,
                        clamped=c.clamped,
                        speed=speed,
                    )
                )
            if last:
                self.add_body(child, parent_bone, joint, rest)
            else:
                self.bones.append(Bone(name=name, parent=parent_bone, joint=joint, mass=0.0))
                parent_bone = name
        if not specs:
            weld = Joint(type="weld", origin=tuple(rest.p), rpy=matrix_rpy(rest.R))
            self.add_body(child, parent_bone, weld, _Frame())
        self.joint_origin.setdefault(self.m.base_of(j.parent_frame).name, []).append(
            self.in_bone(j.parent_frame)[1].p
        )

    @staticmethod
    def joint_specs(chain: list, X_: _Frame, spin: bool) -> tuple[list, _Frame]:
        """The DART joints of one OpenSim joint's chain, each (frame in the previous, type, axes,
        [(coordinate, scale, speed)]), and the frame the body sits in after the last of them.

        Translations (in the parent frame) come first, one prismatic joint each. Then the rotations:
        a constant turn C before a coordinate's turn is moved after it, C R(a, q) = R(C a, q) C, so
        the coordinates' turns follow one another about turned axes, two to a universal joint, and
        every constant (and intercept) ends up in the body's frame."""
        specs = []
        for kind, axis, c, slope, value in chain:
            if kind != "translation":
                continue
            if c is None:
                X_ = X_ @ _Frame(p=axis * value)
                continue
            specs.append((X_, "prismatic", [axis * math.copysign(1.0, slope)], [(c, abs(slope), "rate")]))
            X_ = _Frame(p=axis * value)  # the intercept, along the same axis
        turns, P = [], np.eye(3)
        for kind, axis, c, slope, value in chain:
            if kind != "rotation":
                continue
            if c is not None:
                turns.append(
                    (P @ axis * math.copysign(1.0, slope), (c, abs(slope), "spin" if spin else "rate"))
                )
            P = P @ _rot(axis, value)
        for k in range(0, len(turns), 2):
            pair = turns[k : k + 2]
            kind = "universal" if len(pair) == 2 else "revolute"
            specs.append((X_ if k == 0 else _Frame(), kind, [a for a, _ in pair], [d for _, d in pair]))
        return specs, (_Frame() if turns else X_) @ _Frame(P)

    def unique(self, name: str) -> str:
        taken = {b.name for b in self.bones} | {b.name for b in self.m.bodies} | {"world"}
        out, k = name, 1
        while out in taken:
            k += 1
            out = f"{name}_{k}"
        return out

    def add_body(self, body: t.Body, parent: str, joint: Joint, rest: _Frame) -> None:
        """The body as a bone whose frame is its joint's, `rest` then its child frame."""
        j = next(j for j in self.m.joints if self.m.base_of(j.child_frame).path == body.path)
        X_bone_body = rest @ self.on_base(j.child_frame).inverse()
        self.bone_of[body.path] = (body.name, X_bone_body)
        mass = body.mass
        self.bones.append(
            Bone(
                name=body.name,
                parent=parent,
                joint=joint,
                mass=mass,
                com=X_bone_body.point(body.mass_center),
                inertia=None if mass == 0 else rotated_inertia(X_bone_body.R, body.inertia),
            )
        )

    def with_shape(self, b: Bone) -> Bone:
        """A bone of an OpenSim body with a capsule from its joint to its children's (or through its
        centre of mass) for the viewer."""
        if (b.mass == 0 and b.name not in self.joint_origin) or b.name == self.m.ground.name:
            return b
        ends = self.joint_origin.get(b.name) or [2 * np.asarray(b.com)]
        return b.model_copy(update={"shape": capsule_to(ends)})

    def couplers(self) -> list[Coupler]:
        """The enforced CoordinateCouplerConstraints (a curve, scaled, of one free coordinate), then
        the couplers of the joints' axes that a function drives (`axes`)."""
        out = []
        for c in self.m.constraints:
            if not c.enforced or c.dependent_coordinate_name in self.virtual:
                continue
            where = f"ConstraintSet/CoordinateCouplerConstraint[{c.name}]"
            if len(c.independent_coordinate_names) != 1:
                raise self.error(
                    f"{where}/independent_coordinate_names", "expected one independent coordinate"
                )
            names = (c.dependent_coordinate_name, c.independent_coordinate_names[0])
            for name in names:
                if name in self.locked:
                    raise self.error(where, f"expected free coordinates, got the locked {name}")
            f = t.MultiplierFunction(c.coupled_coordinates_function, c.scale_factor)
            function = self.curve(f, f"{where}/coupled_coordinates_function", True)
            out.append(Coupler(dependent=names[0], independent=names[1], function=function))
        return out + self.axis_couplers

    def constraint_of(self, name: str) -> tuple[str, Curve] | None:
        """The independent coordinate and the curve of the enforced coupler that holds `name`."""
        for c in self.m.constraints:
            if (
                c.enforced
                and c.dependent_coordinate_name == name
                and len(c.independent_coordinate_names) == 1
            ):
                where = f"ConstraintSet/CoordinateCouplerConstraint[{c.name}]/coupled_coordinates_function"
                f = t.MultiplierFunction(c.coupled_coordinates_function, c.scale_factor)
                return c.independent_coordinate_names[0], self.curve(f, where, True)
        return None

    def limit_forces(self) -> list[LimitForce]:
        """The CoordinateLimitForces of free coordinates, in SI: OpenSim takes degrees for a
        coordinate of rotational motion type, its own units otherwise."""
        motion = {c.name: c.motion_type for c in self.m.coordinates}
        out = []
        for f in self.m.limit_forces:
            if not f.applies_force or f.coordinate in self.locked:
                continue
            if f.upper_stiffness <= 0 or f.lower_stiffness <= 0 or f.transition <= 0:
                raise self.error(
                    f"ForceSet/CoordinateLimitForce[{f.name}]",
                    "expected positive stiffnesses and transition (OpenSim divides by them)",
                )
            w = math.pi / 180 if motion[f.coordinate] == "rotational" else 1.0
            out.append(
                LimitForce(
                    coordinate=f.coordinate,
                    lower=w * f.lower_limit,
                    upper=w * f.upper_limit,
                    k_lower=f.lower_stiffness / w,
                    k_upper=f.upper_stiffness / w,
                    damping=f.damping / w,
                    transition=w * f.transition,
                )
            )
        return out

    # -- muscles ------------------------------------------------------------------------------------

    def muscle(self, mu: t.Muscle) -> Muscle:
        """Its points in their bones' frames (a conditional point on a locked coordinate: there or
        not, once for all), its active wraps as surfaces in their bones' frames."""
        path, kept = [], []
        for k, p in enumerate(mu.path.points):
            when = None
            if p.type == "ConditionalPathPoint":
                name = p.coordinate.rsplit("/", 1)[-1]
                if name in self.locked:
                    lo, hi = p.range
                    if not (lo - 1e-5 <= self.locked[name] <= hi + 1e-5):
                        continue
                else:
                    when = Condition(coordinate=name, range=p.range)
            bone, X_ = self.in_bone(p.parent_frame)
            if p.type == "MovingPathPoint":
                path.append(self.moving_point(mu, p, self.bone_name(bone), X_))
            else:
                path.append(PathPoint(bone=self.bone_name(bone), at=X_.point(p.location), when=when))
            kept.append(k + 1)
        wraps = []
        for w in mu.path.wraps:
            o, frame = self.wrap_object(w.wrap_object)
            rng = None
            if w.range[0] >= 1 or w.range[1] >= 1:  # below 1: the first (last) point, as OpenSim reads it
                first, last = (
                    w.range[0] if w.range[0] >= 1 else 1,
                    w.range[1] if w.range[1] >= 1 else len(mu.path.points),
                )
                lo, hi = (kept.index(i) + 1 if i in kept else None for i in (first, last))
                if lo is None or hi is None:
                    raise self.error(
                        f"ForceSet/{mu.type}[{mu.name}]/GeometryPath/PathWrapSet/PathWrap[{w.name}]/range",
                        "expected its end points not to be conditional points on a locked coordinate",
                    )
                rng = (lo, hi)
            where = f"ForceSet/{mu.type}[{mu.name}]/GeometryPath/PathWrapSet/PathWrap[{w.name}]"
            method = w.method.lower()
            if method not in ("hybrid", "midpoint", "axial"):
                raise self.error(f"{where}/method", f"expected hybrid, midpoint or axial, got {w.method!r}")
            wraps.append(PathWrap(surface=self.surface(o, frame), range=rng, method=method, active=o.active))
        hill = Hill(
            F_max=mu.max_isometric_force,
            l_opt=mu.optimal_fiber_length,
            l_slack=mu.tendon_slack_length,
            alpha_opt=mu.pennation_angle_at_optimal,
            v_max=mu.max_contraction_velocity,
        )
        return Muscle(name=mu.name, path=path, wraps=wraps, hill=hill)

    def moving_point(self, mu: t.Muscle, p: t.MovingPathPoint, bone: str, X_: _Frame) -> PathPoint:
        """A MovingPathPoint: its three curves of its coordinate in the frame it is given in (the
        coordinate clamped to its range, as OpenSim does); on a locked coordinate, a fixed point."""
        from body.curves import evaluate

        where = f"ForceSet/{mu.type}[{mu.name}]/GeometryPath/PathPointSet/MovingPathPoint[{p.name}]"
        names = {c.rsplit("/", 1)[-1] for c in (p.x_coordinate, p.y_coordinate, p.z_coordinate) if c}
        if len(names) > 1:
            raise self.error(where, "expected one coordinate for x, y and z, as OpenSim does")
        curves = [
            self.curve(f, f"{where}/{axis}_location", bool(c), moving=True)
            for f, c, axis in zip(
                (p.x_location, p.y_location, p.z_location),
                (p.x_coordinate, p.y_coordinate, p.z_coordinate),
                "xyz",
            )
        ]
        coord = {c.name: c for c in self.m.coordinates}.get(next(iter(names), ""))
        if coord is None or coord.name in self.locked:
            value = self.locked.get(coord.name, 0.0) if coord else 0.0
            value = min(max(value, coord.range[0]), coord.range[1]) if coord else 0.0
            return PathPoint(bone=bone, at=X_.point([evaluate(c, value)[0] for c in curves]))
        moving = Moving(
            coordinate=coord.name,
            x=curves[0],
            y=curves[1],
            z=curves[2],
            range=coord.range,
            origin=tuple(X_.p),
            rpy=matrix_rpy(X_.R),
        )
        return PathPoint(bone=bone, moving=moving)

    def curve(self, f, where: str, of_coordinate: bool, moving: bool = False) -> Curve:
        """An OpenSim function as a Curve (without a coordinate: its value at 0, as OpenSim takes it)."""
        from body.curves import evaluate

        scale = 1.0
        while isinstance(f, t.MultiplierFunction):
            scale, f = scale * f.scale, f.function
        if isinstance(f, t.Constant):
            c = Curve(type="constant", value=scale * f.value)
        elif isinstance(f, t.LinearFunction):
            c = Curve(type="linear", slope=scale * f.slope, intercept=scale * f.intercept)
        elif isinstance(f, (t.SimmSpline, t.PiecewiseLinearFunction)):
            kind = "piecewise_linear" if isinstance(f, t.PiecewiseLinearFunction) else "spline"
            c = Curve(type=kind, x=list(f.x), y=[scale * v for v in f.y])
        elif isinstance(f, t.PolynomialFunction) and not moving:
            c = Curve(type="polynomial", coefficients=[scale * v for v in f.coefficients])
        else:
            supported = "Constant, LinearFunction, SimmSpline, NaturalCubicSpline, PiecewiseLinearFunction"
            supported += "" if moving else ", PolynomialFunction"
            raise self.error(where, f"supported functions: {supported} (and MultiplierFunctions of them)")
        return c if of_coordinate else Curve(type="constant", value=evaluate(c, 0.0)[0])

    def wrap_object(self, name: str) -> tuple[t.WrapObject, str]:
        """A wrap object by name and the path of the frame (body, ground, offset frame) it is on."""
        for path, f in self.m.frames.items():
            for w in f.wrap_objects:
                if w.name == name:
                    return w, path
        raise self.error("", f"expected a wrap object named {name!r}")

    def surface(self, o: t.WrapObject, frame: str) -> Surface:
        bone, X_ = self.in_bone(frame)
        X_ = X_ @ _Frame(body_fixed_xyz(o.xyz_body_rotation), o.translation)
        q = o.quadrant.lower()
        quadrant = "all" if q in ("all", "unassigned") else q if q[0] in "+-" else "+" + q
        common = dict(bone=self.bone_name(bone), center=tuple(X_.p), rpy=matrix_rpy(X_.R), quadrant=quadrant)
        if o.type == "WrapCylinder":
            return Surface(type="cylinder", radius=o.radius, length=o.length, **common)
        if o.type == "WrapEllipsoid":
            return Surface(type="ellipsoid", dimensions=o.dimensions, **common)
        return Surface(type="sphere", radius=o.radius, **common)

    def bone_name(self, bone: str) -> str:
        return bone if bone != "world" else self.ground_bone()

    def ground_bone(self) -> str:
        """A massless bone welded to the world at the origin, for what the ground holds."""
        name = self.m.ground.name
        if not any(b.name == name for b in self.bones):
            self.bones.insert(0, Bone(name=name, parent="world", joint=Joint(type="weld"), mass=0.0))
        return name

"""The body model file: bones, joints, shapes and muscle paths, as data (YAML), checked on load.

Frames: each bone's frame sits at its parent joint; `joint.origin`/`joint.rpy` place that joint
in the parent's frame (the world for `parent: world`). `com` and path points are in the bone's
own frame. SI units throughout (m, kg, rad, N m s/rad).

`coordinates` name the joints' degrees of freedom where a model has its own names for them (an
imported OpenSim model): each is one joint position times a scale, with a range and a default.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from common import yamlio

if TYPE_CHECKING:
    import numpy as np

Finite = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNeg = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Vec3 = tuple[Finite, Finite, Finite]


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Shape(Strict):
    """Collision and visual geometry, centred at `center`, long axis along `axis` (capsule, cylinder)."""

    type: Literal["capsule", "cylinder", "sphere", "box"]
    radius: Positive | None = None
    length: Positive | None = None
    size: tuple[Positive, Positive, Positive] | None = None
    axis: Literal["x", "y", "z"] | Vec3 = "z"
    center: Vec3 = (0.0, 0.0, 0.0)

    def direction(self) -> tuple[float, float, float]:
        """The long axis as a unit vector in the bone's frame."""
        if isinstance(self.axis, str):
            return {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}[self.axis]
        n = math.hypot(*self.axis)
        return tuple(a / n for a in self.axis)

    @model_validator(mode="after")
    def _dims(self):
        need = {
            "capsule": ("radius", "length"),
            "cylinder": ("radius", "length"),
            "sphere": ("radius",),
            "box": ("size",),
        }[self.type]
        for f in need:
            if getattr(self, f) is None:
                raise ValueError(f"a {self.type} needs '{f}'")
        if not isinstance(self.axis, str) and math.hypot(*self.axis) < 1e-9:
            raise ValueError("expected a non-zero axis")
        return self

    def bounding_radius(self) -> float:
        """Radius of a sphere about `center` that holds the whole shape."""
        if self.type == "sphere":
            return self.radius
        if self.type == "box":
            return math.hypot(*self.size) / 2
        if self.type == "capsule":
            return self.length / 2 + self.radius
        return math.hypot(self.length / 2, self.radius)


def capsule_to(ends) -> Shape:
    """A capsule from a bone's origin to the mean of `ends` (its frame; a small sphere if they are
    at it), for a bone its model file gives no shape."""
    import numpy as np

    end = np.mean(ends, axis=0)
    length = float(np.linalg.norm(end))
    if length < 1e-3:
        return Shape(type="sphere", radius=0.02, center=tuple(end / 2))
    return Shape(
        type="capsule",
        radius=min(max(0.12 * length, 0.01), 0.05),
        length=length,
        axis=tuple(end / length),
        center=tuple(end / 2),
    )


class Joint(Strict):
    """`revolute` turns about `axis`, `prismatic` slides along it (the joint frame's); a `ball`'s
    position is a rotation vector; a `universal` turns about `axis`, then about `axis2` as that
    first turn leaves it."""

    type: Literal["weld", "revolute", "prismatic", "ball", "universal"]
    origin: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)
    axis: Vec3 | None = None
    axis2: Vec3 | None = None
    lower: Finite | None = None
    upper: Finite | None = None
    q0: tuple[Finite, ...] | Finite = 0.0
    stiffness: NonNeg = 0.0
    damping: NonNeg = 0.0
    friction: NonNeg = 0.0

    @model_validator(mode="after")
    def _axis(self):
        if self.type in ("revolute", "prismatic", "universal"):
            for name in ("axis", "axis2") if self.type == "universal" else ("axis",):
                v = getattr(self, name)
                if v is None:
                    raise ValueError(f"a {self.type} joint needs '{name}'")
                if math.hypot(*v) < 1e-9:
                    raise ValueError(f"expected a non-zero {name}")
        if self.axis2 is not None and self.type != "universal":
            raise ValueError("only a universal joint takes 'axis2'")
        if self.lower is not None and self.upper is not None and self.lower >= self.upper:
            raise ValueError(f"expected lower < upper, got lower={self.lower}, upper={self.upper}")
        if isinstance(self.q0, tuple) and len(self.q0) != self.dofs:
            raise ValueError(f"expected q0 of {self.dofs} values for a {self.type} joint, got {len(self.q0)}")
        return self

    @property
    def dofs(self) -> int:
        return {"weld": 0, "revolute": 1, "prismatic": 1, "ball": 3, "universal": 2}[self.type]


class Bone(Strict):
    """A rigid body. `inertia` about the com, in the bone's axes: principal moments (Ixx, Iyy, Izz),
    or with products (Ixx, Iyy, Izz, Ixy, Ixz, Iyz); without it, the shape's as a solid. A bone of
    mass 0 without a shape is a massless frame between the joints of a multi-axis joint."""

    name: str = Field(min_length=1)
    parent: str = Field(min_length=1)
    joint: Joint
    mass: NonNeg
    com: Vec3 = (0.0, 0.0, 0.0)
    inertia: (
        tuple[Positive, Positive, Positive] | tuple[Finite, Finite, Finite, Finite, Finite, Finite] | None
    ) = None
    shape: Shape | None = None
    collide: bool = False
    color: tuple[int, int, int] = (200, 190, 170)

    @model_validator(mode="after")
    def _mass(self):
        if self.shape is None and self.inertia is None and self.mass > 0:
            raise ValueError("a bone without a shape needs 'inertia'")
        if self.shape is None and self.collide:
            raise ValueError("a bone without a shape cannot collide")
        if self.mass == 0 and self.inertia is not None and any(self.inertia):
            raise ValueError("a bone of mass 0 has no inertia")
        return self

    def inertia_matrix(self) -> np.ndarray:
        """The 3x3 inertia about the com in the bone's axes."""
        import numpy as np

        if self.inertia is None or len(self.inertia) == 3:
            return np.diag(self.moments())
        return inertia_tensor(self.inertia)

    def moments(self) -> tuple[float, float, float]:
        """Principal moments: given, or those of the shape as a solid of the bone's mass."""
        if self.mass == 0 and self.inertia is None:
            return (0.0, 0.0, 0.0)
        if self.inertia is not None:
            if len(self.inertia) == 6:
                raise ValueError(f"bone {self.name}: its inertia has products, not principal moments alone")
            return self.inertia
        s, m = self.shape, self.mass
        if s.type == "sphere":
            i = 0.4 * m * s.radius**2
            return (i, i, i)
        if s.type == "box":
            x, y, z = s.size
            return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)
        if not isinstance(s.axis, str):
            raise ValueError(f"bone {self.name}: give 'inertia' for a shape along a vector axis")
        r, length = s.radius, s.length + (4 * s.radius / 3 if s.type == "capsule" else 0.0)
        along, across = 0.5 * m * r * r, m * (3 * r * r + length * length) / 12
        return tuple(along if a == s.axis else across for a in "xyz")


class Wrap(Strict):
    """A wrap surface fixed to a bone: a sphere, or an infinite cylinder along `axis` (bone frame)."""

    bone: str = Field(min_length=1)
    type: Literal["sphere", "cylinder"]
    center: Vec3
    radius: Positive
    axis: Vec3 | None = None

    @model_validator(mode="after")
    def _axis(self):
        if self.type == "cylinder":
            if self.axis is None:
                raise ValueError("a cylinder wrap needs 'axis'")
            if math.hypot(*self.axis) < 1e-9:
                raise ValueError("expected a non-zero axis")
        elif self.axis is not None:
            raise ValueError("a sphere wrap takes no 'axis'")
        return self


class Condition(Strict):
    """A path point is in the path only while `coordinate` lies in `range` (1e-5 beyond it too,
    as OpenSim's ConditionalPathPoint)."""

    coordinate: str = Field(min_length=1)
    range: tuple[Finite, Finite]


class Curve(Strict):
    """A function of one coordinate, as OpenSim's: `constant` (value), `linear` (slope, intercept),
    `piecewise_linear` or `spline` (OpenSim's SimmSpline, a cubic through the knots x, y); beyond
    the knots each goes on straight with its end slope. `polynomial`: `coefficients` from the highest
    power down. `composite`: `outer` of `inner`."""

    type: Literal["constant", "linear", "piecewise_linear", "spline", "polynomial", "composite"]
    value: Finite = 0.0
    slope: Finite = 0.0
    intercept: Finite = 0.0
    x: list[Finite] = Field(default_factory=list)
    y: list[Finite] = Field(default_factory=list)
    coefficients: list[Finite] = Field(default_factory=list)
    outer: Curve | None = None
    inner: Curve | None = None

    @model_validator(mode="after")
    def _knots(self):
        if self.type == "composite" and (self.outer is None or self.inner is None):
            raise ValueError("a composite needs 'outer' and 'inner'")
        if self.type == "polynomial" and not self.coefficients:
            raise ValueError("a polynomial needs 'coefficients'")
        if self.type in ("piecewise_linear", "spline"):
            if len(self.x) < 2 or len(self.x) != len(self.y):
                raise ValueError("expected at least two knots, as many x as y")
            if any(b <= a for a, b in zip(self.x, self.x[1:])):
                raise ValueError("expected increasing x")
        return self


class Moving(Strict):
    """A path point's location in its bone, each component a curve of one coordinate (OpenSim's
    MovingPathPoint: the coordinate clamped to `range` for the location, not for its slope)."""

    coordinate: str = Field(min_length=1)
    x: Curve
    y: Curve
    z: Curve
    range: tuple[Finite, Finite] | None = None
    #: the curves' frame in the bone's (where the model file's frame is not the bone's)
    origin: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)


class PathPoint(Strict):
    """A point the cable passes (origin, via point/pulley, insertion: `bone` + `at`, or `moving`
    with a coordinate; in the path only `when` its condition holds, if it has one), or a `wrap`
    surface it wraps around when the straight line between its neighbours would cut through it."""

    bone: str | None = Field(default=None, min_length=1)
    at: Vec3 | None = None
    moving: Moving | None = None
    when: Condition | None = None
    wrap: Wrap | None = None

    @model_validator(mode="after")
    def _kind(self):
        if self.wrap is None and (self.bone is None or (self.at is None) == (self.moving is None)):
            raise ValueError(
                "expected a point {bone, at}, {bone, moving} or a {wrap: {bone, type, center, radius}}"
            )
        if self.wrap is not None and (self.bone is not None or self.at is not None or self.when is not None):
            raise ValueError("expected either a point {bone, at} or a wrap, not both")
        if self.moving is not None and self.when is not None:
            raise ValueError("a moving point takes no condition")
        return self


class Surface(Strict):
    """A wrap surface as OpenSim defines it, fixed to a bone: placed at `center` and turned by `rpy`
    (its frame in the bone's); a cylinder runs along its z (`length` long), centred; an ellipsoid's
    `dimensions` are its semi-axes along its x, y, z. `quadrant` ('all', '+x', '-x', '+y', '-y',
    '+z', '-z') is the side the path must wrap over."""

    bone: str = Field(min_length=1)
    type: Literal["cylinder", "sphere", "ellipsoid"]
    center: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)
    radius: Positive | None = None
    length: Positive | None = None
    dimensions: tuple[Positive, Positive, Positive] | None = None
    quadrant: Literal["all", "+x", "-x", "+y", "-y", "+z", "-z"] = "all"

    @model_validator(mode="after")
    def _size(self):
        need = {"cylinder": ("radius", "length"), "sphere": ("radius",), "ellipsoid": ("dimensions",)}[
            self.type
        ]
        for f in ("radius", "length", "dimensions"):
            if (getattr(self, f) is not None) != (f in need):
                raise ValueError(f"a {self.type} takes {' and '.join(repr(n) for n in need)}, no more")
        return self

    def size(self) -> float:
        """Its radius, or an ellipsoid's mean semi-axis (for drawing its arcs)."""
        return self.radius if self.dimensions is None else sum(self.dimensions) / 3


class PathWrap(Strict):
    """A wrap over a `surface` as OpenSim computes it: of the path's segments between points
    `range` (1-based, inclusive; the whole path if not given) it wraps the first one the straight
    line cuts through, else the one it lengthens least."""

    surface: Surface
    range: tuple[Annotated[int, Field(ge=1)], Annotated[int, Field(ge=1)]] | None = None
    #: how an ellipsoid's wrap finds its arc, as OpenSim's PathWrap `method`
    method: Literal["hybrid", "midpoint", "axial"] = "hybrid"
    #: an inactive wrap never wraps, but counts as OpenSim counts it (one wrap or several, passes)
    active: bool = True


class Hill(Strict):
    """A Hill-type muscle's properties (OpenSim's, as its muscle FMU names them)."""

    F_max: Positive  # N, maximum isometric force
    l_opt: Positive  # m, optimal fibre length
    l_slack: Positive  # m, tendon slack length
    alpha_opt: NonNeg  # rad, pennation at the optimal fibre length
    v_max: Positive  # optimal fibre lengths per second, maximum contraction velocity


class Muscle(Strict):
    """A path of points and inline wraps; `wraps`: OpenSim's path wraps, applied in order; `hill`:
    its Hill-type properties, where the model file gives them."""

    name: str = Field(min_length=1)
    path: list[PathPoint] = Field(min_length=2)
    wraps: list[PathWrap] = Field(default_factory=list)
    hill: Hill | None = None

    @field_validator("path")
    @classmethod
    def _wraps_between_points(cls, path: list[PathPoint]):
        for k, p in enumerate(path):
            if p.wrap is not None and (k == 0 or k == len(path) - 1 or path[k - 1].wrap is not None):
                raise ValueError(
                    f"path[{k}]: a wrap must sit between two points (not first, last or after a wrap)"
                )
        return path


class Task(Strict):
    """Bones the task trackers watch: the head (drift) and the hands (reach, strikes)."""

    head: str | None = None
    hands: list[str] = Field(default_factory=list)


class Target(Strict):
    """The bottle to strike: a free cylinder standing on a small static base (a box welded to the
    world), its centre drawn by the scenario's seed uniformly in a ball (world frame). A model file
    may carry one (`target:`); a scenario's `body.target` replaces it. The planar (pymunk) engine
    draws in the zone's x-z disc and keeps the target in the plane y = 0."""

    zone_center: Vec3
    zone_radius: Positive
    mass: Positive = 0.2
    radius: Positive = 0.035
    height: Positive = 0.20
    #: 1.5 cm beyond the bottle on every side. The paper's base is "minimal"; a smaller base
    #: changes the torso's outcomes (docs/results/2026-12-18-bottle-base-size.md).
    base_size: tuple[Positive, Positive, Positive] = (0.10, 0.10, 0.02)

    def place(self, seed: int, planar: bool = False) -> np.ndarray:
        """The bottle's centre for this seed: uniform in the zone (in its x-z disc if `planar`)."""
        import numpy as np

        rng = np.random.default_rng(seed)
        d = rng.normal(size=3)
        if planar:
            d[1] = 0.0
        d /= np.linalg.norm(d)
        r = self.zone_radius * rng.uniform() ** (1 / 2 if planar else 1 / 3)
        return np.asarray(self.zone_center, dtype=float) + d * r


class Coordinate(Strict):
    """A named degree of freedom: position `dof` of `bone`'s joint is `scale` times its value (rad or
    m, by `motion`). `range` bounds a pose; a `clamped` coordinate's value is clamped to it."""

    name: str = Field(min_length=1)
    bone: str = Field(min_length=1)
    dof: int = Field(default=0, ge=0)
    scale: Finite = 1.0
    motion: Literal["rotational", "translational"] = "rotational"
    default: Finite = 0.0
    range: tuple[Finite, Finite] | None = None
    clamped: bool = False
    #: "rate": its speed is its rate of change; "spin": one of three rotations (about x, y, z one
    #: after another) whose speeds are the angular velocity in the frame before the first of them
    #: (OpenSim's BallJoint and FreeJoint): a moment arm about it is a torque component in that frame
    speed: Literal["rate", "spin"] = "rate"

    @model_validator(mode="after")
    def _scale(self):
        if self.scale == 0:
            raise ValueError("expected a non-zero scale")
        if self.range is not None and self.range[0] > self.range[1]:
            raise ValueError(f"expected range min <= max, got {self.range[0]} {self.range[1]}")
        return self


class LimitForce(Strict):
    """A spring and damper on a coordinate beyond its limits, as OpenSim's CoordinateLimitForce: the
    stiffness (per coordinate unit) and the damping ramp in smoothly over `transition` past each
    limit; SI units (rad or m)."""

    coordinate: str = Field(min_length=1)
    lower: Finite
    upper: Finite
    k_lower: Positive
    k_upper: Positive
    damping: NonNeg = 0.0
    transition: Positive


class Coupler(Strict):
    """One coordinate held at a curve of another, `dependent = function(independent)` (OpenSim's
    CoordinateCouplerConstraint, or a CustomJoint's axis driven by a function of a coordinate): a
    constraint on the skeleton's motion."""

    dependent: str = Field(min_length=1)
    independent: str = Field(min_length=1)
    function: Curve

    def at(self, x: float) -> tuple[float, float]:
        """The dependent coordinate's value and its derivative when the independent one is x."""
        from body.curves import evaluate

        return evaluate(self.function, x)


class BodyModel(Strict):
    name: str = Field(min_length=1)
    gravity: Vec3 = (0.0, 0.0, -9.81)
    bones: list[Bone] = Field(min_length=1)
    muscles: list[Muscle] = Field(default_factory=list)
    task: Task = Field(default_factory=Task)
    #: Pairs of bones that may not collide with each other (parents and children never do).
    no_collide: list[tuple[str, str]] = Field(default_factory=list)
    #: The default target (bottle on a base) and its placement zone; a scenario may replace it.
    target: Target | None = None
    #: Names of the joints' degrees of freedom (empty: `implied_coordinates`)
    coordinates: list[Coordinate] = Field(default_factory=list)
    #: Coordinates held at a value by name: locked ones, built into the joint frames
    locked: dict[str, Finite] = Field(default_factory=dict)
    limit_forces: list[LimitForce] = Field(default_factory=list)
    couplers: list[Coupler] = Field(default_factory=list)

    @field_validator("bones")
    @classmethod
    def _tree(cls, bones: list[Bone]):
        seen: set[str] = set()
        for i, b in enumerate(bones):
            if b.name in seen or b.name == "world":
                raise ValueError(f"bones[{i}].name: duplicate bone name '{b.name}'")
            if b.parent != "world" and b.parent not in seen:
                raise ValueError(
                    f"bones[{i}].parent: expected 'world' or a bone listed before it, got '{b.parent}'"
                )
            seen.add(b.name)
        return bones

    @model_validator(mode="after")
    def _muscles(self):
        names = [b.name for b in self.bones]
        seen: set[str] = set()
        for i, m in enumerate(self.muscles):
            if m.name in seen:
                raise ValueError(f"muscles[{i}].name: duplicate muscle name '{m.name}'")
            seen.add(m.name)
            for k, p in enumerate(m.path):
                field, bone = (
                    (f"path[{k}].bone", p.bone) if p.wrap is None else (f"path[{k}].wrap.bone", p.wrap.bone)
                )
                if bone not in names:
                    raise ValueError(f"muscles[{i}].{field}: expected one of the bones, got '{bone}'")
                if p.moving is not None and p.moving.coordinate not in self._coordinate_names():
                    got = p.moving.coordinate
                    raise ValueError(
                        f"muscles[{i}].path[{k}].moving.coordinate: expected a coordinate, got '{got}'"
                    )
                if p.when is not None and p.when.coordinate not in self._coordinate_names():
                    got = p.when.coordinate
                    raise ValueError(
                        f"muscles[{i}].path[{k}].when.coordinate: expected a coordinate, got '{got}'"
                    )
            self._check_wraps(i, m, names)
        for field, bone in (
            [("task.head", self.task.head)]
            + [(f"task.hands[{k}]", h) for k, h in enumerate(self.task.hands)]
            + [(f"no_collide[{k}]", b) for k, pair in enumerate(self.no_collide) for b in pair]
        ):
            if bone is not None and bone not in names:
                raise ValueError(f"{field}: expected one of the bones, got '{bone}'")
        for k, h in enumerate(self.task.hands):
            if self.bones[names.index(h)].shape is None:
                raise ValueError(f"task.hands[{k}]: a hand needs a shape, bone '{h}' has none")
        self._check_coordinates(names)
        coords = {c.name: c for c in self.implied_coordinates()}
        seen = set()
        for k, c in enumerate(self.couplers):
            for field_, name in (("dependent", c.dependent), ("independent", c.independent)):
                if name not in coords:
                    raise ValueError(f"couplers[{k}].{field_}: expected a coordinate, got '{name}'")
                if coords[name].speed == "spin":
                    raise ValueError(
                        f"couplers[{k}].{field_}: a ball or free joint's rotation cannot be coupled"
                    )
            if c.dependent in seen or c.independent in {x.dependent for x in self.couplers[k:]}:
                raise ValueError(f"couplers[{k}].dependent: expected one coupler per coordinate, in order")
            seen.add(c.dependent)
        for k, f in enumerate(self.limit_forces):
            if f.coordinate not in coords:
                raise ValueError(f"limit_forces[{k}].coordinate: expected a coordinate, got '{f.coordinate}'")
            if coords[f.coordinate].speed == "spin":
                raise ValueError(f"limit_forces[{k}].coordinate: a ball or free joint's rotation takes none")
        return self

    def _coordinate_names(self) -> set[str]:
        return {c.name for c in self.implied_coordinates()}

    def _check_wraps(self, i: int, m: Muscle, names: list[str]) -> None:
        if m.wraps and any(p.wrap is not None for p in m.path):
            raise ValueError(f"muscles[{i}]: expected inline wraps or 'wraps', not both")
        for k, w in enumerate(m.wraps):
            if w.surface.bone not in names:
                raise ValueError(
                    f"muscles[{i}].wraps[{k}].surface.bone: expected one of the bones, got '{w.surface.bone}'"
                )
            lo, hi = w.range or (1, len(m.path))
            if not lo <= hi <= len(m.path):
                n = len(m.path)
                raise ValueError(f"muscles[{i}].wraps[{k}].range: expected 1 <= start <= end <= {n}")

    def _check_coordinates(self, names: list[str]) -> None:
        seen, held = set(), set()
        for i, c in enumerate(self.coordinates):
            if c.name in seen or c.name in self.locked:
                raise ValueError(f"coordinates[{i}].name: duplicate coordinate name '{c.name}'")
            seen.add(c.name)
            if c.bone not in names:
                raise ValueError(f"coordinates[{i}].bone: expected one of the bones, got '{c.bone}'")
            n = self.bones[names.index(c.bone)].joint.dofs
            if c.dof >= n:
                raise ValueError(f"coordinates[{i}].dof: bone '{c.bone}' has {n} joint DOF, got dof {c.dof}")
            if (c.bone, c.dof) in held:
                raise ValueError(f"coordinates[{i}]: DOF {c.dof} of bone '{c.bone}' has a coordinate already")
            held.add((c.bone, c.dof))

    @property
    def dofs(self) -> int:
        return sum(b.joint.dofs for b in self.bones)

    def bone_index(self, name: str) -> int:
        return [b.name for b in self.bones].index(name)

    def implied_coordinates(self) -> list[Coordinate]:
        """`coordinates`, or one per joint DOF named by its bone (`elbow`; `shoulder_0`.. for a ball)."""
        if self.coordinates:
            return self.coordinates
        out = []
        for b in self.bones:
            j = b.joint
            for d in range(j.dofs):
                q0 = j.q0 if isinstance(j.q0, float) else j.q0[d]
                out.append(
                    Coordinate(
                        name=b.name if j.dofs == 1 else f"{b.name}_{d}",
                        bone=b.name,
                        dof=d,
                        motion="translational" if j.type == "prismatic" else "rotational",
                        default=q0,
                        range=None if j.lower is None or j.upper is None else (j.lower, j.upper),
                    )
                )
        return out

    def free_coordinates(self) -> list[Coordinate]:
        """The coordinates a pose may set: all but those a coupler holds."""
        held = {c.dependent for c in self.couplers}
        return [c for c in self.implied_coordinates() if c.name not in held]

    def not_free(self, name: str) -> str | None:
        """Why a pose may not set coordinate `name` ("is locked", "is coupled to x", "is not a
        coordinate of the model"), or None if it may."""
        held = {c.dependent: c.independent for c in self.couplers}
        if name in {c.name for c in self.implied_coordinates()} and name not in held:
            return None
        if name in self.locked:
            return "is locked"
        return f"is coupled to {held[name]}" if name in held else "is not a coordinate of the model"

    def positions(self, pose: dict[str, float]) -> list[float]:
        """The skeleton's joint positions at a pose: coordinate values by name (others at their
        defaults, a coupled one at its coupler's line; a clamped one clamped to its range, as
        OpenSim sets it). Raises ValueError on a name that is not a free coordinate."""
        coords = {c.name: c for c in self.implied_coordinates()}
        for name in pose:
            why = self.not_free(name)
            if why is not None:
                free = ", ".join(c.name for c in self.free_coordinates())
                raise ValueError(f"{name} {why} (coordinates: {free})")
        pose = dict(pose)
        for c in self.couplers:
            indep = pose.get(c.independent, coords[c.independent].default)
            pose[c.dependent] = c.at(indep)[0]
        q = [
            float(v)
            for b in self.bones
            for v in (b.joint.q0 if isinstance(b.joint.q0, tuple) else (b.joint.q0,) * b.joint.dofs)
        ]
        for name, c in coords.items():
            value = float(pose.get(name, c.default))
            if c.clamped and c.range is not None:
                value = min(max(value, c.range[0]), c.range[1])
            q[self.dof_index(c)] = c.scale * value
        return q

    def dof_index(self, c: Coordinate) -> int:
        """The index of a coordinate's joint position in the skeleton's position vector."""
        n = 0
        for b in self.bones:
            if b.name == c.bone:
                return n + c.dof
            n += b.joint.dofs
        raise ValueError(f"no bone {c.bone!r}")


def load_model(path: Path) -> BodyModel:
    """Read and check a body model file; bad input raises `InputError` naming file and field."""
    return yamlio.load(Path(path), BodyModel)


def rpy_matrix(rpy) -> np.ndarray:
    """Rotation from roll-pitch-yaw (about fixed x, then y, then z): R = Rz(yaw) Ry(pitch) Rx(roll)."""
    import numpy as np

    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def inertia_tensor(six) -> np.ndarray:
    """The 3x3 inertia of (Ixx, Iyy, Izz, Ixy, Ixz, Iyz), OpenSim's order too."""
    import numpy as np

    xx, yy, zz, xy, xz, yz = six
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)


def rotated_inertia(R, six) -> tuple[float, ...]:
    """The six values (`inertia_tensor`'s order) of the inertia `six` turned by rotation R: R I R^T."""
    I_ = R @ inertia_tensor(six) @ R.T
    return tuple(float(v) for v in (I_[0, 0], I_[1, 1], I_[2, 2], I_[0, 1], I_[0, 2], I_[1, 2]))


def matrix_rpy(R) -> tuple[float, float, float]:
    """Roll, pitch, yaw of a rotation matrix (the inverse of rpy_matrix; roll 0 at pitch +-90 degrees)."""
    r20 = max(-1.0, min(1.0, float(R[2][0])))
    pitch = -math.asin(r20)
    if abs(r20) > 1 - 1e-12:  # gimbal lock: only roll - yaw (or roll + yaw) is defined
        return 0.0, pitch, math.atan2(-float(R[0][1]), float(R[1][1]))
    return math.atan2(float(R[2][1]), float(R[2][2])), pitch, math.atan2(float(R[1][0]), float(R[0][0]))


def axis_angle_matrix(v) -> np.ndarray:
    """Rotation of |v| radians about v (the exponential map DART's ball joints use as positions)."""
    import numpy as np

    v = np.asarray(v, dtype=float)
    th = float(np.linalg.norm(v))
    if th < 1e-12:
        return np.eye(3)
    k = v / th
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K


def rest_kinematics(model: BodyModel):
    """Bone rotations (B,3,3), origins (B,3) and zero velocities in the initial pose (joints at q0),
    without a physics engine: for rest lengths at scenario load and for checking backends."""
    import numpy as np

    B = len(model.bones)
    R, p = np.zeros((B, 3, 3)), np.zeros((B, 3))
    index = {}
    for i, bone in enumerate(model.bones):
        j = bone.joint
        Rp, pp = (
            (np.eye(3), np.zeros(3))
            if bone.parent == "world"
            else (R[index[bone.parent]], p[index[bone.parent]])
        )
        q = np.atleast_1d(np.asarray(j.q0, dtype=float))
        Rj, origin = np.eye(3), np.asarray(j.origin, dtype=float)
        if j.type == "revolute":
            axis = np.asarray(j.axis, dtype=float)
            Rj = axis_angle_matrix(axis / np.linalg.norm(axis) * q[0])
        elif j.type == "ball":
            Rj = axis_angle_matrix(np.broadcast_to(q, (3,)))
        elif j.type == "universal":
            a1, a2 = (np.asarray(a, dtype=float) / np.linalg.norm(a) for a in (j.axis, j.axis2))
            Rj = axis_angle_matrix(a1 * q[0]) @ axis_angle_matrix(a2 * q[1])
        elif j.type == "prismatic":
            origin = origin + rpy_matrix(j.rpy) @ (
                np.asarray(j.axis, dtype=float) / np.linalg.norm(j.axis) * q[0]
            )
        R[i] = Rp @ rpy_matrix(j.rpy) @ Rj
        p[i] = pp + Rp @ origin
        index[bone.name] = i
    return R, p, np.zeros((B, 3)), np.zeros((B, 3))

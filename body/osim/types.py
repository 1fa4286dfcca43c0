"""The objects of an OpenSim model file as plain data: OpenSim's class and property names, the file's
units (SI lengths, radians), nothing computed. Frames and coordinates named by a socket carry both the
path as written and the absolute component path it resolves to (e.g. `/bodyset/humerus`)."""

from __future__ import annotations

from dataclasses import dataclass, field

Vec3 = tuple[float, float, float]


# -- functions --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Constant:
    value: float = 0.0


@dataclass(frozen=True)
class LinearFunction:
    """f(x) = slope x + intercept; OpenSim's `coefficients` are (slope, intercept)."""

    coefficients: tuple[float, float] = (1.0, 0.0)

    @property
    def slope(self) -> float:
        return self.coefficients[0]

    @property
    def intercept(self) -> float:
        return self.coefficients[1]


@dataclass(frozen=True)
class SimmSpline:
    """A cubic spline through the knots (x, y), as SIMM fits it."""

    x: tuple[float, ...]
    y: tuple[float, ...]


@dataclass(frozen=True)
class NaturalCubicSpline(SimmSpline):
    """The old name of SimmSpline: OpenSim reads and evaluates it as one."""


@dataclass(frozen=True)
class PiecewiseLinearFunction:
    x: tuple[float, ...]
    y: tuple[float, ...]


@dataclass(frozen=True)
class PolynomialFunction:
    """Coefficients from the highest power down: c0 x^n + ... + cn."""

    coefficients: tuple[float, ...] = (1.0,)


@dataclass(frozen=True)
class MultiplierFunction:
    """scale * function(x)."""

    function: Function
    scale: float = 1.0


Function = (
    Constant
    | LinearFunction
    | SimmSpline
    | NaturalCubicSpline
    | PiecewiseLinearFunction
    | PolynomialFunction
    | MultiplierFunction
)


# -- frames, bodies, wrap objects -------------------------------------------------------------------


@dataclass(frozen=True)
class WrapObject:
    """A wrap surface fixed to its body's frame: placed by `translation` and the body-fixed XYZ Euler
    angles `xyz_body_rotation`; `quadrant` as written ('all', 'x' or '+x', '-x', ..., any case; a
    missing or 'Unassigned' one is 'all', as OpenSim takes it)."""

    name: str
    xyz_body_rotation: Vec3 = (0.0, 0.0, 0.0)
    translation: Vec3 = (0.0, 0.0, 0.0)
    quadrant: str = "all"
    active: bool = True

    @property
    def type(self) -> str:
        return type(self).__name__


@dataclass(frozen=True)
class WrapCylinder(WrapObject):
    """Axis along the wrap object's z; `length` centred on its origin."""

    radius: float = 1.0
    length: float = 1.0


@dataclass(frozen=True)
class WrapSphere(WrapObject):
    radius: float = 0.05


@dataclass(frozen=True)
class WrapEllipsoid(WrapObject):
    """`dimensions`: the three semi-axes along the wrap object's x, y, z."""

    dimensions: Vec3 = (0.05, 0.05, 0.05)


@dataclass(frozen=True)
class PhysicalOffsetFrame:
    """A frame fixed to `parent` (a body, the ground or another offset frame): `translation` in the
    parent's frame, `orientation` body-fixed XYZ Euler angles."""

    name: str
    path: str
    socket_parent: str
    parent: str
    translation: Vec3 = (0.0, 0.0, 0.0)
    orientation: Vec3 = (0.0, 0.0, 0.0)
    wrap_objects: tuple[WrapObject, ...] = ()


@dataclass(frozen=True)
class Body:
    """`inertia`: (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) about the mass center, in the body frame."""

    name: str
    mass: float
    mass_center: Vec3 = (0.0, 0.0, 0.0)
    inertia: tuple[float, float, float, float, float, float] = (0.0,) * 6
    geometry: tuple[str, ...] = ()
    wrap_objects: tuple[WrapObject, ...] = ()

    @property
    def path(self) -> str:
        return f"/bodyset/{self.name}"


@dataclass(frozen=True)
class Ground:
    name: str = "ground"
    geometry: tuple[str, ...] = ()
    wrap_objects: tuple[WrapObject, ...] = ()

    @property
    def path(self) -> str:
        return f"/{self.name}"


# -- joints, coordinates, constraints ---------------------------------------------------------------


@dataclass(frozen=True)
class Coordinate:
    """`motion_type`: 'rotational', 'translational', 'coupled' or 'undefined', as OpenSim assigns it
    (by joint type; in a CustomJoint by the transform axes the coordinate drives)."""

    name: str
    joint: str
    motion_type: str
    default_value: float = 0.0
    default_speed_value: float = 0.0
    range: tuple[float, float] = (-10.0, 10.0)
    clamped: bool = False
    locked: bool = False
    prescribed: bool = False
    prescribed_function: Function | None = None

    @property
    def path(self) -> str:
        return f"/jointset/{self.joint}/{self.name}"


@dataclass(frozen=True)
class TransformAxis:
    """One of a SpatialTransform's six axes (rotation1-3, translation1-3): its displacement along or
    about `axis` (in the joint's parent frame) is `function` of `coordinates`."""

    name: str
    coordinates: tuple[str, ...]
    axis: Vec3
    function: Function


@dataclass(frozen=True)
class Joint:
    """`type`: OpenSim's class name. `parent_frame`/`child_frame`: absolute paths of the frames the
    sockets name; `frames`: the offset frames the joint owns. `spatial_transform`: a CustomJoint's six
    axes, in OpenSim's order (three rotations, then three translations), else empty."""

    type: str
    name: str
    socket_parent_frame: str
    socket_child_frame: str
    parent_frame: str
    child_frame: str
    frames: tuple[PhysicalOffsetFrame, ...] = ()
    coordinates: tuple[Coordinate, ...] = ()
    spatial_transform: tuple[TransformAxis, ...] = ()


@dataclass(frozen=True)
class CoordinateCouplerConstraint:
    """dependent = scale_factor * coupled_coordinates_function(independent...)."""

    name: str
    independent_coordinate_names: tuple[str, ...]
    dependent_coordinate_name: str
    coupled_coordinates_function: Function
    scale_factor: float = 1.0
    enforced: bool = True


# -- muscles and their paths ------------------------------------------------------------------------


@dataclass(frozen=True)
class PathPoint:
    name: str
    socket_parent_frame: str
    parent_frame: str
    location: Vec3 = (0.0, 0.0, 0.0)

    @property
    def type(self) -> str:
        return type(self).__name__


@dataclass(frozen=True)
class ConditionalPathPoint(PathPoint):
    """In the path only while `coordinate` (an absolute path) lies in `range`."""

    socket_coordinate: str = ""
    coordinate: str = ""
    range: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class MovingPathPoint:
    """Its location in `parent_frame`: each component a function of its own coordinate."""

    name: str
    socket_parent_frame: str
    parent_frame: str
    x_location: Function = Constant()
    y_location: Function = Constant()
    z_location: Function = Constant()
    x_coordinate: str = ""
    y_coordinate: str = ""
    z_coordinate: str = ""

    @property
    def type(self) -> str:
        return type(self).__name__


@dataclass(frozen=True)
class PathWrap:
    """The path wraps over `wrap_object` (a name); `range`: the 1-based path points it acts between,
    (-1, -1) for the whole path."""

    name: str
    wrap_object: str
    method: str = "hybrid"
    range: tuple[int, int] = (-1, -1)


@dataclass(frozen=True)
class GeometryPath:
    points: tuple[PathPoint | ConditionalPathPoint | MovingPathPoint, ...] = ()
    wraps: tuple[PathWrap, ...] = ()


@dataclass(frozen=True)
class Muscle:
    """A muscle of any class of OpenSim's Muscle family (`type`), with the properties they share."""

    type: str
    name: str
    path: GeometryPath
    max_isometric_force: float = 1000.0
    optimal_fiber_length: float = 0.1
    tendon_slack_length: float = 0.2
    pennation_angle_at_optimal: float = 0.0
    max_contraction_velocity: float = 10.0
    applies_force: bool = True


@dataclass(frozen=True)
class CoordinateLimitForce:
    """A spring and damper on one coordinate beyond its limits, in the file's units: degrees and
    N m/degree (N m s/degree) for a rotational coordinate, metres and N/m otherwise."""

    name: str
    coordinate: str
    upper_stiffness: float = 1.0
    upper_limit: float = 0.0
    lower_stiffness: float = 1.0
    lower_limit: float = 0.0
    damping: float = 0.001
    transition: float = 0.1
    applies_force: bool = True

    # its numeric properties, by their XML names (a class attribute, not a field)
    NUMBERS = ("upper_stiffness", "upper_limit", "lower_stiffness", "lower_limit", "damping", "transition")


# -- the model --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Dropped:
    """A part of the file the platform does without: its element path and why."""

    element: str
    why: str

    def __str__(self) -> str:
        return f"dropped {self.element}: {self.why}"


@dataclass(frozen=True)
class OsimModel:
    """An OpenSim model file's contents. `frames` maps every frame's absolute path (ground, bodies,
    offset frames) to its object; `dropped`: what was left out, one warning each."""

    file: str
    version: int
    name: str
    gravity: Vec3 = (0.0, -9.80665, 0.0)
    credits: str = ""
    publications: str = ""
    length_units: str = "meters"
    force_units: str = "N"
    ground: Ground = Ground()
    bodies: tuple[Body, ...] = ()
    joints: tuple[Joint, ...] = ()
    constraints: tuple[CoordinateCouplerConstraint, ...] = ()
    muscles: tuple[Muscle, ...] = ()
    limit_forces: tuple[CoordinateLimitForce, ...] = ()
    frames: dict[str, Body | Ground | PhysicalOffsetFrame] = field(default_factory=dict, compare=False)
    dropped: tuple[Dropped, ...] = ()

    @property
    def warnings(self) -> tuple[str, ...]:
        return tuple(str(d) for d in self.dropped)

    @property
    def coordinates(self) -> tuple[Coordinate, ...]:
        return tuple(c for j in self.joints for c in j.coordinates)

    @property
    def wrap_objects(self) -> tuple[WrapObject, ...]:
        frames = (f for f in self.frames.values() if isinstance(f, PhysicalOffsetFrame))
        on_frames = tuple(w for f in frames for w in f.wrap_objects)
        return self.ground.wrap_objects + tuple(w for b in self.bodies for w in b.wrap_objects) + on_frames

    def body(self, name: str) -> Body:
        return next(b for b in self.bodies if b.name == name)

    def joint(self, name: str) -> Joint:
        return next(j for j in self.joints if j.name == name)

    def muscle(self, name: str) -> Muscle:
        return next(m for m in self.muscles if m.name == name)

    def base_of(self, frame: str) -> Body | Ground:
        """The body (or the ground) a frame, given by its absolute path, is fixed to."""
        f = self.frames[frame]
        while isinstance(f, PhysicalOffsetFrame):
            f = self.frames[f.parent]
        return f

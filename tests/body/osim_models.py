"""Small OpenSim models built with the `opensim` API, one per feature of the .osim format, for the
reader's tests and for comparing the platform's path lengths and moment arms with OpenSim's.

Each builder returns a finalized `opensim.Model`; `save(model, path)` writes it with printToXML.
Import only after `pytest.importorskip("opensim")`."""

from __future__ import annotations

from pathlib import Path

import opensim as osim

osim.Logger.removeFileSink()  # no opensim.log in the working directory

#: Joint classes with fixed coordinates, and how many each has
JOINT_TYPES = {
    "WeldJoint": 0,
    "PinJoint": 1,
    "SliderJoint": 1,
    "UniversalJoint": 2,
    "BallJoint": 3,
    "GimbalJoint": 3,
    "PlanarJoint": 3,
    "FreeJoint": 6,
}


def save(model: osim.Model, path: Path) -> Path:
    model.finalizeConnections()
    model.printToXML(str(path))
    return Path(path)


def v3(x, y, z) -> osim.Vec3:
    return osim.Vec3(x, y, z)


def body(name: str, mass: float = 1.0, com=(0.0, -0.1, 0.0), inertia=(0.01, 0.02, 0.03, 0.0, 0.0, 0.0)):
    return osim.Body(name, mass, v3(*com), osim.Inertia(*inertia))


def base_model(name: str, bodies=("upper", "lower")) -> osim.Model:
    """Bodies with distinct masses, centres of mass and inertias, not yet joined."""
    m = osim.Model()
    m.setName(name)
    m.set_gravity(v3(0.0, -9.81, 0.1))
    m.set_credits("built by the platform's tests")
    m.set_publications("none")
    for i, b in enumerate(bodies):
        m.addBody(
            body(
                b,
                1.0 + i,
                (0.01 * i, -0.1 - 0.05 * i, 0.02),
                (0.01 + i, 0.02 + i, 0.03 + i, 0.001, -0.002, 0.003),
            )
        )
    return m


def joint_model(kind: str) -> osim.Model:
    """Ground -> upper by a PinJoint, upper -> lower by a joint of class `kind`, with offset frames
    turned and shifted, and coordinate properties away from their defaults."""
    m = base_model(f"joint_{kind}")
    upper, lower = m.getBodySet().get("upper"), m.getBodySet().get("lower")
    m.addJoint(
        osim.PinJoint(
            "shoulder", m.getGround(), v3(0, 1, 0), v3(0, 0, 0.3), upper, v3(0, 0.2, 0), v3(0, 0, 0)
        )
    )
    cls = getattr(osim, kind)
    j = cls("elbow", upper, v3(0.01, -0.3, 0.02), v3(0.1, 0.2, 0.3), lower, v3(0, 0.15, 0), v3(-0.1, 0, 0.05))
    m.addJoint(j)
    for i in range(j.numCoordinates()):
        c = j.upd_coordinates(i)
        c.setName(f"elbow_q{i}")
        c.setRangeMin(-1.0 - i)
        c.setRangeMax(0.5 + i)
        c.setDefaultValue(0.1 * (i + 1))
        c.setDefaultSpeedValue(-0.2 * i)
        c.set_clamped(i % 2 == 0)
        c.set_locked(i == 1)
    return m


def _axis(st, i: int, coords: tuple[str, ...], axis, function) -> None:
    a = st.updTransformAxis(i)
    names = osim.ArrayStr()
    for c in coords:
        names.append(c)
    a.setCoordinateNames(names)
    a.setAxis(v3(*axis))
    a.set_function(function)


def spline(xs, ys) -> osim.SimmSpline:
    s = osim.SimmSpline()
    for x, y in zip(xs, ys):
        s.addPoint(x, y)
    return s


def custom_joint_model() -> osim.Model:
    """A knee CustomJoint: a rotation linear in knee_angle, translations as a spline, a scaled spline
    and a polynomial of it; a patella joint whose angle `beta` is coupled to knee_angle by a
    CoordinateCouplerConstraint; a constant translation and a piecewise linear one."""
    m = base_model("custom", ("thigh", "shank", "patella"))
    thigh, shank, patella = (m.getBodySet().get(n) for n in ("thigh", "shank", "patella"))
    m.addJoint(
        osim.WeldJoint("hip", m.getGround(), v3(0, 1, 0), v3(0, 0, 0), thigh, v3(0, 0, 0), v3(0, 0, 0))
    )
    knee = osim.SpatialTransform()
    _axis(knee, 0, ("knee_angle",), (0, 0, 1), osim.LinearFunction(-1.0, 0.0))
    _axis(knee, 1, (), (0, 1, 0), osim.Constant(0.0))
    _axis(knee, 2, (), (1, 0, 0), osim.Constant(0.0))
    _axis(knee, 3, ("knee_angle",), (1, 0, 0), spline((-2.0, -1.0, 0.0, 0.5), (-0.004, 0.001, 0.003, 0.0025)))
    inner = spline((-2.0, 0.0, 0.5), (-0.40, -0.39, -0.395))
    inner.thisown = False  # the MultiplierFunction owns it
    mult = osim.MultiplierFunction(inner, 0.5)
    _axis(knee, 4, ("knee_angle",), (0, 1, 0), mult)
    poly = osim.PolynomialFunction(osim.Vector([0.001, -0.002, 0.0005]))
    _axis(knee, 5, ("knee_angle",), (0, 0, 1), poly)
    m.addJoint(
        osim.CustomJoint("knee", thigh, v3(0, -0.4, 0), v3(0, 0, 0), shank, v3(0, 0, 0), v3(0, 0, 0), knee)
    )
    pat = osim.SpatialTransform()
    _axis(pat, 0, ("beta",), (0, 0, 1), osim.LinearFunction(1.0, 0.0))
    _axis(pat, 1, (), (0, 1, 0), osim.Constant(0.0))
    _axis(pat, 2, (), (1, 0, 0), osim.Constant(0.0))
    _axis(pat, 3, (), (1, 0, 0), osim.Constant(0.05))
    pwl = osim.PiecewiseLinearFunction()
    for x, y in ((-2.0, -0.02), (0.0, -0.01), (1.0, 0.0)):
        pwl.addPoint(x, y)
    _axis(pat, 4, ("beta",), (0, 1, 0), pwl)
    _axis(pat, 5, (), (0, 0, 1), osim.Constant(0.0))
    m.addJoint(
        osim.CustomJoint(
            "patellofemoral", thigh, v3(0.05, -0.38, 0), v3(0, 0, 0), patella, v3(0, 0, 0), v3(0, 0, 0), pat
        )
    )
    knee_q = m.getJointSet().get("knee").upd_coordinates(0)
    knee_q.setRangeMin(-2.0)
    knee_q.setRangeMax(0.2)
    knee_q.setDefaultValue(-0.3)
    beta = m.getJointSet().get("patellofemoral").upd_coordinates(0)
    beta.setRangeMin(-2.0)
    beta.setRangeMax(0.2)
    beta.set_locked(False)
    c = osim.CoordinateCouplerConstraint()
    c.setName("patella_coupler")
    names = osim.ArrayStr()
    names.append("knee_angle")
    c.setIndependentCoordinateNames(names)
    c.setDependentCoordinateName("beta")
    c.setFunction(osim.LinearFunction(0.8, 0.05))
    m.addConstraint(c)
    return m


def frames_model() -> osim.Model:
    """Offset frames in every place a file holds them: a body's components (one on another), the
    model's components, and a joint's own frames; a joint whose parent socket names a body's frame."""
    m = base_model("frames")
    upper, lower = m.getBodySet().get("upper"), m.getBodySet().get("lower")
    elbow_site = osim.PhysicalOffsetFrame(
        "elbow_site", upper, osim.Transform(osim.Rotation(), v3(0, -0.3, 0.01))
    )
    upper.addComponent(elbow_site)
    tip = osim.PhysicalOffsetFrame("tip", elbow_site, osim.Transform(v3(0.0, -0.02, 0.0)))
    tip.set_orientation(v3(0.3, -0.2, 0.1))
    elbow_site.addComponent(tip)
    mount = osim.PhysicalOffsetFrame("mount", m.getGround(), osim.Transform(v3(0.1, 1.2, -0.1)))
    mount.set_orientation(v3(0.0, 0.5, 0.0))
    m.addComponent(mount)
    m.addJoint(
        osim.PinJoint("shoulder", mount, v3(0, 0, 0), v3(0.2, 0, 0), upper, v3(0, 0.2, 0), v3(0, 0.1, 0))
    )
    m.addJoint(osim.PinJoint("elbow", tip, lower))
    return m


def pin_arm(name: str) -> osim.Model:
    """Ground -> upper (PinJoint `shoulder`, coordinate `q`) -> lower (PinJoint `elbow`, `r`)."""
    m = base_model(name)
    upper, lower = m.getBodySet().get("upper"), m.getBodySet().get("lower")
    m.addJoint(
        osim.PinJoint("shoulder", m.getGround(), v3(0, 1, 0), v3(0, 0, 0), upper, v3(0, 0.2, 0), v3(0, 0, 0))
    )
    m.addJoint(osim.PinJoint("elbow", upper, v3(0, -0.3, 0), v3(0, 0, 0), lower, v3(0, 0.15, 0), v3(0, 0, 0)))
    m.getJointSet().get("shoulder").upd_coordinates(0).setName("q")
    m.getJointSet().get("elbow").upd_coordinates(0).setName("r")
    return m


def pin_arm_ranges(m: osim.Model) -> None:
    """pin_arm's coordinates over the ranges the path tests sample: q in [-1, 1], r in [-0.3, 2.3]."""
    for joint, lo, hi in (("shoulder", -1.0, 1.0), ("elbow", -0.3, 2.3)):
        c = m.getJointSet().get(joint).upd_coordinates(0)
        c.setRangeMin(lo)
        c.setRangeMax(hi)


def _append(path: osim.GeometryPath, point, frame: str, coords: dict[str, str]) -> None:
    """Append a path point whose sockets name `frame` and the coordinates `coords` by path."""
    point.updSocket("parent_frame").setConnecteePath(frame)
    for socket, coord in coords.items():
        point.updSocket(socket).setConnecteePath(coord)
    path.updPathPointSet().cloneAndAppend(point)


def path_points_model() -> osim.Model:
    """A muscle over both joints with each path point class: fixed points on the ground and the
    lower arm, a ConditionalPathPoint active over part of the elbow's range, a MovingPathPoint whose
    location is a spline, a line and a constant of the elbow angle (OpenSim wants one coordinate
    for all three)."""
    m = pin_arm("path_points")
    mus = osim.Millard2012EquilibriumMuscle("flexor", 300.0, 0.12, 0.2, 0.1)
    path = mus.updGeometryPath()
    path.appendNewPathPoint("origin", m.getGround(), v3(0.05, 1.1, 0.0))
    via = osim.ConditionalPathPoint()
    via.setName("via")
    via.set_location(v3(0.03, -0.25, 0.01))
    via.setRangeMin(-0.5)
    via.setRangeMax(1.2)
    _append(path, via, "/bodyset/upper", {"coordinate": "/jointset/elbow/r"})
    moving = osim.MovingPathPoint()
    moving.setName("moving")
    moving.set_x_location(spline((-1.0, 0.0, 1.0, 2.0), (0.02, 0.03, 0.035, 0.03)))
    moving.set_y_location(osim.LinearFunction(0.01, 0.12))
    moving.set_z_location(osim.Constant(0.004))
    _append(
        path,
        moving,
        "/bodyset/lower",
        {
            "x_coordinate": "/jointset/elbow/r",
            "y_coordinate": "/jointset/elbow/r",
            "z_coordinate": "/jointset/elbow/r",
        },
    )
    path.appendNewPathPoint("insertion", m.getBodySet().get("lower"), v3(0.02, 0.05, 0.0))
    m.addForce(mus)
    return m


#: (class, name, quadrant, active) of the wrap objects wrap_model puts on the upper arm
WRAPS = (
    ("WrapCylinder", "cyl", "-y", True),
    ("WrapSphere", "ball", "+x", False),
    ("WrapEllipsoid", "egg", "all", True),
    ("WrapCylinder", "cyl_z", "z", True),
)


def wrap_model() -> osim.Model:
    """Each wrap class on the upper arm, turned and shifted, with its quadrant; one muscle wraps
    over the cylinder and the sphere (whole path, then points 2-3, by the midpoint method), another
    over the ellipsoid (axial) and the z cylinder."""
    m = pin_arm("wraps")
    upper = m.getBodySet().get("upper")
    objs = {}
    for i, (cls, name, quadrant, active) in enumerate(WRAPS):
        w = getattr(osim, cls)()
        w.setName(name)
        w.set_quadrant(quadrant)
        w.set_active(active)
        w.set_translation(v3(0.01 * i, -0.3 + 0.01 * i, 0.002 * i))
        w.set_xyz_body_rotation(v3(0.1 * i, -0.2, 0.3 * i))
        if cls == "WrapCylinder":
            w.set_radius(0.02 + 0.01 * i)
            w.set_length(0.1 + 0.01 * i)
        elif cls == "WrapSphere":
            w.set_radius(0.035)
        else:
            w.set_dimensions(v3(0.03, 0.02, 0.04))
        upper.addWrapObject(w)
        objs[name] = w
    for name, wraps in (
        ("triceps", (("cyl", None, None), ("ball", (2, 3), "midpoint"))),
        ("deltoid", (("egg", None, "axial"), ("cyl_z", (1, 2), None))),
    ):
        mus = osim.Thelen2003Muscle(name, 500.0, 0.1, 0.15, 0.0)
        path = mus.updGeometryPath()
        path.appendNewPathPoint(f"{name}_o", m.getGround(), v3(-0.03, 1.1, 0.0))
        path.appendNewPathPoint(f"{name}_mid", upper, v3(-0.04, -0.1, 0.0))
        path.appendNewPathPoint(f"{name}_i", m.getBodySet().get("lower"), v3(-0.02, 0.17, 0.0))
        m.addForce(mus)
        for k, (obj, rng, method) in enumerate(wraps):
            path.addPathWrap(objs[obj])
            pw = path.updWrapSet().get(k)
            pw.setName(f"{name}_over_{obj}")
            if rng is not None:
                pw.set_range(0, rng[0])
                pw.set_range(1, rng[1])
            if method is not None:
                pw.set_method(method)
    return m


def muscles_model() -> osim.Model:
    """A Thelen2003Muscle, a Millard2012EquilibriumMuscle and a DeGrooteFregly2016Muscle with the
    properties they share away from their defaults, and a CoordinateActuator (not a muscle)."""
    m = pin_arm("muscles")
    lower = m.getBodySet().get("lower")
    for cls, name, f0, l0, ls, alpha, vmax in (
        ("Thelen2003Muscle", "biceps", 400.0, 0.116, 0.272, 0.1, 8.0),
        ("Millard2012EquilibriumMuscle", "brachialis", 987.26, 0.0858, 0.0535, 0.05, 12.5),
        ("DeGrooteFregly2016Muscle", "brachioradialis", 261.33, 0.1726, 0.133, 0.0, 9.0),
    ):
        mus = getattr(osim, cls)()
        mus.setName(name)
        mus.set_max_isometric_force(f0)
        mus.set_optimal_fiber_length(l0)
        mus.set_tendon_slack_length(ls)
        mus.set_pennation_angle_at_optimal(alpha)
        mus.set_max_contraction_velocity(vmax)
        mus.addNewPathPoint(f"{name}_o", m.getGround(), v3(0.02, 1.05, 0.0))
        mus.addNewPathPoint(f"{name}_i", lower, v3(0.02, 0.1, 0.0))
        m.addForce(mus)
    act = osim.CoordinateActuator("r")
    act.setName("elbow_motor")
    m.addForce(act)
    return m


def with_muscles(m: osim.Model, muscles: dict[str, list[tuple[str, tuple]]]) -> osim.Model:
    """Add a DeGrooteFregly2016Muscle per name, through (frame path, location) points."""
    for name, points in muscles.items():
        mus = osim.DeGrooteFregly2016Muscle()
        mus.setName(name)
        path = mus.updGeometryPath()
        for k, (frame, at) in enumerate(points):
            point = osim.PathPoint()
            point.setName(f"{name}_{k}")
            point.set_location(v3(*at))
            _append(path, point, frame, {})
        m.addForce(mus)
    return m


#: Muscles over both joints of joint_model / linear_custom_model: from the ground, the upper body and
#: one of its offset frames, to the lower body
ARM_MUSCLES = {
    "flexor": [
        ("/ground", (0.05, 1.1, 0.02)),
        ("/bodyset/upper", (0.04, -0.2, 0.01)),
        ("/bodyset/lower", (0.03, 0.05, 0.0)),
    ],
    "extensor": [
        ("/ground", (-0.06, 0.95, -0.03)),
        ("/bodyset/upper", (-0.05, -0.28, 0.02)),
        ("/bodyset/lower", (-0.02, 0.1, 0.03)),
    ],
    "short": [("/bodyset/upper/site", (0.0, 0.0, 0.03)), ("/bodyset/lower", (0.01, -0.05, -0.02))],
}


def muscled_joint_model(kind: str, unlock: bool = False) -> osim.Model:
    """joint_model(kind) with an offset frame on the upper body and ARM_MUSCLES (`unlock`: none of
    its coordinates locked)."""
    m = joint_model(kind)
    if unlock:
        j = m.getJointSet().get("elbow")
        for i in range(j.numCoordinates()):
            j.upd_coordinates(i).set_locked(False)
    upper = m.getBodySet().get("upper")
    site = osim.PhysicalOffsetFrame("site", upper, osim.Transform(v3(0.02, -0.25, 0.0)))
    site.set_orientation(v3(0.2, 0.1, -0.3))
    upper.addComponent(site)
    return with_muscles(m, ARM_MUSCLES)


def linear_custom_model() -> osim.Model:
    """Two CustomJoints of linear functions: a shoulder of three rotations (slopes 1, -1 and 0.5, with
    intercepts; a non-unit axis) after a translation linear in its own coordinate and a constant one;
    an elbow of a rotation with a constant rotation before it and a locked one after it."""
    m = base_model("linear_custom")
    upper, lower = m.getBodySet().get("upper"), m.getBodySet().get("lower")
    st = osim.SpatialTransform()
    _axis(st, 0, ("sh_plane",), (0, 1, 0), osim.LinearFunction(1.0, 0.1))
    _axis(st, 1, ("sh_elv",), (0, 0, 2), osim.LinearFunction(-1.0, 0.0))
    _axis(st, 2, ("sh_rot",), (0.2, 1, 0), osim.LinearFunction(0.5, -0.2))
    _axis(st, 3, ("sh_slide",), (1, 0, 0), osim.LinearFunction(1.0, 0.01))
    _axis(st, 4, (), (0, 1, 0), osim.Constant(0.02))
    _axis(st, 5, (), (0, 0, 1), osim.Constant(0.0))
    m.addJoint(
        osim.CustomJoint(
            "shoulder", m.getGround(), v3(0, 1, 0), v3(0, 0.3, 0), upper, v3(0, 0.2, 0), v3(0.1, 0, 0), st
        )
    )
    st = osim.SpatialTransform()
    _axis(st, 0, (), (1, 0, 0), osim.Constant(0.15))
    _axis(st, 1, ("el_flex",), (0, 0, 1), osim.LinearFunction(1.0, 0.0))
    _axis(st, 2, ("el_carry",), (0, 1, 0), osim.LinearFunction(1.0, 0.0))
    m.addJoint(
        osim.CustomJoint(
            "elbow", upper, v3(0.01, -0.3, 0.0), v3(0, 0, 0.1), lower, v3(0, 0.15, 0), v3(0, 0, 0), st
        )
    )
    for joint, name, lo, hi, default in (
        ("shoulder", "sh_plane", -1.0, 1.5, 0.2),
        ("shoulder", "sh_elv", -1.5, 0.3, -0.4),
        ("shoulder", "sh_rot", -1.0, 1.0, 0.0),
        ("shoulder", "sh_slide", -0.02, 0.03, 0.0),
        ("elbow", "el_flex", 0.0, 2.4, 1.0),
        ("elbow", "el_carry", -0.3, 0.3, 0.17),
    ):
        c = (
            m.getJointSet()
            .get(joint)
            .upd_coordinates(
                [
                    m.getJointSet().get(joint).get_coordinates(i).getName()
                    for i in range(m.getJointSet().get(joint).numCoordinates())
                ].index(name)
            )
        )
        c.setRangeMin(lo)
        c.setRangeMax(hi)
        c.setDefaultValue(default)
        c.set_locked(name == "el_carry")
        c.set_clamped(name == "sh_elv")
    site = osim.PhysicalOffsetFrame("site", upper, osim.Transform(v3(0.02, -0.25, 0.0)))
    site.set_orientation(v3(0.2, 0.1, -0.3))
    upper.addComponent(site)
    return with_muscles(m, ARM_MUSCLES)


def _muscle(m: osim.Model, name: str, points, wraps=()) -> None:
    """A DeGrooteFregly2016Muscle through (frame, location[, (coordinate, lo, hi)]) points and over
    (wrap object, range or None[, method]) wraps."""
    mus = osim.DeGrooteFregly2016Muscle()
    mus.setName(name)
    path = mus.updGeometryPath()
    for k, (frame, at, *cond) in enumerate(points):
        if cond:
            point = osim.ConditionalPathPoint()
            point.setRangeMin(cond[0][1])
            point.setRangeMax(cond[0][2])
            coords = {"coordinate": cond[0][0]}
        else:
            point, coords = osim.PathPoint(), {}
        point.setName(f"{name}_{k}")
        point.set_location(v3(*at))
        _append(path, point, frame, coords)
    m.addForce(mus)
    for k, (obj, rng, *method) in enumerate(wraps):
        path.addPathWrap(m.getBodySet().get("upper").getWrapObject(obj))
        pw = path.updWrapSet().get(k)
        pw.setName(f"{name}_over_{obj}")
        if method:
            pw.set_method(method[0])
        if rng is not None:
            pw.set_range(0, rng[0])
            pw.set_range(1, rng[1])


def wrapped_arm_model() -> osim.Model:
    """pin_arm with a cylinder behind the elbow (quadrant -x), a sphere in front of it and one at the
    shoulder, and muscles over them: one wrap over a whole path of two segments, a conditional point
    inside a wrap's range, and two wraps over two segments of one path."""
    m = pin_arm("wrapped_arm")
    pin_arm_ranges(m)
    upper = m.getBodySet().get("upper")
    for cls, name, at, rot, size, quadrant in (
        ("WrapCylinder", "elbow_back", (-0.005, -0.3, 0.0), (0.0, 0.0, 0.1), (0.025, 0.12), "-x"),
        ("WrapSphere", "elbow_ball", (0.0283, -0.2858, 0.0), (0.0, 0.0, 0.0), (0.02187,), "all"),
        ("WrapSphere", "elbow_front", (0.01, -0.29, 0.005), (0.2, 0.1, 0.0), (0.022,), "all"),
        ("WrapSphere", "shoulder_ball", (0.0, 0.2, 0.0), (0.0, 0.0, 0.0), (0.035,), "-x"),
        ("WrapEllipsoid", "head", (0.0, 0.19, 0.0), (0.3, 0.0, 0.2), (0.03, 0.04, 0.025), "all"),
        ("WrapEllipsoid", "head_front", (0.005, 0.2, 0.0), (0.0, 0.2, 0.0), (0.035, 0.03, 0.03), "+x"),
    ):
        w = getattr(osim, cls)()
        w.setName(name)
        w.set_translation(v3(*at))
        w.set_xyz_body_rotation(v3(*rot))
        if cls == "WrapEllipsoid":
            w.set_dimensions(v3(*size))
        else:
            w.set_radius(size[0])
        if cls == "WrapCylinder":
            w.set_length(size[1])
        w.set_quadrant(quadrant)
        upper.addWrapObject(w)
    lower, up = "/bodyset/lower", "/bodyset/upper"
    _muscle(
        m,
        "extensor",
        [(up, (-0.03, -0.1, 0.0)), (up, (-0.035, -0.22, 0.01)), (lower, (-0.02, 0.1, 0.0))],
        [("elbow_back", None)],
    )
    _muscle(
        m,
        "flexor",
        [("/ground", (0.05, 1.1, 0.02)), (up, (0.04, -0.12, 0.0)), (lower, (0.03, 0.1, 0.01))],
        [("elbow_front", None)],
    )
    _muscle(
        m,
        "gated",
        [
            (up, (-0.03, -0.05, 0.0)),
            (up, (-0.04, -0.25, 0.0), ("/jointset/elbow/r", -0.5, 0.8)),
            (lower, (-0.02, 0.08, 0.0)),
        ],
        [("elbow_back", (1, 3))],
    )
    points = [
        (up, (0.0207, -0.1605, 0.0084)),
        (lower, (0.0152, 0.14, -0.0085)),
        (lower, (-0.0009, -0.0681, -0.0073)),
    ]
    _muscle(m, "pronator", points, [("elbow_ball", None)])  # either of its segments wraps, by pose
    for name, origin, insertion, obj, method in (
        ("deltoid_hybrid", (0.06, 1.12, 0.0), (0.03, 0.05, 0.0), "head", "hybrid"),
        ("deltoid_midpoint", (0.055, 1.11, 0.01), (0.028, 0.05, 0.005), "head", "midpoint"),
        ("deltoid_axial", (0.07, 1.08, -0.02), (0.035, 0.06, -0.01), "head_front", "axial"),
    ):
        _muscle(m, name, [("/ground", origin), (up, insertion)], [(obj, None, method)])
    _muscle(
        m,
        "long_head",
        [("/ground", (-0.05, 1.12, 0.0)), (up, (-0.045, -0.1, 0.0)), (lower, (-0.025, 0.12, 0.0))],
        [("shoulder_ball", (1, 2)), ("elbow_back", (2, 3))],
    )
    return m


def coupled_model() -> osim.Model:
    """pin_arm with a finger on the lower body, its PinJoint's angle `f` coupled to the elbow's by a
    line (a scaled LinearFunction), and a muscle over the elbow and the finger."""
    m = pin_arm("coupled")
    pin_arm_ranges(m)
    lower = m.getBodySet().get("lower")
    finger = body("finger", 0.3, (0.0, -0.04, 0.0), (0.001, 0.0005, 0.001, 0.0, 0.0, 0.0))
    m.addBody(finger)
    m.addJoint(
        osim.PinJoint("knuckle", lower, v3(0, -0.15, 0), v3(0, 0, 0.2), finger, v3(0, 0.0, 0), v3(0, 0, 0))
    )
    m.getJointSet().get("knuckle").upd_coordinates(0).setName("f")
    c = osim.CoordinateCouplerConstraint()
    c.setName("finger_follows_elbow")
    names = osim.ArrayStr()
    names.append("r")
    c.setIndependentCoordinateNames(names)
    c.setDependentCoordinateName("f")
    c.setFunction(osim.LinearFunction(0.6, 0.1))
    osim.PropertyHelper.setValueDouble(0.8, c.updPropertyByName("scale_factor"))
    m.addConstraint(c)
    return with_muscles(
        m,
        {
            "digit_flexor": [
                ("/bodyset/upper", (0.03, -0.2, 0.0)),
                ("/bodyset/lower", (0.025, 0.05, 0.0)),
                ("/bodyset/finger", (0.01, -0.06, 0.0)),
            ]
        },
    )


def spline_knee_model() -> osim.Model:
    """A knee as gait models have it: its rotation a line of knee_angle, a second rotation and two
    translations splines of it (one a MultiplierFunction); a patella whose every axis is a spline of
    `beta`, and beta held on a spline of knee_angle by a CoordinateCouplerConstraint (so beta has no
    DOF of its own); muscles over the knee and onto the patella."""
    m = base_model("spline_knee", ("thigh", "shank", "patella"))
    thigh, shank, patella = (m.getBodySet().get(n) for n in ("thigh", "shank", "patella"))
    m.addJoint(osim.PinJoint("hip", m.getGround(), v3(0, 1, 0), v3(0, 0, 0), thigh, v3(0, 0, 0), v3(0, 0, 0)))
    m.getJointSet().get("hip").upd_coordinates(0).setName("hip_flexion")
    knee = osim.SpatialTransform()
    _axis(knee, 0, ("knee_angle",), (0, 0, 1), osim.LinearFunction(1.0, 0.0))
    _axis(knee, 1, ("knee_angle",), (1, 0, 0), spline((-2.0, -1.0, 0.0, 0.3), (0.05, 0.03, 0.0, -0.01)))
    _axis(knee, 2, (), (0, 1, 0), osim.Constant(0.0))
    _axis(
        knee,
        3,
        ("knee_angle",),
        (1, 0, 0),
        spline((-2.0, -1.0, -0.5, 0.0, 0.3), (-0.004, 0.001, 0.002, 0.003, 0.0025)),
    )
    inner = spline((-2.0, -1.0, 0.0, 0.3), (-0.41, -0.395, -0.39, -0.392))
    inner.thisown = False  # the MultiplierFunction owns it
    _axis(knee, 4, ("knee_angle",), (0, 1, 0), osim.MultiplierFunction(inner, 0.98))
    _axis(knee, 5, (), (0, 0, 1), osim.Constant(0.0))
    m.addJoint(
        osim.CustomJoint("knee", thigh, v3(0, -0.02, 0), v3(0, 0, 0), shank, v3(0, 0, 0), v3(0, 0, 0), knee)
    )
    pat = osim.SpatialTransform()
    _axis(pat, 0, ("beta",), (0, 0, 1), spline((-2.0, -1.0, 0.0, 0.3), (-1.2, -0.7, 0.0, 0.15)))
    _axis(pat, 1, (), (0, 1, 0), osim.Constant(0.0))
    _axis(pat, 2, (), (1, 0, 0), osim.Constant(0.0))
    _axis(pat, 3, ("beta",), (1, 0, 0), spline((-2.0, -1.0, 0.0, 0.3), (0.02, 0.035, 0.05, 0.052)))
    _axis(pat, 4, ("beta",), (0, 1, 0), spline((-2.0, -1.0, 0.0, 0.3), (-0.43, -0.41, -0.4, -0.398)))
    _axis(pat, 5, (), (0, 0, 1), osim.Constant(0.0))
    m.addJoint(
        osim.CustomJoint(
            "patellofemoral", thigh, v3(0, 0, 0), v3(0, 0, 0), patella, v3(0, 0, 0), v3(0, 0, 0), pat
        )
    )
    for joint, name, lo, hi, default in (
        ("hip", "hip_flexion", -0.5, 1.5, 0.2),
        ("knee", "knee_angle", -2.0, 0.3, -0.4),
    ):
        c = m.getJointSet().get(joint).upd_coordinates(0)
        c.setRangeMin(lo)
        c.setRangeMax(hi)
        c.setDefaultValue(default)
    beta = m.getJointSet().get("patellofemoral").upd_coordinates(0)
    beta.setRangeMin(-2.0)
    beta.setRangeMax(0.3)
    c = osim.CoordinateCouplerConstraint()
    c.setName("patella_follows_knee")
    names = osim.ArrayStr()
    names.append("knee_angle")
    c.setIndependentCoordinateNames(names)
    c.setDependentCoordinateName("beta")
    c.setFunction(spline((-2.0, -1.0, 0.0, 0.3), (-2.0, -0.95, 0.0, 0.31)))
    m.addConstraint(c)
    return with_muscles(
        m,
        {
            "vastus": [("/bodyset/thigh", (0.03, -0.2, 0.0)), ("/bodyset/patella", (0.01, 0.02, 0.0))],
            "patellar_ligament": [
                ("/bodyset/patella", (0.0, -0.03, 0.0)),
                ("/bodyset/shank", (0.04, -0.45, 0.0)),
            ],
            "biceps_femoris": [("/ground", (-0.05, 1.0, 0.02)), ("/bodyset/shank", (-0.03, -0.47, 0.0))],
        },
    )


def shared_wraps_model() -> osim.Model:
    """Two PathWraps over one muscle's whole path, as arm26's long triceps has them: a cylinder on the
    ground at the shoulder and an ellipsoid on the humeral head, which at some poses wrap the same
    segment one after the other (OpenSim then iterates them); and the same muscle over a moving
    point."""
    m = pin_arm("shared_wraps")
    pin_arm_ranges(m)
    cylinder = osim.WrapCylinder()
    cylinder.setName("glenoid")
    cylinder.set_translation(v3(-0.0246, 1.0124, 0.0))
    cylinder.set_radius(0.0175)
    cylinder.set_length(0.05)
    m.getGround().addWrapObject(cylinder)
    head = osim.WrapEllipsoid()
    head.setName("humeral_head")
    head.set_translation(v3(0.0, 0.2, 0.0))
    head.set_dimensions(v3(0.0235, 0.0288, 0.0181))
    m.getBodySet().get("upper").addWrapObject(head)
    mus = osim.DeGrooteFregly2016Muscle()
    mus.setName("capsular")
    path = mus.updGeometryPath()
    points = (
        ("/ground", (-0.026, 1.0301, 0.0093)),
        ("/bodyset/upper", (0.0074, 0.0728, 0.0094)),
        ("/bodyset/lower", (0.0, 0.1, 0.0)),
    )
    for k, (frame, at) in enumerate(points):
        point = osim.PathPoint()
        point.setName(f"capsular_{k}")
        point.set_location(v3(*at))
        _append(path, point, frame, {})
    m.addForce(mus)
    path.addPathWrap(cylinder)
    path.addPathWrap(head)
    mus = osim.DeGrooteFregly2016Muscle()  # the same over a moving point
    mus.setName("capsular_moving")
    path = mus.updGeometryPath()
    for k, (frame, at) in enumerate(points):
        if k == 1:
            point = osim.MovingPathPoint()
            point.set_x_location(spline((-1.0, 0.0, 1.0), (0.005, 0.0074, 0.01)))
            point.set_y_location(osim.Constant(at[1]))
            point.set_z_location(osim.Constant(at[2]))
            coords = {f"{a}_coordinate": "/jointset/shoulder/q" for a in "xyz"}
        else:
            point, coords = osim.PathPoint(), {}
            point.set_location(v3(*at))
        point.setName(f"capsular_moving_{k}")
        _append(path, point, frame, coords)
    m.addForce(mus)
    path.addPathWrap(cylinder)
    path.addPathWrap(head)
    return m


def moving_points_model() -> osim.Model:
    """Moving points: one whose next point is on its own bone (OpenSim then takes no pull along its
    coordinate from that segment), one on a turned offset frame, curves of each kind (a SimmSpline,
    a piecewise linear function, a MultiplierFunction of a line, a constant), and a conditional
    point beside one."""
    m = pin_arm("moving_points")
    pin_arm_ranges(m)
    upper = m.getBodySet().get("upper")
    site = osim.PhysicalOffsetFrame("site", upper, osim.Transform(v3(0.02, -0.2, 0.01)))
    site.set_orientation(v3(0.3, -0.2, 0.5))
    upper.addComponent(site)

    def moving(name, frame, coordinate, fx, fy, fz):
        p = osim.MovingPathPoint()
        p.setName(name)
        p.set_x_location(fx)
        p.set_y_location(fy)
        p.set_z_location(fz)
        coords = {f"{a}_coordinate": coordinate for a in "xyz"}
        return p, frame, coords

    pwl = osim.PiecewiseLinearFunction()
    for x, y in ((-0.3, 0.12), (0.5, 0.1), (1.5, 0.08), (2.3, 0.09)):
        pwl.addPoint(x, y)
    inner = osim.LinearFunction(0.01, 0.005)
    inner.thisown = False  # the MultiplierFunction owns it
    muscles = {
        "patellar": [
            (osim.PathPoint(), "/ground", (0.05, 1.1, 0.02)),
            (osim.PathPoint(), "/bodyset/upper", (0.04, -0.25, 0.0)),
            moving(
                "patellar_moving",
                "/bodyset/lower",
                "/jointset/elbow/r",
                spline((-0.3, 0.4, 1.2, 2.3), (0.03, 0.04, 0.035, 0.02)),
                pwl,
                osim.MultiplierFunction(inner, 1.5),
            ),
            (osim.PathPoint(), "/bodyset/lower", (0.02, -0.05, 0.0)),  # on the moving point's bone
        ],
        "sited": [
            moving(
                "sited_moving",
                "/bodyset/upper/site",
                "/jointset/shoulder/q",
                spline((-1.0, 0.0, 1.0), (0.0, 0.01, 0.0)),
                osim.Constant(0.02),
                osim.LinearFunction(-0.01, 0.0),
            ),
            (
                osim.ConditionalPathPoint(),
                "/bodyset/upper",
                (0.03, -0.28, 0.01),
                ("/jointset/elbow/r", -0.3, 1.0),
            ),
            (osim.PathPoint(), "/bodyset/lower", (0.025, 0.1, 0.0)),
        ],
    }
    for name, points in muscles.items():
        mus = osim.DeGrooteFregly2016Muscle()
        mus.setName(name)
        path = mus.updGeometryPath()
        for k, entry in enumerate(points):
            if isinstance(entry[0], osim.MovingPathPoint):
                point, frame, coords = entry
            else:
                point, frame, at, *cond = entry
                point.setName(f"{name}_{k}")
                point.set_location(v3(*at))
                coords = {}
                if cond:
                    point.setRangeMin(cond[0][1])
                    point.setRangeMax(cond[0][2])
                    coords = {"coordinate": cond[0][0]}
            _append(path, point, frame, coords)
        m.addForce(mus)
    return m


# -- the same model as OpenSim holds it, in body.osim's types -----------------------------------------


def _vec(v, n: int = 3) -> tuple[float, ...]:
    return tuple(float(v.get(i)) for i in range(n))


def _path(component) -> str:
    return component.getAbsolutePathString()


def function(f):
    """An opensim Function as body.osim's data."""
    from body.osim import types as t

    kind = f.getConcreteClassName()
    if kind == "Constant":
        return t.Constant(osim.Constant.safeDownCast(f).getValue())
    if kind == "LinearFunction":
        lf = osim.LinearFunction.safeDownCast(f)
        return t.LinearFunction((lf.getSlope(), lf.getIntercept()))
    if kind in ("SimmSpline", "PiecewiseLinearFunction"):
        s = getattr(osim, kind).safeDownCast(f)
        n = s.getSize()
        return getattr(t, kind)(tuple(s.getX(i) for i in range(n)), tuple(s.getY(i) for i in range(n)))
    if kind == "PolynomialFunction":
        c = osim.PolynomialFunction.safeDownCast(f).getCoefficients()
        return t.PolynomialFunction(tuple(c.get(i) for i in range(c.size())))
    if kind == "MultiplierFunction":
        mf = osim.MultiplierFunction.safeDownCast(f)
        return t.MultiplierFunction(function(mf.getFunction()), mf.getScale())
    raise ValueError(kind)


MOTION = {1: "rotational", 2: "translational", 3: "coupled", 0: "undefined"}


def _wraps(frame):
    from body.osim import types as t

    out = []
    ws = frame.getWrapObjectSet()
    for i in range(ws.getSize()):
        w = ws.get(i)
        kind = w.getConcreteClassName()
        if kind not in ("WrapCylinder", "WrapSphere", "WrapEllipsoid"):
            continue  # the reader drops it
        common = dict(
            name=w.getName(),
            xyz_body_rotation=_vec(w.get_xyz_body_rotation()),
            translation=_vec(w.get_translation()),
            quadrant=w.get_quadrant(),
            active=w.get_active(),
        )
        w = getattr(osim, kind).safeDownCast(w)
        if kind == "WrapCylinder":
            out.append(t.WrapCylinder(**common, radius=w.get_radius(), length=w.get_length()))
        elif kind == "WrapSphere":
            out.append(t.WrapSphere(**common, radius=w.get_radius()))
        else:
            out.append(t.WrapEllipsoid(**common, dimensions=_vec(w.get_dimensions())))
    return tuple(out)


def _offset(f):
    from body.osim import types as t

    f = osim.PhysicalOffsetFrame.safeDownCast(f)
    return t.PhysicalOffsetFrame(
        name=f.getName(),
        path=_path(f),
        socket_parent=f.getSocket("parent").getConnecteePath(),
        parent=_path(f.getParentFrame()),
        translation=_vec(f.get_translation()),
        orientation=_vec(f.get_orientation()),
    )


def _point(p):
    from body.osim import types as t

    kind = p.getConcreteClassName()
    common = dict(
        name=p.getName(),
        socket_parent_frame=p.getSocket("parent_frame").getConnecteePath(),
        parent_frame=_path(p.getParentFrame()),
    )
    if kind == "MovingPathPoint":
        mp = osim.MovingPathPoint.safeDownCast(p)
        return t.MovingPathPoint(
            **common,
            x_location=function(mp.get_x_location()),
            y_location=function(mp.get_y_location()),
            z_location=function(mp.get_z_location()),
            x_coordinate=_path(mp.getXCoordinate()),
            y_coordinate=_path(mp.getYCoordinate()),
            z_coordinate=_path(mp.getZCoordinate()),
        )
    if kind == "ConditionalPathPoint":
        cp = osim.ConditionalPathPoint.safeDownCast(p)
        return t.ConditionalPathPoint(
            **common,
            location=_vec(cp.get_location()),
            socket_coordinate=cp.getSocket("coordinate").getConnecteePath(),
            coordinate=_path(cp.getCoordinate()),
            range=(cp.get_range(0), cp.get_range(1)),
        )
    return t.PathPoint(**common, location=_vec(osim.PathPoint.safeDownCast(p).get_location()))


def from_api(path: Path):
    """The model file as OpenSim reads it, in body.osim's types (without `frames`, `dropped` or
    geometry file names): what the reader must give back."""
    from body.osim import types as t

    m = osim.Model(str(path))
    m.initSystem()
    bodies = []
    for i in range(m.getBodySet().getSize()):
        b = m.getBodySet().get(i)
        inertia = b.getInertia()
        bodies.append(
            t.Body(
                name=b.getName(),
                mass=b.getMass(),
                mass_center=_vec(b.getMassCenter()),
                inertia=_vec(inertia.getMoments()) + _vec(inertia.getProducts()),
                wrap_objects=_wraps(b),
            )
        )
    joints = []
    for i in range(m.getJointSet().getSize()):
        j = m.getJointSet().get(i)
        coords = tuple(
            t.Coordinate(
                name=c.getName(),
                joint=j.getName(),
                motion_type=MOTION[int(c.getMotionType())],
                default_value=c.getDefaultValue(),
                default_speed_value=c.getDefaultSpeedValue(),
                range=(c.getRangeMin(), c.getRangeMax()),
                clamped=c.get_clamped(),
                locked=c.get_locked(),
                prescribed=c.get_prescribed(),
            )
            for c in (j.get_coordinates(k) for k in range(j.numCoordinates()))
        )
        axes = ()
        if j.getConcreteClassName() == "CustomJoint":
            st = osim.CustomJoint.safeDownCast(j).getSpatialTransform()
            axes = []
            for k in range(6):
                a = st.getTransformAxis(k)
                names = a.getCoordinateNamesInArray()
                axes.append(
                    t.TransformAxis(
                        a.getName(),
                        tuple(names.get(n) for n in range(names.getSize())),
                        _vec(a.getAxis()),
                        function(a.get_function()),
                    )
                )
            axes = tuple(axes)
        joints.append(
            t.Joint(
                type=j.getConcreteClassName(),
                name=j.getName(),
                socket_parent_frame=j.getSocket("parent_frame").getConnecteePath(),
                socket_child_frame=j.getSocket("child_frame").getConnecteePath(),
                parent_frame=_path(j.getParentFrame()),
                child_frame=_path(j.getChildFrame()),
                frames=tuple(_offset(j.get_frames(k)) for k in range(j.getPropertyByName("frames").size())),
                coordinates=coords,
                spatial_transform=axes,
            )
        )
    constraints = []
    for i in range(m.getConstraintSet().getSize()):
        c = osim.CoordinateCouplerConstraint.safeDownCast(m.getConstraintSet().get(i))
        if c is None:
            continue  # the reader drops it
        names = c.getIndependentCoordinateNames()
        constraints.append(
            t.CoordinateCouplerConstraint(
                name=c.getName(),
                independent_coordinate_names=tuple(names.get(n) for n in range(names.getSize())),
                dependent_coordinate_name=c.getDependentCoordinateName(),
                coupled_coordinates_function=function(c.getFunction()),
                scale_factor=osim.PropertyHelper.getValueDouble(c.getPropertyByName("scale_factor")),
                enforced=c.get_isEnforced(),
            )
        )
    muscles = []
    for i in range(m.getMuscles().getSize()):
        mus = m.getMuscles().get(i)
        gp = mus.getGeometryPath()
        pps, ws = gp.getPathPointSet(), gp.getWrapSet()
        wraps = tuple(
            t.PathWrap(w.getName(), w.get_wrap_object(), w.getMethodName(), (w.get_range(0), w.get_range(1)))
            for w in (ws.get(k) for k in range(ws.getSize()))
        )
        muscles.append(
            t.Muscle(
                type=mus.getConcreteClassName(),
                name=mus.getName(),
                path=t.GeometryPath(tuple(_point(pps.get(k)) for k in range(pps.getSize())), wraps),
                max_isometric_force=mus.getMaxIsometricForce(),
                optimal_fiber_length=mus.getOptimalFiberLength(),
                tendon_slack_length=mus.getTendonSlackLength(),
                pennation_angle_at_optimal=mus.getPennationAngleAtOptimalFiberLength(),
                max_contraction_velocity=mus.getMaxContractionVelocity(),
                applies_force=mus.get_appliesForce(),
            )
        )
    limits = []
    for i in range(m.getForceSet().getSize()):
        f = osim.CoordinateLimitForce.safeDownCast(m.getForceSet().get(i))
        if f is not None:
            prop = lambda k: osim.PropertyHelper.getValueDouble(f.getPropertyByName(k))  # noqa: E731
            limits.append(
                t.CoordinateLimitForce(
                    name=f.getName(),
                    coordinate=osim.PropertyHelper.getValueString(f.getPropertyByName("coordinate")),
                    **{k: prop(k) for k in t.CoordinateLimitForce.NUMBERS},
                    applies_force=f.get_appliesForce(),
                )
            )
    ground = m.getGround()
    return t.OsimModel(
        file=str(path),
        version=m.getDocumentFileVersion(),
        name=m.getName(),
        gravity=_vec(m.get_gravity()),
        credits=" ".join(m.get_credits().split()),
        publications=" ".join(m.get_publications().split()),
        length_units=m.get_length_units(),
        force_units=m.get_force_units(),
        ground=t.Ground(ground.getName(), (), _wraps(ground)),
        bodies=tuple(bodies),
        joints=tuple(joints),
        constraints=tuple(constraints),
        muscles=tuple(muscles),
        limit_forces=tuple(limits),
    )


#: A model in OpenSim 3.3's layout (joints inside bodies, `body` on path points), written by hand:
#: ground -> upper (PinJoint) -> lower (CustomJoint) -> hand (PinJoint coupled to the elbow), a
#: wrap cylinder and a muscle with each path point class.
LEGACY_33 = """<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="30000">
<Model name="legacy_arm">
  <credits>hand-written</credits>
  <length_units>meters</length_units>
  <force_units>N</force_units>
  <gravity> 0 -9.80665 0</gravity>
  <BodySet>
    <objects>
      <Body name="ground">
        <mass>0</mass>
        <Joint />
        <WrapObjectSet><objects /><groups /></WrapObjectSet>
      </Body>
      <Body name="upper">
        <mass>1.5</mass>
        <mass_center> 0 -0.15 0</mass_center>
        <inertia_xx>0.012</inertia_xx> <inertia_yy>0.003</inertia_yy> <inertia_zz>0.011</inertia_zz>
        <inertia_xy>0.0001</inertia_xy> <inertia_xz>0</inertia_xz> <inertia_yz>-0.0002</inertia_yz>
        <Joint>
          <PinJoint name="shoulder">
            <parent_body>ground</parent_body>
            <location_in_parent>0 1.2 0</location_in_parent>
            <orientation_in_parent>0 0 0.25</orientation_in_parent>
            <location>0 0.02 0</location>
            <orientation>0 0 0</orientation>
            <CoordinateSet><objects>
              <Coordinate name="shoulder_flex">
                <motion_type>rotational</motion_type>
                <default_value>0.2</default_value>
                <range>-1.5 2.5</range>
                <clamped>true</clamped>
              </Coordinate>
            </objects><groups /></CoordinateSet>
            <reverse>false</reverse>
          </PinJoint>
        </Joint>
        <WrapObjectSet><objects>
          <WrapCylinder name="elbow_pulley">
            <xyz_body_rotation>0 0.1 0</xyz_body_rotation>
            <translation>0 -0.3 0</translation>
            <active>true</active>
            <quadrant>-x</quadrant>
            <radius>0.02</radius>
            <length>0.08</length>
          </WrapCylinder>
        </objects><groups /></WrapObjectSet>
      </Body>
      <Body name="lower">
        <mass>1.1</mass>
        <mass_center> 0 -0.12 0</mass_center>
        <inertia_xx>0.007</inertia_xx> <inertia_yy>0.001</inertia_yy> <inertia_zz>0.006</inertia_zz>
        <inertia_xy>0</inertia_xy> <inertia_xz>0</inertia_xz> <inertia_yz>0</inertia_yz>
        <Joint>
          <CustomJoint name="elbow">
            <parent_body>upper</parent_body>
            <location_in_parent>0.005 -0.3 -0.01</location_in_parent>
            <orientation_in_parent>0 0 0</orientation_in_parent>
            <location>0 0 0</location>
            <orientation>0.1 0 0</orientation>
            <CoordinateSet><objects>
              <Coordinate name="elbow_flex">
                <motion_type>rotational</motion_type>
                <default_value>0.5</default_value>
                <range>0 2.2</range>
              </Coordinate>
            </objects><groups /></CoordinateSet>
            <reverse>false</reverse>
            <SpatialTransform>
              <TransformAxis name="rotation1">
                <coordinates>elbow_flex</coordinates>
                <axis>0.05 0.03 0.998</axis>
                <function><LinearFunction><coefficients> 1 0</coefficients></LinearFunction></function>
              </TransformAxis>
              <TransformAxis name="rotation2"><coordinates></coordinates><axis>0 1 0</axis>
                <function><Constant><value>0</value></Constant></function></TransformAxis>
              <TransformAxis name="rotation3"><coordinates></coordinates><axis>1 0 0</axis>
                <function><Constant><value>0</value></Constant></function></TransformAxis>
              <TransformAxis name="translation1"><coordinates>elbow_flex</coordinates><axis>1 0 0</axis>
                <function><SimmSpline><x> 0 1 2.2</x><y> 0 0.002 0.001</y></SimmSpline></function>
              </TransformAxis>
              <TransformAxis name="translation2"><coordinates></coordinates><axis>0 1 0</axis>
                <function><Constant><value>0</value></Constant></function></TransformAxis>
              <TransformAxis name="translation3"><coordinates></coordinates><axis>0 0 1</axis>
                <function><Constant><value>0</value></Constant></function></TransformAxis>
            </SpatialTransform>
          </CustomJoint>
        </Joint>
      </Body>
      <Body name="hand">
        <mass>0.4</mass>
        <mass_center> 0 -0.05 0</mass_center>
        <inertia_xx>0.001</inertia_xx> <inertia_yy>0.0005</inertia_yy> <inertia_zz>0.001</inertia_zz>
        <inertia_xy>0</inertia_xy> <inertia_xz>0</inertia_xz> <inertia_yz>0</inertia_yz>
        <Joint>
          <PinJoint name="wrist">
            <parent_body>lower</parent_body>
            <location_in_parent>0 -0.25 0</location_in_parent>
            <orientation_in_parent>0 0 0</orientation_in_parent>
            <location>0 0 0</location>
            <orientation>0 0 0</orientation>
            <CoordinateSet><objects>
              <Coordinate name="wrist_flex">
                <motion_type>rotational</motion_type>
                <range>-1 1</range>
                <locked>false</locked>
              </Coordinate>
            </objects><groups /></CoordinateSet>
            <reverse>false</reverse>
          </PinJoint>
        </Joint>
      </Body>
    </objects>
    <groups />
  </BodySet>
  <ConstraintSet><objects>
    <CoordinateCouplerConstraint name="wrist_follows_elbow">
      <isDisabled>false</isDisabled>
      <coupled_coordinates_function><LinearFunction><coefficients> 0.5 0</coefficients></LinearFunction>
      </coupled_coordinates_function>
      <independent_coordinate_names> elbow_flex </independent_coordinate_names>
      <dependent_coordinate_name> wrist_flex </dependent_coordinate_name>
      <scale_factor>1</scale_factor>
    </CoordinateCouplerConstraint>
  </objects><groups /></ConstraintSet>
  <ForceSet><objects>
    <Thelen2003Muscle name="biceps">
      <GeometryPath><PathPointSet><objects>
        <PathPoint name="biceps-P1"><location> 0.01 1.15 0.0</location><body>ground</body></PathPoint>
        <ConditionalPathPoint name="biceps-P2">
          <location> 0.02 -0.28 0.0</location><body>upper</body>
          <range> 1.0 2.2</range><coordinate>elbow_flex</coordinate>
        </ConditionalPathPoint>
        <MovingPathPoint name="biceps-P3">
          <location> 0.02 -0.05 0</location><body>lower</body>
          <x_location><SimmSpline><x> 0 1 2.2</x><y> 0.02 0.025 0.03</y></SimmSpline></x_location>
          <x_coordinate>elbow_flex</x_coordinate>
          <y_location><Constant><value>-0.05</value></Constant></y_location>
          <y_coordinate>elbow_flex</y_coordinate>
          <z_location><Constant><value>0</value></Constant></z_location>
          <z_coordinate>elbow_flex</z_coordinate>
        </MovingPathPoint>
      </objects><groups /></PathPointSet>
      <PathWrapSet><objects>
        <PathWrap>
          <wrap_object>elbow_pulley</wrap_object><method>hybrid</method><range>-1 -1</range>
        </PathWrap>
      </objects><groups /></PathWrapSet>
      </GeometryPath>
      <max_isometric_force>600</max_isometric_force>
      <optimal_fiber_length>0.116</optimal_fiber_length>
      <tendon_slack_length>0.27</tendon_slack_length>
      <pennation_angle_at_optimal>0</pennation_angle_at_optimal>
      <max_contraction_velocity>10</max_contraction_velocity>
    </Thelen2003Muscle>
  </objects><groups /></ForceSet>
</Model>
</OpenSimDocument>
"""

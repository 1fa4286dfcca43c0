"""Write the platform's shipped OpenSim upper-limb model, body/models/upper_limb.osim, with the opensim API.

A right arm on a thorax welded to the ground (OpenSim's axes: x forward, y up, z to the right):

* shoulder: a CustomJoint of three rotations, each a LinearFunction (slope 1) of one coordinate, in
  the plane-of-elevation convention of upper-limb models: `elv_angle` turns the plane of elevation
  about the thorax's vertical (0: the frontal plane, abduction; 90 degrees: the sagittal plane,
  flexion), `shoulder_elv` raises the arm in that plane, `shoulder_rot` turns the humerus about its
  long axis, the line from the shoulder's centre to the elbow's (positive: the forearm inwards).
  That axis stands 2.7 degrees off the humerus frame's y axis, so no two of the joint's axes are
  collinear (OpenSim refuses a CustomJoint whose axes are);
* elbow: a PinJoint, `elbow_flex` about an axis tilted a few degrees off the medio-lateral, as the
  humeral trochlea's is; the hand is welded to the forearm at the wrist;
* six DeGrooteFregly2016Muscle: the anterior and the posterior deltoid, the clavicular head of
  pectoralis major, the long head of biceps (over the shoulder and the elbow, held off the distal
  humerus near full extension by a ConditionalPathPoint), brachialis, and the long head of triceps
  (over the shoulder and the elbow), which wraps over a WrapCylinder behind the elbow once it flexes;
* CoordinateLimitForces: the elbow's range, and an elevation clear of the shoulder's singular ones.

The default pose is a ready pose to reach from: the arm raised 30 degrees forward (in the sagittal
plane) and turned out 60 degrees, the elbow at 90 degrees, the hand in front of the shoulder. The
shoulder's coordinates are singular where its axes line up: at an elevation of 2.4 degrees its three
axes fall in one plane, and near 0 and 180 degrees `elv_angle` and `shoulder_rot` turn about nearly
the same axis; the ready pose keeps clear of both.
The bones' display geometry is simple shapes (no mesh files).

    python bench/make_upper_limb_osim.py [--out body/models/upper_limb.osim]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import opensim as osim  # noqa: E402 (after the path insert)

from tests.body.osim_models import _append, _axis, save, v3  # noqa: E402

OUT = ROOT / "body" / "models" / "upper_limb.osim"
DEG = math.pi / 180.0

# Segment inertia: de Leva (1996), "Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters",
# J. Biomech. 29:1223-1230, adult male (reference body mass 73.0 kg): per segment the mass as a
# fraction of the body's, the length between its end points (m), its mass centre's distance from the
# proximal end as a fraction of that length, and its radii of gyration as fractions of that length
# about the sagittal (here x), longitudinal (y) and transverse (z) axes. The trunk runs from the
# cervicale to the mid-hip point; the upper arm and the forearm between joint centres; the hand from
# the wrist's centre to the third metacarpale.
BODY_MASS = 73.0
DE_LEVA = {
    "thorax": (0.4346, 0.6033, 0.5138, (0.328, 0.169, 0.306)),
    "humerus": (0.0271, 0.2817, 0.5772, (0.285, 0.158, 0.269)),
    "forearm": (0.0162, 0.2689, 0.4574, (0.276, 0.121, 0.265)),
    "hand": (0.0061, 0.0862, 0.7900, (0.628, 0.401, 0.513)),
}

#: The thorax's origin, the jugular notch, above the ground (a standing adult)
THORAX_HEIGHT = 1.40
#: The cervicale, about 8 cm behind and 4 cm above the jugular notch, in the thorax's frame
CERVICALE = (-0.08, 0.04, 0.0)
#: The glenohumeral joint's centre in the thorax's frame
SHOULDER = (-0.02, -0.02, 0.17)
#: The direction from the shoulder's centre to the elbow's in the humerus's frame (slightly forward
#: and inward of its y axis): the humerus's long axis
HUMERUS_AXIS = (0.02, -1.0, -0.042)
#: The elbow axis's tilt: body-fixed XYZ angles of the elbow's frames on the humerus and the forearm
ELBOW_TILT = (0.04, -0.05, 0.0)


def _unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return tuple(x / n for x in v)


def _add(a, b):
    return tuple(x + y for x, y in zip(a, b))


UPPER_ARM, FOREARM = DE_LEVA["humerus"][1], DE_LEVA["forearm"][1]
ELBOW = tuple(UPPER_ARM * x for x in _unit(HUMERUS_AXIS))  # the elbow's centre in the humerus's frame
WRIST = (0.0, -FOREARM, 0.0)  # the wrist's centre in the forearm's frame (origin: the elbow's centre)

#: Coordinates: (range, default), radians
COORDINATES = {
    "elv_angle": ((-90 * DEG, 130 * DEG), 90 * DEG),
    "shoulder_elv": ((0.0, 180 * DEG), 30 * DEG),
    "shoulder_rot": ((-90 * DEG, 60 * DEG), -60 * DEG),
    "elbow_flex": ((0.0, 150 * DEG), 90 * DEG),
}

#: The joints' passive ranges (CoordinateLimitForce, degrees): the elbow's anatomical range, and an
#: elevation kept clear of the shoulder's singular ones (the coordinates' ranges are wider)
LIMITS = {"shoulder_elv": (15.0, 165.0), "elbow_flex": (0.0, 150.0)}
LIMIT_STIFFNESS = 2.0  # N m per degree beyond a limit
LIMIT_DAMPING = 0.05  # N m s per degree, beyond a limit
LIMIT_TRANSITION = 5.0  # degrees over which the stiffness and damping ramp in

# Hill parameters: Holzbaur, Murray & Delp (2005), "A model of the upper extremity for simulating
# musculoskeletal surgery and analyzing neuromuscular control", Ann. Biomed. Eng. 33:829-840 (the
# model behind OpenSim's arm26 and MOBL-ARMS), its DELT1, DELT3, PECM1, BIClong, BRA and TRIlong: max
# isometric force (N), optimal fibre length (m), pennation at optimal fibre length (degrees), and max
# contraction velocity 10 optimal fibre lengths per second. A tendon slack length belongs to the path
# it was fitted with, so each here is fitted to this model's path (m): with a rigid tendon, the fibre
# is at its optimal length midway between the path's shortest and longest over the coordinates'
# ranges (a 9-point grid of each). Holzbaur's, for comparison: 0.093, 0.038, 0.003, 0.2723, 0.0535, 0.143.
MUSCLES = {  # max isometric force, optimal fibre length, tendon slack length, pennation
    "anterior_deltoid": (1142.6, 0.0976, 0.0630, 22.0),
    "posterior_deltoid": (259.9, 0.1367, 0.0385, 18.0),
    "pectoralis_clavicular": (364.4, 0.1442, 0.0077, 17.0),
    "biceps_long": (624.3, 0.1157, 0.2267, 0.0),
    "brachialis": (987.3, 0.0858, 0.0272, 0.0),
    "triceps_long": (798.5, 0.1340, 0.1741, 12.0),
}
MAX_CONTRACTION_VELOCITY = 10.0

# Path points: (name, body, location in the body's frame), from origin to insertion. The humerus's
# origin is the shoulder's centre; points near the elbow are given from the elbow's centre (ELBOW +).
# The forearm's origin is the elbow's centre.
PATHS = {
    "anterior_deltoid": [
        ("origin", "thorax", (0.005, 0.01, 0.13)),  # the lateral third of the clavicle, in front
        ("head", "humerus", (0.028, -0.015, 0.012)),  # over the front of the humeral head
        ("insertion", "humerus", (0.006, -0.11, 0.012)),  # the deltoid tuberosity
    ],
    "posterior_deltoid": [
        ("origin", "thorax", (-0.08, 0.0, 0.14)),  # the spine of the scapula
        ("head", "humerus", (-0.026, -0.015, 0.012)),  # over the back of the humeral head
        ("insertion", "humerus", (0.0, -0.11, 0.012)),
    ],
    "pectoralis_clavicular": [
        ("origin", "thorax", (0.02, -0.005, 0.035)),  # the medial half of the clavicle
        ("insertion", "humerus", (0.016, -0.07, 0.006)),  # the crest of the greater tubercle
    ],
    "biceps_long": [
        ("origin", "thorax", (-0.04, 0.0, 0.148)),  # the supraglenoid tubercle
        ("head", "humerus", (0.018, 0.02, 0.008)),  # over the top of the humeral head
        ("groove", "humerus", (0.022, -0.03, 0.006)),  # the intertubercular groove
        ("shaft", "humerus", (0.022, -0.17, -0.002)),
        ("insertion", "forearm", (0.008, -0.048, 0.004)),  # the radial tuberosity
    ],
    "brachialis": [
        ("origin", "humerus", (0.008, -0.17, -0.002)),  # the front of the distal humerus
        ("insertion", "forearm", (0.004, -0.03, 0.0)),  # the ulnar tuberosity
    ],
    "triceps_long": [
        ("origin", "thorax", (-0.055, -0.037, 0.148)),  # the infraglenoid tubercle
        ("shaft", "humerus", (-0.028, -0.13, -0.004)),
        ("distal", "humerus", _add(ELBOW, (-0.032, 0.06, -0.008))),
        ("insertion", "forearm", (-0.022, 0.01, 0.0)),  # the olecranon
    ],
}
#: The biceps's via point over the capitulum (after "shaft") is in its path while the elbow flexes
#: less than this; it lies on the straight path at that angle, so length and moment arm are continuous
BICEPS_LIFT_OFF = 40 * DEG
#: The wrap cylinder behind the elbow, on the humerus, its axis the elbow's: radius, length (m)
ELBOW_CYLINDER = (0.018, 0.06)


def segment(name: str) -> osim.Body:
    """A body with de Leva's mass, mass centre and inertia (principal, about the body's axes)."""
    frac, length, com, radii = DE_LEVA[name]
    mass = frac * BODY_MASS
    moments = [mass * (r * length) ** 2 for r in radii]
    if name == "thorax":  # down the trunk from the cervicale
        centre = _add(CERVICALE, (0.0, -com * length, 0.0))
    elif name == "humerus":  # on the long axis
        centre = tuple(com * x for x in ELBOW)
    else:
        centre = (0.0, -com * length, 0.0)
    return osim.Body(name, mass, v3(*centre), osim.Inertia(*moments, 0.0, 0.0, 0.0))


def shape(body: osim.Body, name: str, geometry, centre) -> None:
    """Display geometry on an offset frame of `body` at `centre`."""
    frame = osim.PhysicalOffsetFrame(f"{name}_geometry", body, osim.Transform(v3(*centre)))
    body.addComponent(frame)
    frame.attachGeometry(geometry)


def shoulder(thorax: osim.Body, humerus: osim.Body) -> osim.CustomJoint:
    st = osim.SpatialTransform()
    long_axis = tuple(-x for x in _unit(HUMERUS_AXIS))  # up the humerus
    for i, (coord, axis) in enumerate(
        (("elv_angle", (0, 1, 0)), ("shoulder_elv", (-1, 0, 0)), ("shoulder_rot", long_axis))
    ):
        _axis(st, i, (coord,), axis, osim.LinearFunction(1.0, 0.0))
    for i, axis in enumerate(((1, 0, 0), (0, 1, 0), (0, 0, 1))):
        _axis(st, 3 + i, (), axis, osim.Constant(0.0))
    zero = v3(0, 0, 0)
    return osim.CustomJoint("shoulder", thorax, v3(*SHOULDER), zero, humerus, zero, zero, st)


def muscle(model: osim.Model, name: str, via: osim.Vec3 | None) -> osim.DeGrooteFregly2016Muscle:
    f0, l0, ls, alpha = MUSCLES[name]
    m = osim.DeGrooteFregly2016Muscle()
    m.setName(name)
    m.set_max_isometric_force(f0)
    m.set_optimal_fiber_length(l0)
    m.set_tendon_slack_length(ls)
    m.set_pennation_angle_at_optimal(alpha * DEG)
    m.set_max_contraction_velocity(MAX_CONTRACTION_VELOCITY)
    path = m.updGeometryPath()
    for point, body, loc in PATHS[name]:
        if point == "insertion" and name == "biceps_long" and via is not None:
            capitulum = osim.ConditionalPathPoint()
            capitulum.setName(f"{name}_capitulum")
            capitulum.set_location(via)
            capitulum.setRangeMin(COORDINATES["elbow_flex"][0][0])
            capitulum.setRangeMax(BICEPS_LIFT_OFF)
            _append(path, capitulum, "/bodyset/humerus", {"coordinate": "/jointset/elbow/elbow_flex"})
        path.appendNewPathPoint(f"{name}_{point}", model.getBodySet().get(body), v3(*loc))
    model.addForce(m)
    return m


def _build(via: osim.Vec3 | None) -> osim.Model:
    """The model; the biceps's ConditionalPathPoint at `via` (none if None)."""
    model = osim.Model()
    model.setName("upper_limb")
    model.set_credits(
        "An adult's right arm with six Hill muscles, written by bench/make_upper_limb_osim.py "
        "of the anthropomimetic co-simulation platform with the opensim API."
    )
    model.set_publications(
        "Segment inertia: de Leva P (1996) J Biomech 29:1223-1230. Muscle parameters: Holzbaur KRS, "
        "Murray WM, Delp SL (2005) Ann Biomed Eng 33:829-840."
    )
    bodies = {n: segment(n) for n in DE_LEVA}
    for b in bodies.values():
        model.addBody(b)
    thorax, humerus, forearm, hand = bodies.values()
    shape(thorax, "thorax", osim.Ellipsoid(0.1, 0.2, 0.14), (-0.08, -0.17, 0.0))
    shape(humerus, "humerus", osim.Cylinder(0.02, UPPER_ARM / 2), tuple(x / 2 for x in ELBOW))
    shape(forearm, "forearm", osim.Cylinder(0.017, FOREARM / 2), (0.0, -FOREARM / 2, 0.0))
    shape(hand, "hand", osim.Brick(v3(0.012, 0.045, 0.04)), (0.0, -0.045, 0.0))

    zero = v3(0, 0, 0)
    model.addJoint(
        osim.WeldJoint("thorax_weld", model.getGround(), v3(0, THORAX_HEIGHT, 0), zero, thorax, zero, zero)
    )
    model.addJoint(shoulder(thorax, humerus))
    tilt = v3(*ELBOW_TILT)
    model.addJoint(osim.PinJoint("elbow", humerus, v3(*ELBOW), tilt, forearm, zero, tilt))
    model.addJoint(osim.WeldJoint("wrist", forearm, v3(*WRIST), zero, hand, zero, zero))
    model.getJointSet().get("elbow").upd_coordinates(0).setName("elbow_flex")
    model.finalizeConnections()
    for name, ((lo, hi), default) in COORDINATES.items():
        c = model.getCoordinateSet().get(name)
        c.setRangeMin(lo)
        c.setRangeMax(hi)
        c.setDefaultValue(default)

    cyl = osim.WrapCylinder()
    cyl.setName("elbow_cylinder")
    cyl.set_radius(ELBOW_CYLINDER[0])
    cyl.set_length(ELBOW_CYLINDER[1])
    cyl.set_translation(v3(*ELBOW))
    cyl.set_xyz_body_rotation(tilt)
    cyl.set_quadrant("-x")  # behind the elbow
    humerus.addWrapObject(cyl)

    muscles = {name: muscle(model, name, via) for name in MUSCLES}
    triceps = muscles["triceps_long"].updGeometryPath()
    triceps.addPathWrap(cyl)
    wrap = triceps.updWrapSet().get(0)
    wrap.setName("triceps_over_elbow")
    wrap.set_range(0, 3)  # from the distal humerus to the olecranon
    wrap.set_range(1, 4)
    for name, (lo, hi) in LIMITS.items():
        k, c, dq = LIMIT_STIFFNESS, LIMIT_DAMPING, LIMIT_TRANSITION
        limit = osim.CoordinateLimitForce(name, hi, k, lo, k, c, dq)
        limit.setName(f"{name}_limit")
        model.addForce(limit)
    return model


def capitulum_point(model: osim.Model) -> osim.Vec3:
    """Where the biceps's straight path from its last humerus point to the radial tuberosity passes
    nearest the elbow's axis when the elbow flexes BICEPS_LIFT_OFF, in the humerus's frame."""
    state = model.initSystem()
    model.getCoordinateSet().get("elbow_flex").setValue(state, BICEPS_LIFT_OFF)
    humerus, forearm = (model.getBodySet().get(b) for b in ("humerus", "forearm"))
    axis = (
        model.getJointSet()
        .get("elbow")
        .getParentFrame()
        .expressVectorInAnotherFrame(state, v3(0, 0, 1), humerus)
    )
    points = {p: loc for p, _, loc in PATHS["biceps_long"]}
    b = forearm.findStationLocationInAnotherFrame(state, v3(*points["insertion"]), humerus)
    n, a, b = (tuple(v.get(i) for i in range(3)) for v in (axis, v3(*points["shaft"]), b))

    def dot(u, v):
        return sum(x * y for x, y in zip(u, v))

    def across(v):  # v's part perpendicular to the axis
        return tuple(x - dot(v, n) * y for x, y in zip(v, n))

    ab = tuple(y - x for x, y in zip(a, b))
    ac, d = across(tuple(x - c for x, c in zip(a, ELBOW))), across(ab)
    t = -dot(ac, d) / dot(d, d)
    return v3(*(x + t * y for x, y in zip(a, ab)))


def build() -> osim.Model:
    return _build(capitulum_point(_build(None)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--out", type=Path, default=OUT, help="the model file to write (default: body/models/upper_limb.osim)"
    )
    args = ap.parse_args()
    save(build(), args.out)
    print(args.out)


if __name__ == "__main__":
    main()

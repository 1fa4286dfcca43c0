"""OpenSim's wrapping of one path segment (body/src/osim_wrap.h) against OpenSim 4.6 itself.

Each case is a model of a ground and one body on a FreeJoint carrying one wrap object (turned and
shifted) and one muscle of two points, one on the ground and one on the body, over one PathWrap.
Each pose turns the body at random and shifts it so that the ground point lands where the case
wants it in the wrap object's frame (near, behind, inside, beyond the ends...); the two points are
then read back from OpenSim in that frame, as WrapObject::wrapPathSegment does, and OpenSim's path
length and its wrap points must match the C functions' |P1 - r1| + arc + |r2 - P2| (or |P1 - P2|)
to 1e-9 m, NaN where OpenSim's is NaN (the ellipsoid's arc, now and then, with a quadrant)."""

from __future__ import annotations

import ctypes
import hashlib
from pathlib import Path

import numpy as np
import pytest

osim = pytest.importorskip("opensim")
osim.Logger.removeFileSink()  # no opensim.log in the working directory

from common.cbuild import build_library  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
HEADER = ROOT / "body" / "src" / "osim_wrap.h"
SHIM = Path(__file__).resolve().parent / "osim_wrap_shim.c"

NO_WRAP, INSIDE_RADIUS, WRAPPED, MANDATORY_WRAP = 0, 1, 2, 3
TOL = 1e-9  # metres
QUADRANTS = {
    "all": (0, 0),
    "+x": (0, 1),
    "-x": (0, -1),
    "+y": (1, 1),
    "-y": (1, -1),
    "+z": (2, 1),
    "-z": (2, -1),
}
ROTATION, TRANSLATION = (0.4, -0.7, 1.1), (0.03, -0.2, 0.05)  # the wrap object on the body
RADIUS, LENGTH = 0.05, 0.2
DIMS = (0.04, 0.06, 0.08)  # the ellipsoid's semi-axes
METHODS = {"hybrid": 0, "midpoint": 1, "axial": 2}

D3 = ctypes.c_double * 3


@pytest.fixture(scope="module")
def lib():
    """The shim, rebuilt whenever the header changes (build_library hashes only the shim)."""
    tag = hashlib.sha256(HEADER.read_bytes()).hexdigest()[:12]
    so = ctypes.CDLL(str(build_library(SHIM, name=f"osim_wrap_shim_{tag}")))
    d, i, p = ctypes.c_double, ctypes.c_int, ctypes.POINTER(ctypes.c_double)
    so.shim_wrap_cylinder.argtypes = [p, p, d, d, i, i, i, p, p, p]
    so.shim_wrap_sphere.argtypes = [p, p, d, i, i, p, p, p]
    so.shim_wrap_ellipsoid.argtypes = [p, p, p, i, i, i, p, p, p, p]
    so.shim_wrap_cylinder.restype = so.shim_wrap_sphere.restype = so.shim_wrap_ellipsoid.restype = i
    return so


def c_wrap(lib, kind, p1, p2, quadrant, single=True, length=LENGTH, method="hybrid", c1=None):
    """(code, r1, r2, arc) of the C function for the segment p1 -> p2 in the wrap frame; c1: the
    ellipsoid's previous c1, updated in place (default NaN)."""
    axis, sign = QUADRANTS[quadrant]
    r1, r2, arc = D3(), D3(), ctypes.c_double()
    a, b = D3(*p1), D3(*p2)
    if kind == "cylinder":
        code = lib.shim_wrap_cylinder(
            a, b, RADIUS, length, axis, sign, int(single), r1, r2, ctypes.byref(arc)
        )
    elif kind == "sphere":
        code = lib.shim_wrap_sphere(a, b, RADIUS, axis, sign, r1, r2, ctypes.byref(arc))
    else:
        c = D3(*(np.full(3, np.nan) if c1 is None else c1))
        code = lib.shim_wrap_ellipsoid(
            a, b, D3(*DIMS), axis, sign, METHODS[method], c, r1, r2, ctypes.byref(arc)
        )
        if c1 is not None:
            c1[:] = c
    return code, np.array(r1), np.array(r2), arc.value


def wrap_case_model(kind: str, quadrant: str, p2_wrap, single: bool = True, method: str = "hybrid"):
    """Ground, body `arm` on a FreeJoint, the wrap object `wrap` on it, a muscle from the ground's
    origin to the body point that sits at p2_wrap in the wrap frame, over it by `method`; unless
    single, a second PathWrap over an inactive sphere (so the path has two and OpenSim adjusts
    the spiral)."""
    m = osim.Model()
    m.setName(f"wrap_{kind}")
    arm = osim.Body("arm", 1.0, osim.Vec3(0.0, -0.1, 0.0), osim.Inertia(0.01, 0.02, 0.03))
    m.addBody(arm)
    m.addJoint(osim.FreeJoint("free", m.getGround(), arm))
    w = {"cylinder": osim.WrapCylinder, "sphere": osim.WrapSphere, "ellipsoid": osim.WrapEllipsoid}[kind]()
    w.setName("wrap")
    w.set_quadrant(quadrant)
    if kind == "ellipsoid":
        w.set_dimensions(osim.Vec3(*DIMS))
    else:
        w.set_radius(RADIUS)
    if kind == "cylinder":
        w.set_length(LENGTH)
    w.set_xyz_body_rotation(osim.Vec3(*ROTATION))
    w.set_translation(osim.Vec3(*TRANSLATION))
    arm.addWrapObject(w)
    if not single:
        idle = osim.WrapSphere()
        idle.setName("idle")
        idle.set_radius(0.01)
        idle.set_translation(osim.Vec3(1.0, 1.0, 1.0))
        idle.set_active(False)
        arm.addWrapObject(idle)
    R = rotation_matrix(ROTATION)
    at = R @ np.asarray(p2_wrap) + np.asarray(TRANSLATION)  # wrap frame -> body frame
    mus = osim.DeGrooteFregly2016Muscle()
    mus.setName("muscle")
    gp = mus.updGeometryPath()
    gp.appendNewPathPoint("origin", m.getGround(), osim.Vec3(0.0, 0.0, 0.0))
    gp.appendNewPathPoint("insertion", arm, osim.Vec3(*at))
    for k, obj in enumerate([w] if single else [w, arm.getWrapObject("idle")]):
        gp.addPathWrap(obj)
        gp.updWrapSet().get(k).setName(f"over_{obj.getName()}")
    gp.updWrapSet().get(0).set_method(method)
    m.addForce(mus)
    state = m.initSystem()
    return m, state


def rotation_matrix(xyz) -> np.ndarray:
    """Body-fixed X-Y-Z rotation (a wrap object's xyz_body_rotation)."""
    (ca, cb, cc), (sa, sb, sc) = np.cos(xyz), np.sin(xyz)
    rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    rz = np.array([[cc, -sc, 0], [sc, cc, 0], [0, 0, 1]])
    return rx @ ry @ rz


def mat(r) -> np.ndarray:
    return np.array([[r.get(i, j) for j in range(3)] for i in range(3)])


def vec(v) -> np.ndarray:
    return np.array([v.get(0), v.get(1), v.get(2)])


class Probe:
    """One case model: pose it so the ground point is at a given place in the wrap frame; read
    the two points there, OpenSim's length, path size and wrap points (in the wrap frame)."""

    def __init__(self, kind, quadrant, p2_wrap, single=True, method="hybrid"):
        self.model, self.state = wrap_case_model(kind, quadrant, p2_wrap, single, method)
        self.kind, self.quadrant, self.single, self.method = kind, quadrant, single, method
        self.c1 = np.full(3, np.nan)  # the ellipsoid's previous c1, as OpenSim's PathWrap keeps it
        self.arm = self.model.getBodySet().get("arm")
        self.wrap = self.arm.getWrapObject("wrap")
        self.X = self.wrap.getTransform()
        self.path = osim.Muscle.safeDownCast(self.model.getForceSet().get("muscle")).getGeometryPath()
        self.coords = self.model.getCoordinateSet()

    def set_pose(self, angles, t):
        for k, v in enumerate([*angles, *t]):
            self.coords.get(k).setValue(self.state, float(v), False)
        self.model.realizePosition(self.state)

    def pose_for(self, p1_wrap, angles):
        """Turn the body by `angles` and shift it so the ground point is at p1_wrap (wrap frame)."""
        self.set_pose(angles, (0.0, 0.0, 0.0))
        p1 = self.points()[0]
        R_gw = mat(self.arm.getTransformInGround(self.state).R()) @ mat(self.X.R())
        self.set_pose(angles, R_gw @ (p1 - np.asarray(p1_wrap)))

    def in_wrap_frame(self, point) -> np.ndarray:
        s = self.state
        at = point.getParentFrame().findStationLocationInAnotherFrame(
            s, point.getLocation(s), self.wrap.getFrame()
        )
        return vec(self.X.shiftBaseStationToFrame(at))

    def points(self):
        pps = self.path.getPathPointSet()
        return self.in_wrap_frame(pps.get(0)), self.in_wrap_frame(pps.get(1))

    def opensim(self):
        """(length, number of points of the current path, wrap points r1, r2 or None)"""
        s = self.state
        length, cur = self.path.getLength(s), self.path.getCurrentPath(s)
        if cur.getSize() != 4:
            return length, cur.getSize(), None, None
        r = [vec(self.X.shiftBaseStationToFrame(cur.get(k).getLocation(s))) for k in (1, 2)]
        return length, cur.getSize(), r[0], r[1]


def random_unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def at_scale(kind, rng, k):
    """A point k times as far out as the surface in a random direction (the cylinder's at a random
    height up to a length from its middle)."""
    if kind == "cylinder":
        phi = rng.uniform(0, 2 * np.pi)
        return np.array([k * RADIUS * np.cos(phi), k * RADIUS * np.sin(phi), rng.uniform(-LENGTH, LENGTH)])
    return random_unit(rng) * k * (RADIUS if kind == "sphere" else np.asarray(DIMS))


def p2_placements(kind, quadrant, rng, n=3):
    """Body points in the wrap frame, outside the object; the last one beyond the cylinder's end,
    or close to the sphere or ellipsoid on the side away from its quadrant."""
    out = []
    for k in range(n):
        p = at_scale(kind, rng, rng.uniform(1.3, 4.0))
        if kind == "cylinder":
            p[2] = rng.uniform(0.55, 0.9) * LENGTH if k == n - 1 else rng.uniform(-0.4, 0.4) * LENGTH
        elif k == n - 1:
            p, (axis, sign) = at_scale(kind, rng, rng.uniform(1.1, 1.25)), QUADRANTS[quadrant]
            p[axis] = -sign * abs(p[axis]) if sign else p[axis]
        out.append(p)
    return out


def p1_targets(kind, p2, rng, n):
    """Ground point places in the wrap frame: a third around the object at random (misses,
    insides, quadrant cases), a third on lines from p2 through a point inside the object (wraps,
    long wraps; for the cylinder a point up to a length beyond its ends), a third close to its
    surface (far side wraps)."""
    box = {"cylinder": (4 * RADIUS, 4 * RADIUS, LENGTH), "sphere": (4 * RADIUS,) * 3}.get(
        kind, 4 * np.asarray(DIMS)
    )
    out = []
    for k in range(n):
        if k % 3 == 0:
            out.append(rng.uniform(-1, 1, 3) * box)
        elif k % 3 == 1:
            c = at_scale(kind, rng, rng.uniform(0, 0.9))
            out.append(c + rng.uniform(0.2, 3.0) * (c - p2))
        else:
            out.append(at_scale(kind, rng, rng.uniform(1.02, 1.4)))
    return out


def check_pose(lib, probe, tally):
    """OpenSim's length, path and wrap points against the C function at the current pose."""
    kind, quadrant, single = probe.kind, probe.quadrant, probe.single
    p1, p2 = probe.points()
    code, r1, r2, arc = c_wrap(lib, kind, p1, p2, quadrant, single, method=probe.method, c1=probe.c1)
    length, size, o1, o2 = probe.opensim()
    wraps = code in (WRAPPED, MANDATORY_WRAP) and np.isfinite(r1).all()
    assert (size == 4) == wraps, (p1, p2, code, size)
    want = np.linalg.norm(p1 - r1) + arc + np.linalg.norm(r2 - p2) if wraps else np.linalg.norm(p1 - p2)
    if np.isnan(want) and np.isnan(length):  # the ellipsoid's NaN arcs, OpenSim's too
        tally["nan"] = tally.get("nan", 0) + 1
    else:
        assert abs(length - want) <= TOL, (p1, p2, code, length, want)
    if wraps:
        assert np.abs(o1 - r1).max() <= TOL and np.abs(o2 - r2).max() <= TOL, (p1, p2, o1, r1, o2, r2)
    tally[code] = tally.get(code, 0) + 1
    if (
        code == NO_WRAP
        and kind == "cylinder"
        and c_wrap(lib, kind, p1, p2, quadrant, single, 1e3)[0] >= WRAPPED
    ):
        tally["beyond_ends"] = tally.get("beyond_ends", 0) + 1
    if wraps and kind == "cylinder" and arc**2 - (r2[2] - r1[2]) ** 2 > (np.pi * RADIUS) ** 2:
        tally["long"] = tally.get("long", 0) + 1
    if wraps and not single and abs(arc - c_wrap(lib, kind, p1, p2, quadrant, True)[3]) > 1e-6:
        tally["adjusted"] = tally.get("adjusted", 0) + 1
    if wraps and kind == "sphere" and arc < 0:
        tally["far_side"] = tally.get("far_side", 0) + 1
    if wraps and kind == "ellipsoid" and quadrant != "all":
        free = c_wrap(lib, kind, p1, p2, "all", method=probe.method)
        if abs(free[3] - arc) > 1e-6:
            tally["quadrant_mattered"] = tally.get("quadrant_mattered", 0) + 1


def run_case(lib, kind, quadrant, single, seed, poses=120, method="hybrid"):
    rng = np.random.default_rng(seed)
    tally: dict = {}
    for p2 in p2_placements(kind, quadrant, rng):
        probe = Probe(kind, quadrant, p2, single, method)
        for target in p1_targets(kind, p2, rng, poses):
            probe.pose_for(target, rng.uniform(-np.pi, np.pi, 3))
            check_pose(lib, probe, tally)
    return tally


@pytest.mark.parametrize("quadrant", list(QUADRANTS))
@pytest.mark.parametrize("single", [True, False], ids=["single", "two_wraps"])
def test_cylinder_matches_opensim(lib, quadrant, single):
    tally = run_case(lib, "cylinder", quadrant, single, seed=11 + list(QUADRANTS).index(quadrant))
    for what in (NO_WRAP, INSIDE_RADIUS, "beyond_ends"):
        assert tally.get(what, 0) > 0, (what, tally)
    assert tally.get(WRAPPED, 0) + tally.get(MANDATORY_WRAP, 0) > 20, tally
    if quadrant != "all":
        assert tally.get("long", 0) > 0, tally
    if not single:
        assert tally.get("adjusted", 0) > 0, tally


@pytest.mark.parametrize("quadrant", ["all", "+x", "-y", "+z"])
def test_sphere_matches_opensim(lib, quadrant):
    tally = run_case(lib, "sphere", quadrant, True, seed=31 + list(QUADRANTS).index(quadrant))
    for what in (NO_WRAP, INSIDE_RADIUS):
        assert tally.get(what, 0) > 0, (what, tally)
    assert tally.get(WRAPPED, 0) + tally.get(MANDATORY_WRAP, 0) > 20, tally
    if quadrant != "all":
        assert tally.get("far_side", 0) > 0, tally


def test_sphere_through_centre_stays_straight(lib):
    """A segment whose line runs through the centre: OpenSim's sphere falls back on the previous
    wrap's points, NaN by then (their normals zero, so the arc is radius pi / 2), and GeometryPath
    keeps the straight segment."""
    rng = np.random.default_rng(5)
    p2 = random_unit(rng) * 3 * RADIUS
    probe = Probe("sphere", "all", p2)
    for k in range(5):
        probe.pose_for(-(1.5 + 0.3 * k) * p2, rng.uniform(-np.pi, np.pi, 3))
        p1, p2r = probe.points()
        code, r1, r2, arc = c_wrap(lib, "sphere", p1, p2r, "all")
        assert code == WRAPPED and np.isnan(r1).all() and np.isnan(r2).all() and arc == RADIUS * np.pi / 2
        length, size, _, _ = probe.opensim()
        assert size == 2 and abs(length - np.linalg.norm(p1 - p2r)) <= TOL


@pytest.mark.parametrize("quadrant", ["all", "+x", "-y", "+z"])
@pytest.mark.parametrize("method", list(METHODS))
def test_ellipsoid_matches_opensim(lib, quadrant, method):
    seed = 51 + 7 * list(QUADRANTS).index(quadrant) + list(METHODS).index(method)
    tally = run_case(lib, "ellipsoid", quadrant, True, seed, method=method)
    for what in (NO_WRAP, INSIDE_RADIUS):
        assert tally.get(what, 0) > 0, (what, tally)
    assert tally.get(MANDATORY_WRAP, 0) > 20, tally
    if quadrant != "all":
        assert tally.get("quadrant_mattered", 0) > 0, tally


@pytest.mark.parametrize("kind", ["cylinder", "sphere", "ellipsoid"])
def test_no_memory_of_the_previous_wrap(lib, kind):
    """OpenSim keeps each PathWrap's previous result, but its lengths at a pose are the same
    whichever pose came before (here: the same poses in reverse order), and so are ours with the
    ellipsoid's previous c1 or without it."""
    rng = np.random.default_rng(71)
    p2 = p2_placements(kind, "+x", rng)[0]
    poses = [(t, rng.uniform(-np.pi, np.pi, 3)) for t in p1_targets(kind, p2, rng, 60)]
    runs = []
    for order in (poses, poses[::-1]):
        probe = Probe(kind, "+x", p2, method="midpoint")
        out = {}
        for t, angles in order:
            probe.pose_for(t, angles)
            p1, p2r = probe.points()
            fresh = c_wrap(lib, kind, p1, p2r, "+x", method="midpoint")
            carried = c_wrap(lib, kind, p1, p2r, "+x", method="midpoint", c1=probe.c1)
            assert fresh[0] == carried[0] and np.array_equal(fresh[3], carried[3], equal_nan=True)
            out[id(angles)] = probe.opensim()[0]
        runs.append([out[id(angles)] for _, angles in poses])
    assert np.array_equal(runs[0], runs[1], equal_nan=True)

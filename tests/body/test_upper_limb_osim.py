"""The shipped OpenSim upper-limb model, body/models/upper_limb.osim: it is what its script writes,
body.osim reads it as OpenSim does with nothing dropped but display geometry, and OpenSim's own
geometry of it (tests.body.osim_oracle) is sound: finite positive lengths, moment arms that are
-dL/dq, a biceps via point that leaves the path smoothly, a triceps that wraps behind the flexed
elbow, fibres within the Hill curves' domain."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import pytest

osim = pytest.importorskip("opensim")

from body.osim import read_osim  # noqa: E402
from body.osim import types as t  # noqa: E402
from tests.body import osim_oracle as oo  # noqa: E402
from tests.body.test_osim_reader import same_as_opensim  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "body" / "models" / "upper_limb.osim"
SCRIPT = ROOT / "bench" / "make_upper_limb_osim.py"
MUSCLES = [
    "anterior_deltoid",
    "posterior_deltoid",
    "pectoralis_clavicular",
    "biceps_long",
    "brachialis",
    "triceps_long",
]
COORDINATES = ["elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flex"]
H = 1e-5  # rad, the finite difference's step


@pytest.fixture(scope="module")
def oracle():
    return oo.Oracle(MODEL)


@pytest.fixture(scope="module")
def poses(oracle):
    return oracle.random_poses(50, seed=2026)


def test_the_shipped_file_is_what_the_script_writes(tmp_path):
    out = tmp_path / "upper_limb.osim"
    r = subprocess.run(
        [sys.executable, str(SCRIPT), "--out", str(out)], capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr
    shipped, written = read_osim(MODEL), read_osim(out)
    assert dataclasses.replace(written, file=shipped.file) == shipped


def test_read_as_opensim_does_with_nothing_dropped_but_display_geometry():
    m = same_as_opensim(MODEL)
    assert m.dropped and all(d.why.startswith("display geometry") for d in m.dropped), m.warnings
    assert [b.name for b in m.bodies] == ["thorax", "humerus", "forearm", "hand"]
    assert [(j.type, j.name) for j in m.joints] == [
        ("WeldJoint", "thorax_weld"),
        ("CustomJoint", "shoulder"),
        ("PinJoint", "elbow"),
        ("WeldJoint", "wrist"),
    ]
    assert all(
        isinstance(m.frames[f], t.PhysicalOffsetFrame)
        for j in m.joints
        for f in (j.parent_frame, j.child_frame)
    )
    rotations = m.joint("shoulder").spatial_transform[:3]
    assert [a.coordinates for a in rotations] == [("elv_angle",), ("shoulder_elv",), ("shoulder_rot",)]
    assert all(a.function == t.LinearFunction((1.0, 0.0)) for a in rotations)
    assert all(
        a.coordinates == () and a.function == t.Constant(0.0)
        for a in m.joint("shoulder").spatial_transform[3:]
    )
    coords = {c.name: c for c in m.coordinates}
    assert list(coords) == COORDINATES and all(c.motion_type == "rotational" for c in coords.values())
    ready = {n: c.default_value for n, c in coords.items()}  # raised 30 degrees forward, elbow at 90
    want = (math.pi / 2, math.radians(30), math.radians(-60), math.pi / 2)
    assert ready == pytest.approx(dict(zip(COORDINATES, want)))
    assert coords["elbow_flex"].range == pytest.approx((0.0, math.radians(150)))
    assert [mu.name for mu in m.muscles] == MUSCLES
    assert {mu.type for mu in m.muscles} == {"DeGrooteFregly2016Muscle"}
    biceps = [p for p in m.muscle("biceps_long").path.points if isinstance(p, t.ConditionalPathPoint)]
    assert [p.coordinate for p in biceps] == ["/jointset/elbow/elbow_flex"]
    (cylinder,) = m.wrap_objects
    assert isinstance(cylinder, t.WrapCylinder) and cylinder.quadrant == "-x"
    assert cylinder in m.body("humerus").wrap_objects
    assert m.muscle("triceps_long").path.wraps == (
        t.PathWrap("triceps_over_elbow", cylinder.name, "hybrid", (3, 4)),
    )


def test_lengths_finite_and_positive(oracle, poses):
    result = oracle.evaluate(poses)
    assert len(result["poses"]) == 50 and oo.finite(result)
    for p in result["poses"]:
        assert list(p["lengths"]) == MUSCLES and all(0.05 < v < 0.5 for v in p["lengths"].values())
        assert all(list(p["moment_arms"][mu]) == COORDINATES for mu in MUSCLES)
        assert all(abs(v) < 0.08 for mu in MUSCLES for v in p["moment_arms"][mu].values())


def test_moment_arms_are_minus_the_length_derivative(oracle, poses):
    """computeMomentArm against a central difference of OpenSim's own lengths, each coordinate (they
    differ by up to 3e-5 m where the triceps spirals over its cylinder)."""
    result = oracle.evaluate(poses)
    shifted = [{**p, c: p[c] + s * H} for p in poses for c in COORDINATES for s in (1, -1)]
    lengths = iter(q["lengths"] for q in oracle.evaluate(shifted, moment_arms=False)["poses"])
    worst = 0.0
    for p in result["poses"]:
        for c in COORDINATES:
            up, down = next(lengths), next(lengths)
            for mu in MUSCLES:
                fd = -(up[mu] - down[mu]) / (2 * H)
                worst = max(worst, abs(fd - p["moment_arms"][mu][c]))
    assert worst < 1e-4


def test_single_joint_muscles_have_no_moment_arm_at_the_other_joint(oracle, poses):
    for p in oracle.evaluate(poses)["poses"]:
        assert all(abs(p["moment_arms"][mu]["elbow_flex"]) < 1e-12 for mu in MUSCLES[:3])
        assert all(abs(p["moment_arms"]["brachialis"][c]) < 1e-12 for c in COORDINATES[:3])
        assert (
            p["moment_arms"]["brachialis"]["elbow_flex"] > 0
            and p["moment_arms"]["triceps_long"]["elbow_flex"] < 0
        )


def test_the_biceps_via_point_leaves_its_path_smoothly(oracle):
    """Its ConditionalPathPoint lies on the straight path where it leaves: length and moment arm go on."""
    (via,) = [
        p for p in read_osim(MODEL).muscle("biceps_long").path.points if isinstance(p, t.ConditionalPathPoint)
    ]
    edge = via.range[1]
    a, b = (oracle.evaluate([{"elbow_flex": edge + s}])["poses"][0] for s in (-1e-7, 1e-7))
    assert a["lengths"]["biceps_long"] == pytest.approx(b["lengths"]["biceps_long"], abs=1e-8)
    ma = [q["moment_arms"]["biceps_long"]["elbow_flex"] for q in (a, b)]
    assert ma[0] == pytest.approx(ma[1], abs=1e-5)


def test_the_triceps_wraps_behind_the_flexed_elbow(oracle, tmp_path):
    """The same model with the cylinder switched off gives the straight-line path: the two part
    where the elbow flexes, and there the triceps's moment arm is the cylinder's radius, behind."""
    m = osim.Model(str(MODEL))
    m.getBodySet().get("humerus").upd_WrapObjectSet().get("elbow_cylinder").set_active(False)
    m.finalizeConnections()
    straight_file = tmp_path / "straight.osim"
    m.printToXML(str(straight_file))
    lo, hi = read_osim(MODEL).joint("elbow").coordinates[0].range
    sweep = [{"elbow_flex": lo + (hi - lo) * k / 60} for k in range(61)]
    wrapped = oracle.evaluate(sweep)["poses"]
    straight = oo.Oracle(straight_file).evaluate(sweep, moment_arms=False)["poses"]
    extra = [w["lengths"]["triceps_long"] - s["lengths"]["triceps_long"] for w, s in zip(wrapped, straight)]
    assert min(extra) > -1e-12  # wrapping only lengthens
    wraps = [e > 1e-4 for e in extra]
    assert not wraps[0] and wraps[-1] and 5 < sum(wraps) < 55
    assert wraps == sorted(wraps)  # from some flexion on, to the end of the range
    (cylinder,) = read_osim(MODEL).wrap_objects
    for w, on in zip(wrapped, wraps):
        if on:
            assert w["moment_arms"]["triceps_long"]["elbow_flex"] == pytest.approx(-cylinder.radius, abs=5e-4)


def test_fibres_stay_within_the_hill_curves_domain(oracle, poses):
    """With a rigid tendon, every fibre stays within 0.3-1.7 optimal lengths at the random poses
    (DeGrooteFregly2016Muscle's curves hold from 0.2 to 1.8)."""
    muscles = {mu.name: mu for mu in read_osim(MODEL).muscles}
    for p in oracle.evaluate(poses, moment_arms=False)["poses"]:
        for name, length in p["lengths"].items():
            mu = muscles[name]
            height = mu.optimal_fiber_length * math.sin(mu.pennation_angle_at_optimal)
            fibre = math.hypot(length - mu.tendon_slack_length, height) / mu.optimal_fiber_length
            assert 0.3 < fibre < 1.7 and length > mu.tendon_slack_length, (name, fibre)


def test_the_oracle_sets_coupled_coordinates_and_refuses_others(tmp_path):
    from tests.body import osim_models as om

    path = om.save(om.custom_joint_model(), tmp_path / "custom.osim")
    o = oo.Oracle(path)
    assert o.free == ["knee_angle"]
    assert o.set_pose({"knee_angle": -1.0}) == {"knee_angle": -1.0, "beta": pytest.approx(0.8 * -1.0 + 0.05)}
    with pytest.raises(ValueError, match="beta"):
        o.set_pose({"beta": 0.1})
    assert all(-2.0 <= p["knee_angle"] <= 0.2 for p in o.random_poses(20, seed=1))
    assert o.random_poses(5, seed=3) == oo.random_poses(path, 5, seed=3)


def test_the_platform_imports_it_as_opensim_computes_it(oracle):
    """Imported (body.load_model) and built in DART, every muscle's length and moment arm about every
    coordinate at 200 random poses is OpenSim's to 1e-12 m, with the triceps wrapped at some poses
    and not at others, and the biceps' conditional point in the path at some and not at others."""
    import numpy as np

    from body import load_model
    from body.dart_body import DartBody
    from body.geometry import path_geometry

    poses = oracle.random_poses(200, seed=7)
    want = oracle.evaluate(poses)["poses"]
    model = load_model(MODEL)
    got = path_geometry(model, poses)["poses"]
    for w, g in zip(want, got):
        for m in MUSCLES:
            assert abs(g["lengths"][m] - w["lengths"][m]) < 1e-12
            for c in COORDINATES:
                assert abs(g["moment_arms"][m][c] - w["moment_arms"][m][c]) < 1e-12, (m, c)
    body = DartBody(model)
    wrapped = absent = 0
    for pose in poses:
        body.set_positions(model.positions(pose))
        wrapped += bool(body.path_state().active.any())
        host = body.paths.kernel.hosts(body._now())
        absent += bool((host != np.arange(len(host))).any())
    assert 20 < wrapped < 180 and 20 < absent < 180, (wrapped, absent)

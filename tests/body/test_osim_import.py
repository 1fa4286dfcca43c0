"""OpenSim models translated into the platform's body model and built in DART, checked against OpenSim:
muscle path lengths and moment arms at random poses, mass matrices, and what cannot be imported yet."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

osim = pytest.importorskip("opensim")

from body import load_model  # noqa: E402
from body.geometry import path_geometry  # noqa: E402
from tests.body import osim_models as om  # noqa: E402
from tests.body.osim_oracle import Oracle, forward  # noqa: E402

KINDS = ("WeldJoint", "PinJoint", "SliderJoint", "UniversalJoint", "GimbalJoint", "PlanarJoint")
#: Joints whose rotations' speeds are angular velocity (moment arms: torques in the parent frame)
SPIN = ("BallJoint", "FreeJoint")
LENGTH_TOL = 1e-4  # m
ARM_TOL = 5e-4  # m, or 1 %


def _within(got: float, want: float, tol: float) -> bool:
    return abs(got - want) <= max(tol, 0.01 * abs(want))


def agrees_with_opensim(path, n: int, seed: int, tol: float = 1e-10):
    """Every muscle's length and moment arms at `n` seeded random poses are OpenSim's to `tol` (m);
    returns the oracle, the poses, the model and the platform's figures."""
    oracle = Oracle(path)
    poses = oracle.random_poses(n, seed=seed)
    want = oracle.evaluate(poses)["poses"]
    model = load_model(path)
    got = path_geometry(model, poses)["poses"]
    for w, g in zip(want, got):
        assert set(g["lengths"]) == set(w["lengths"])
        for m, L in w["lengths"].items():
            assert abs(g["lengths"][m] - L) < tol, (m, g["lengths"][m], L)
            for c, r in w["moment_arms"][m].items():
                assert abs(g["moment_arms"][m][c] - r) < tol, (m, c, g["moment_arms"][m][c], r)
    return oracle, poses, model, got


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("osim")
    out = {k: om.save(om.muscled_joint_model(k), d / f"{k}.osim") for k in KINDS}
    out |= {k: om.save(om.muscled_joint_model(k, unlock=True), d / f"{k}.osim") for k in SPIN}
    out["linear_custom"] = om.save(om.linear_custom_model(), d / "linear_custom.osim")
    return out


@pytest.mark.parametrize("kind", (*KINDS, *SPIN, "linear_custom"))
def test_lengths_and_moment_arms_agree_with_opensim(files, kind):
    """50 random poses within the coordinates' ranges: every muscle's length and its moment arm about
    every free coordinate as OpenSim's GeometryPath.getLength and computeMomentArm (but where
    OpenSim's moment arm is not -dL/dq: test_constant_rotation_moment_arm)."""
    oracle = Oracle(files[kind])
    poses = oracle.random_poses(50, seed=3)
    want = oracle.evaluate(poses)["poses"]
    got = path_geometry(load_model(files[kind]), poses)["poses"]
    skip = {"el_flex", "el_carry"} if kind == "linear_custom" else set()
    assert len(got) == 50
    for w, g in zip(want, got):
        assert set(g["lengths"]) == set(w["lengths"])
        for m, L in w["lengths"].items():
            assert abs(g["lengths"][m] - L) <= LENGTH_TOL, (m, g["lengths"][m], L)
            for c, r in w["moment_arms"][m].items():
                if c not in skip:
                    assert _within(g["moment_arms"][m][c], r, ARM_TOL), (m, c, g["moment_arms"][m][c], r)


def test_constant_rotation_moment_arm(files):
    """Behind a constant rotation in a CustomJoint, OpenSim's computeMomentArm takes the following
    axes unturned by it, so it is not -dL/dq of OpenSim's own lengths; the platform's moment arm is
    -dL/dq (by central differences of OpenSim's lengths, to 1e-6 m), and differs from
    computeMomentArm by more than the tolerance (if OpenSim changes this, the test says so)."""
    path = files["linear_custom"]
    oracle = Oracle(path)
    poses = oracle.random_poses(5, seed=4)
    got = path_geometry(load_model(path), poses)["poses"]
    want = oracle.evaluate(poses)["poses"]
    h, differs = 1e-6, 0.0
    for pose, g, w in zip(poses, got, want):
        up, down = dict(pose, el_flex=pose["el_flex"] + h), dict(pose, el_flex=pose["el_flex"] - h)
        Lu, Ld = (p["lengths"] for p in oracle.evaluate([up, down], moment_arms=False)["poses"])
        for m in ("flexor", "extensor", "short"):
            assert abs(g["moment_arms"][m]["el_flex"] + (Lu[m] - Ld[m]) / (2 * h)) < 1e-6
            differs = max(differs, abs(g["moment_arms"][m]["el_flex"] - w["moment_arms"][m]["el_flex"]))
    assert differs > ARM_TOL


def _opensim_mass_matrix(oracle: Oracle, pose: dict) -> np.ndarray:
    oracle.set_pose(pose)
    M = osim.Matrix()
    oracle.model.getMatterSubsystem().calcM(oracle.state, M)
    return np.array([[M.get(i, j) for j in range(M.ncol())] for i in range(M.nrow())])


@pytest.mark.parametrize("kind", ("PinJoint", "SliderJoint", "UniversalJoint", "GimbalJoint", "PlanarJoint"))
def test_mass_matrix_agrees_with_opensim(files, kind):
    """DART's mass matrix of the translated skeleton, in coordinates (dq = dtheta / scale), is
    OpenSim's (Simbody's calcM, its mobilities in the coordinate set's order; these joints' speeds
    are their coordinates' rates), to 1e-9 relative, at random poses."""
    from body.dart_body import DartBody

    oracle = Oracle(files[kind])
    model = load_model(files[kind])
    body = DartBody(model)
    names = [
        oracle.model.getCoordinateSet().get(i).getName() for i in range(oracle.model.getNumCoordinates())
    ]
    coords = {c.name: c for c in model.coordinates}
    keep = [i for i, n in enumerate(names) if n in coords]
    index = [model.dof_index(coords[names[i]]) for i in keep]
    scale = np.array([coords[names[i]].scale for i in keep])
    for pose in oracle.random_poses(5, seed=5):
        want = _opensim_mass_matrix(oracle, pose)[np.ix_(keep, keep)]
        body.set_positions(model.positions(pose))
        got = np.asarray(body.skel.getMassMatrix())[np.ix_(index, index)] * np.outer(scale, scale)
        assert np.allclose(got, want, rtol=1e-9, atol=1e-12 * np.abs(want).max())


def test_coordinates_follow_the_file(files):
    """Names, defaults, ranges and clamping as the file has them; a locked coordinate is held."""
    model = load_model(files["linear_custom"])
    c = {k.name: k for k in model.coordinates}
    assert list(c) == ["sh_slide", "sh_plane", "sh_elv", "sh_rot", "el_flex"]
    assert c["sh_rot"].scale == 0.5 and c["sh_elv"].clamped and c["sh_elv"].range == (-1.5, 0.3)
    assert model.locked == {"el_carry": 0.17}
    assert model.positions({"sh_elv": 2.0})[model.dof_index(c["sh_elv"])] == 0.3  # clamped, as OpenSim
    with pytest.raises(ValueError, match="el_carry is locked"):
        model.positions({"el_carry": 0.1})
    massless = [b.name for b in model.bones if b.mass == 0]
    assert massless == ["ground", "shoulder_sh_slide", "shoulder_sh_plane"]  # a slide, a universal joint
    kinds = [b.joint.type for b in model.bones]
    assert kinds == ["weld", "prismatic", "universal", "revolute", "revolute"]


def _cosim(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "cosim", *map(str, args)], capture_output=True, text=True, cwd=cwd
    )


def test_body_lengths_command(files, tmp_path):
    """`cosim body lengths MODEL --poses P --json OUT` writes what path_geometry computes; a pose
    naming a locked or unknown coordinate is a one-line error, exit 2."""
    poses = [{"sh_elv": -0.2, "el_flex": 1.4}, {}]
    (tmp_path / "poses.json").write_text(json.dumps(poses))
    r = _cosim(
        "body",
        "lengths",
        files["linear_custom"],
        "--poses",
        tmp_path / "poses.json",
        "--json",
        tmp_path / "o.json",
    )
    assert r.returncode == 0, r.stderr
    out = json.loads((tmp_path / "o.json").read_text())
    assert out == path_geometry(load_model(files["linear_custom"]), poses)
    assert set(out["poses"][0]["moment_arms"]["flexor"]) == {
        "sh_slide",
        "sh_plane",
        "sh_elv",
        "sh_rot",
        "el_flex",
    }
    for bad, what in (
        ([{"el_carry": 0.1}], "[0].el_carry: is locked"),
        ([{}, {"nope": 1}], "[1].nope: is not"),
    ):
        (tmp_path / "bad.json").write_text(json.dumps(bad))
        r = _cosim("body", "lengths", files["linear_custom"], "--poses", tmp_path / "bad.json")
        assert r.returncode == 2 and what in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    (tmp_path / "bad.json").write_text('[{"el_flex": "x"}]')
    r = _cosim("body", "lengths", files["linear_custom"], "--poses", tmp_path / "bad.json")
    assert r.returncode == 2 and "[0].el_flex: expected a finite number" in r.stderr


def test_a_yaml_model_has_coordinates_by_bone(tmp_path):
    """A platform model's coordinates are its joints' DOF, named by bone; moment arms are -dL/dq
    (central differences of its own lengths)."""
    path = Path(__file__).resolve().parents[2] / "body" / "models" / "planar_arm.yaml"
    model = load_model(path)
    names = [c.name for c in model.implied_coordinates()]
    pose = {names[0]: 0.3, names[1]: 0.5}
    h = 1e-6
    g = path_geometry(model, [pose, dict(pose, **{names[1]: 0.5 + h}), dict(pose, **{names[1]: 0.5 - h})])[
        "poses"
    ]
    for m, arms in g[0]["moment_arms"].items():
        assert abs(arms[names[1]] + (g[1]["lengths"][m] - g[2]["lengths"][m]) / (2 * h)) < 1e-7


def polynomial_point(m):
    """The model with its moving point's x a polynomial (which the platform does not take)."""
    mus = osim.Muscle.safeDownCast(m.getForceSet().get("flexor"))
    p = osim.MovingPathPoint.safeDownCast(mus.updGeometryPath().updPathPointSet().get("moving"))
    p.set_x_location(osim.PolynomialFunction(osim.Vector([0.001, 0.02])))
    return m


@pytest.mark.parametrize(
    "builder, element",
    (
        (
            lambda: polynomial_point(om.path_points_model()),
            "MovingPathPoint[moving]/x_location: supported functions",
        ),
        (
            lambda: om.joint_model("BallJoint"),
            "Coordinate[elbow_q1]/locked: a locked rotation of a BallJoint",
        ),
    ),
)
def test_what_cannot_be_imported_is_one_line_exit_2(tmp_path, builder, element):
    path = om.save(builder(), tmp_path / "m.osim")
    r = _cosim("body", "lengths", path)
    assert r.returncode == 2 and element in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr


def test_wraps_and_conditional_points_agree_with_opensim(tmp_path):
    """A muscle per case (tests/body/osim_models.py wrapped_arm_model): a cylinder with a quadrant
    over a whole path of two segments, a sphere, a conditional point inside a wrap's range, a sphere
    either of two segments wraps by pose, an ellipsoid by each method (one with a quadrant), two
    PathWraps on two segments: at 300 random poses every length and moment arm is OpenSim's to
    1e-10 m, and every case is seen both wrapping and not."""
    import numpy as np

    from body.dart_body import DartBody

    path = om.save(om.wrapped_arm_model(), tmp_path / "wrapped.osim")
    oracle, poses, model, got = agrees_with_opensim(path, 300, 11)
    body = DartBody(model)
    active, absent = np.zeros(body.paths.n_wraps), 0
    for pose in poses:
        body.set_positions(model.positions(pose))
        active += body.path_state().active
        host = body.paths.kernel.hosts(body._now())
        absent += bool((host != np.arange(len(host))).any())
    group = body.paths.imported["w_group"]
    per_wrap = [active[group == g].sum() for g in sorted(set(group))]
    assert all(0 < a < len(poses) for a in per_wrap), per_wrap  # each PathWrap wraps at some poses only
    pronator = active[np.array(body.paths.w_muscle) == body.muscle_names.index("pronator")]
    assert (pronator > 20).all(), pronator  # each of its two segments, by pose
    assert 20 < absent < 280


def test_coordinate_limit_forces_are_opensims(tmp_path):
    """CoordinateLimitForce on a rotational coordinate (degrees in the file) and on a translational
    one: the platform's generalized force at 200 random positions and speeds, through and beyond
    both limits' transitions, is OpenSim's calcLimitForce to 1e-9 relative; the path kernel's (a
    body's step) is the Python reference's to the bit."""
    import numpy as np

    from body.limits import CoordinateLimits
    from body.paths import MusclePaths

    m = om.muscled_joint_model("SliderJoint")
    for coord, lo, hi, k_lo, k_hi, c, trans in (
        ("shoulder_coord_0", -30.0, 40.0, 5.0, 8.0, 0.02, 4.0),
        ("elbow_q0", -0.05, 0.1, 2000.0, 3000.0, 30.0, 0.01),
    ):
        f = osim.CoordinateLimitForce(coord, hi, k_hi, lo, k_lo, c, trans)
        f.setName(f"{coord}_limit")
        m.addForce(f)
    path = om.save(m, tmp_path / "limits.osim")
    model = load_model(path)
    limits = CoordinateLimits(model)
    kernel = MusclePaths(model, compiled=True).kernel
    oracle = osim.Model(str(path))
    state = oracle.initSystem()
    forces = [
        osim.CoordinateLimitForce.safeDownCast(oracle.getForceSet().get(f"{n}_limit"))
        for n in ("shoulder_coord_0", "elbow_q0")
    ]
    coords = [oracle.getCoordinateSet().get(n) for n in ("shoulder_coord_0", "elbow_q0")]
    rng = np.random.default_rng(5)
    spans = [(np.radians(-40.0), np.radians(50.0)), (-0.07, 0.12)]
    for _ in range(200):
        q = [rng.uniform(*s) for s in spans]
        qd = rng.normal(size=2)
        for c, v, w in zip(coords, q, qd):
            c.setValue(state, v, False)
            c.setSpeedValue(state, w)
        oracle.realizeVelocity(state)
        pose = {"shoulder_coord_0": q[0], "elbow_q0": q[1]}
        positions = np.array(model.positions(pose))
        velocities = np.zeros_like(positions)
        for name, w in zip(pose, qd):
            c = next(k for k in model.coordinates if k.name == name)
            velocities[model.dof_index(c)] = w * c.scale
        tau = limits.forces(positions, velocities)
        assert np.array_equal(kernel.add_limit_forces(np.zeros(len(tau)), positions, velocities), tau)
        for f, name in zip(forces, pose):
            c = next(k for k in model.coordinates if k.name == name)
            want = f.calcLimitForce(state)
            assert abs(tau[model.dof_index(c)] * c.scale - want) <= 1e-9 * max(1.0, abs(want)), (name, want)


def test_coupled_coordinates_agree_with_opensim(tmp_path):
    """A finger's angle held on a line of the elbow's (a CoordinateCouplerConstraint, scaled): lengths
    and moment arms about the free coordinates (the coupling counted) at 100 poses are OpenSim's to
    1e-10 m; a pose may not set the coupled coordinate."""
    path = om.save(om.coupled_model(), tmp_path / "coupled.osim")
    oracle = Oracle(path)
    poses = oracle.random_poses(100, seed=17)
    want = oracle.evaluate(poses)["poses"]
    model = load_model(path)
    got = path_geometry(model, poses)["poses"]
    for w, g in zip(want, got):
        assert set(g["moment_arms"]["digit_flexor"]) == {"q", "r"}
        assert abs(g["lengths"]["digit_flexor"] - w["lengths"]["digit_flexor"]) < 1e-10
        for c, r in w["moment_arms"]["digit_flexor"].items():
            assert abs(g["moment_arms"]["digit_flexor"][c] - r) < 1e-10, c
    with pytest.raises(ValueError, match="f is coupled to r"):
        model.positions({"f": 0.2})


def test_coupled_pendulum_moves_as_opensims(tmp_path):
    """Under gravity alone, the arm with its coupled finger swings as OpenSim's forward simulation
    (accuracy 1e-9) to 0.25 degrees over 1 s at a 3 ms step and 0.08 at 1 ms, the finger held on
    its line to 1e-12 at every step."""
    m = om.coupled_model()
    m.updForceSet().remove(0)  # no muscle: gravity and the coupler
    path = om.save(m, tmp_path / "pendulum.osim")
    pose = {"q": 0.3, "r": 0.5}
    times, want = forward(path, dict(pose, f=0.8 * (0.6 * 0.5 + 0.1)), {}, 0.0, 1.0)
    model = load_model(path)
    for h, tol in ((0.003, 0.25), (0.001, 0.08)):
        swings_as_in_opensim(model, pose, (times, want), [c.name for c in model.coordinates], h, tol, 1e-12)


def swings_as_in_opensim(model, pose, opensim, names, h: float, tol: float, held: float) -> None:
    """The model without muscle forces, from `pose`, for 1 s at steps of h: each named coordinate
    within `tol` degrees of OpenSim's run (`opensim`: times and values by name), every coupler held
    to `held`."""
    import numpy as np

    from body.dart_body import DartBody

    times, want = opensim
    body = DartBody(model)
    body.set_positions(model.positions(pose))
    q = [body.positions().copy()]
    for _ in range(int(round(1.0 / h))):
        body.step(np.zeros(0), h)
        q.append(body.positions().copy())
    q, t = np.array(q), np.arange(len(q)) * h
    assert max(abs(body.couplers.violation(x)).max() for x in q) < held
    for name in names:
        c = next(k for k in model.coordinates if k.name == name)
        err = np.degrees(np.abs(q[:, model.dof_index(c)] / c.scale - np.interp(t, times, want[name])).max())
        assert err < tol, (h, name, err)


def test_a_spline_knee_and_a_coupled_patella_agree_with_opensim(tmp_path):
    """The knee of gait models (spline_knee_model: a rotation and two translations splines of the
    knee angle, a patella whose axes are splines of a coordinate a spline coupler holds): geometry at
    100 poses is OpenSim's to 1e-10 m, and, without muscles, the leg swings under gravity as in
    OpenSim's forward simulation, to 0.5 degrees over 1 s at 3 ms and 0.15 at 1 ms, every function
    held to 1e-4 (m or rad)."""
    path = om.save(om.spline_knee_model(), tmp_path / "knee.osim")
    oracle, poses, model, got = agrees_with_opensim(path, 100, 19)
    assert {c.name for c in model.free_coordinates()} == {"hip_flexion", "knee_angle"}
    m = om.spline_knee_model()
    while m.getForceSet().getSize():
        m.updForceSet().remove(0)
    path = om.save(m, tmp_path / "leg.osim")
    pose = {"hip_flexion": 0.6, "knee_angle": -0.8}
    times, want = forward(path, pose, {}, 0.0, 1.0)
    model = load_model(path)
    for h, tol in ((0.003, 0.5), (0.001, 0.15)):
        swings_as_in_opensim(model, pose, (times, want), list(pose), h, tol, 1e-4)


@pytest.mark.parametrize("builder", (om.shared_wraps_model, om.wrap_model))
def test_wraps_that_share_segments_agree_with_opensim(tmp_path, builder):
    """PathWraps whose ranges share segments, iterated as OpenSim's GeometryPath does (shared_wraps_model:
    two of them on one segment at some poses; wrap_model: a whole-path wrap beside a one-segment one,
    and an inactive wrap that still makes OpenSim treat the path as one of several wraps): lengths
    and moment arms at 200 poses are OpenSim's to 1e-10 m, OpenSim's stale ground locations of
    tangent points included (it keeps a tangent point's first reading while the wraps move it)."""
    path = om.save(builder(), tmp_path / "shared.osim")
    oracle, poses, model, got = agrees_with_opensim(path, 200, 23)
    if builder is om.shared_wraps_model:  # the case OpenSim iterates for: two wraps met in one segment
        met = 0
        for pose in poses:
            oracle.set_pose(pose)
            cp = oracle.muscles["capsular"].getGeometryPath().getCurrentPath(oracle.state)
            objects = [osim.PathWrapPoint.safeDownCast(cp.get(i)) for i in range(cp.getSize())]
            names = [p.getWrapObject().getName() if p else None for p in objects]
            met += any(a and b and a != b for a, b in zip(names, names[1:]))
        assert 20 < met < 180, met


def test_a_knee_of_splines_and_a_polynomial_agrees_with_opensim(tmp_path):
    """custom_joint_model: a knee's translations a spline, a scaled spline and a polynomial of its
    angle; a patella coupled by a line, one of its translations piecewise linear in its angle (a
    coupler of a coupled coordinate): two muscles over them agree with OpenSim at 100 poses."""
    muscles = {
        "quadriceps": [
            ("/bodyset/thigh", (0.03, -0.2, 0.0)),
            ("/bodyset/patella", (0.01, 0.02, 0.0)),
            ("/bodyset/shank", (0.04, -0.1, 0.0)),
        ],
        "hamstring": [("/ground", (-0.05, 1.0, 0.0)), ("/bodyset/shank", (-0.03, -0.2, 0.0))],
    }
    path = om.save(om.with_muscles(om.custom_joint_model(), muscles), tmp_path / "custom.osim")
    oracle, poses, model, got = agrees_with_opensim(path, 100, 29)


def test_moving_points_agree_with_opensim(tmp_path):
    """Moving points (moving_points_model: a spline, a piecewise linear function, a MultiplierFunction
    and a constant of a coordinate, on a body and on a turned offset frame, beside a conditional
    point; and path_points_model): lengths and moment arms at 200 poses are OpenSim's to 1e-10 m.
    Where a moving point's next point is on its own bone OpenSim takes no pull along its coordinate
    from that segment, so its moment arm is not -dL/dq; the platform's is OpenSim's."""
    for builder in (om.moving_points_model, om.path_points_model):
        path = om.save(builder(), tmp_path / f"{builder.__name__}.osim")
        oracle, poses, model, got = agrees_with_opensim(path, 200, 13)
    path = tmp_path / "moving_points_model.osim"
    oracle = Oracle(path)
    pose, h = oracle.random_poses(1, seed=13)[0], 1e-6
    up, down = dict(pose, r=pose["r"] + h), dict(pose, r=pose["r"] - h)
    Lu, Ld = (p["lengths"]["patellar"] for p in oracle.evaluate([up, down], moment_arms=False)["poses"])
    arm = path_geometry(load_model(path), [pose])["poses"][0]["moment_arms"]["patellar"]["r"]
    assert abs(arm + (Lu - Ld) / (2 * h)) > 1e-3  # not -dL/dq, as OpenSim's is not

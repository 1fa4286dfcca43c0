"""URDF robots translated into the platform's body model (body/urdf.py) and built in DART, checked
against DART's own URDF loader: body transforms at random poses, the mass matrix, mass and COM,
joints and shapes; the muscle file's path lengths against hand-computed ones and its moment arms
against -dL/dq; bad input as one-line errors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import dartpy as dart
import numpy as np
import pytest

from body import load_model
from body.dart_body import DartBody, _quiet_stderr
from body.geometry import path_geometry
from body.urdf import read_urdf
from common.errors import InputError
from tests.body.edits import edited_copy

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"
ARM = DATA / "arm.urdf"
MUSCLES = DATA / "arm.muscles.yaml"
POSES = 20


def dart_reference(path: Path):
    """DART's own parse of a URDF: a root link not named world welded to it, links without
    <inertial> massless (DART's default would be a unit mass)."""
    loader = dart.utils.DartLoader()
    options = dart.utils.DartLoaderOptions()
    options.mDefaultRootJointType = dart.utils.DartLoaderRootJointType.FIXED
    options.mDefaultInertia = dart.dynamics.Inertia(0.0, np.zeros(3), np.zeros((3, 3)))
    loader.setOptions(options)
    with _quiet_stderr():  # DART warns of every massless body node
        skel = loader.parseSkeleton(path.resolve().as_uri())
    assert skel is not None
    return skel


def built(model):
    with _quiet_stderr():
        return DartBody(model, friction="dart")


def random_poses(model, n: int, seed: int = 0) -> list[dict[str, float]]:
    """Coordinate values uniform in their ranges (a continuous joint's in one turn)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        out.append(
            {c.name: float(rng.uniform(*(c.range or (-np.pi, np.pi)))) for c in model.implied_coordinates()}
        )
    return out


def set_pose(model, body, ref, pose: dict[str, float]) -> None:
    body.skel.setPositions(np.array(model.positions(pose)))
    for name, value in pose.items():
        ref.getDof(name).setPosition(value)


def transforms(skel) -> dict[str, np.ndarray]:
    return {
        skel.getBodyNode(i).getName(): skel.getBodyNode(i).getWorldTransform().matrix()
        for i in range(skel.getNumBodyNodes())
    }


@pytest.fixture(scope="module")
def arm():
    model = read_urdf(ARM)
    return model, built(model), dart_reference(ARM)


def test_body_transforms_match_darts_loader(arm):
    model, body, ref = arm
    assert {b.name for b in model.bones} == set(transforms(ref))
    for pose in random_poses(model, POSES):
        set_pose(model, body, ref, pose)
        got, want = transforms(body.skel), transforms(ref)
        for name, T in want.items():
            np.testing.assert_allclose(got[name], T, rtol=0, atol=1e-12, err_msg=name)


def test_mass_matrix_mass_and_com_match_darts_loader(arm):
    model, body, ref = arm
    coords = {c.name: c for c in model.implied_coordinates()}
    order = [model.dof_index(coords[ref.getDof(i).getName()]) for i in range(ref.getNumDofs())]
    assert sorted(order) == list(range(body.skel.getNumDofs()))
    assert body.skel.getMass() == pytest.approx(ref.getMass(), rel=1e-14)
    for pose in random_poses(model, POSES, seed=1):
        set_pose(model, body, ref, pose)
        M, M_ref = body.skel.getMassMatrix()[np.ix_(order, order)], ref.getMassMatrix()
        assert np.linalg.norm(M - M_ref) <= 1e-10 * np.linalg.norm(M_ref)
        np.testing.assert_allclose(body.skel.getCOM(), ref.getCOM(), rtol=0, atol=1e-12)


def test_joints_match_darts_loader(arm):
    model, body, ref = arm
    kinds = {"weld": "WeldJoint", "revolute": "RevoluteJoint", "prismatic": "PrismaticJoint"}
    for bone, joint in zip(model.bones, body.joints):
        ref_joint = ref.getBodyNode(bone.name).getParentJoint()
        assert kinds[bone.joint.type] == ref_joint.getType(), bone.name
        for d in range(ref_joint.getNumDofs()):
            for get in (
                "getDampingCoefficient",
                "getCoulombFriction",
                "getPositionLowerLimit",
                "getPositionUpperLimit",
            ):
                assert getattr(joint, get)(d) == getattr(ref_joint, get)(d), (bone.name, get)
            np.testing.assert_allclose(joint.getAxis(), ref_joint.getAxis(), rtol=0, atol=1e-15)
        # DART's loader sets the limits without enforcing them; the platform's limits are stops
        assert joint.areLimitsEnforced() == (bone.joint.lower is not None), bone.name
    assert [c.name for c in model.coordinates] == ["shoulder", "elbow", "slide", "wrist", "palm"]
    assert model.coordinates[2].motion == "translational" and model.coordinates[3].range is None


def reference_shape(ref, name: str):
    """The link's collision shape node in DART's parse, else its visual one."""
    nodes = ref.getBodyNode(name).getShapeNodes()
    return next((sn for sn in nodes if sn.hasCollisionAspect()), nodes[0])


def box_corners(R: np.ndarray, p: np.ndarray, size) -> np.ndarray:
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    corners = (signs * np.asarray(size) / 2) @ R.T + p
    return corners[np.lexsort(np.round(corners, 9).T)]


def test_shapes_match_darts_loader(arm):
    model, _, ref = arm
    shapes = {b.name: b.shape for b in model.bones}
    sn = reference_shape(ref, "base")  # its collision box, not its visual sphere
    T = sn.getRelativeTransform().matrix()
    want = box_corners(T[:3, :3], T[:3, 3], sn.getShape().getSize())
    s = shapes["base"]
    assert s.type == "box"
    np.testing.assert_allclose(box_corners(np.eye(3), np.array(s.center), s.size), want, atol=1e-12)
    sn, s = reference_shape(ref, "upper_arm"), shapes["upper_arm"]
    T = sn.getRelativeTransform().matrix()
    assert s.type == "cylinder" and (s.radius, s.length) == (
        sn.getShape().getRadius(),
        sn.getShape().getHeight(),
    )
    np.testing.assert_allclose(s.center, T[:3, 3], atol=1e-12)
    np.testing.assert_allclose(s.direction(), T[:3, 2], atol=1e-12)
    sn, s = reference_shape(ref, "carriage"), shapes["carriage"]  # a visual sphere alone
    assert s.type == "sphere" and s.radius == sn.getShape().getRadius()
    np.testing.assert_allclose(s.center, sn.getRelativeTransform().translation(), atol=1e-12)
    assert reference_shape(ref, "forearm").getShape().getType() == "MeshShape"
    end = (np.array([0.03, 0, -0.1]) + np.array([0, 0, -0.25])) / 2  # its child joints' mean
    np.testing.assert_allclose(np.array(shapes["forearm"].center) * 2, end, atol=1e-12)
    assert (
        shapes["forearm"].type == "capsule" and shapes["hand"].type == "capsule"
    )  # a box turned off its axes
    assert shapes["wrist_frame"] is None and shapes["tool"] is None


def test_root_link_is_welded_to_the_world_at_the_origin(tmp_path):
    urdf = tmp_path / "pendulum.urdf"
    urdf.write_text(
        """<robot name="pendulum">
  <link name="post"><inertial><origin xyz="0 0 0.2" rpy="0.1 0 0"/><mass value="2"/>
    <inertia ixx="0.1" ixy="0.01" ixz="0" iyy="0.1" iyz="0" izz="0.02"/></inertial></link>
  <joint name="hinge" type="revolute"><parent link="post"/><child link="bob"/>
    <origin xyz="0 0 0.4" rpy="0 0.2 0"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/><dynamics damping="0.3" friction="0.4"/></joint>
  <link name="bob"><inertial><origin xyz="0 0 -0.3"/><mass value="0.5"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
</robot>"""
    )
    model, ref = read_urdf(urdf), dart_reference(urdf)
    assert model.bones[0].parent == "world" and model.bones[0].joint.type == "weld"
    assert model.bones[0].joint.origin == (0, 0, 0) and model.bones[0].joint.rpy == (0, 0, 0)
    body = built(model)
    assert body.joints[1].getCoulombFriction(0) == ref.getDof("hinge").getCoulombFriction() == 0.4
    for pose in random_poses(model, 5):
        set_pose(model, body, ref, pose)
        for name, T in transforms(ref).items():
            np.testing.assert_allclose(transforms(body.skel)[name], T, rtol=0, atol=1e-12)
        np.testing.assert_allclose(body.skel.getMassMatrix(), ref.getMassMatrix(), rtol=1e-10, atol=0)


# -- the muscle file ---------------------------------------------------------------------------------


def world_point(ref, bone: str, at) -> np.ndarray:
    T = ref.getBodyNode(bone).getWorldTransform().matrix()
    return T[:3, :3] @ np.asarray(at, dtype=float) + T[:3, 3]


def sphere_wrapped(a: np.ndarray, b: np.ndarray, c: np.ndarray, r: float) -> tuple[float, bool]:
    """The shortest path from a to b around a sphere (centre c, radius r) where the segment cuts it:
    two tangents and the great-circle arc between them; else the segment."""
    d = b - a
    t = np.clip(np.dot(c - a, d) / np.dot(d, d), 0.0, 1.0)
    if np.linalg.norm(a + t * d - c) >= r:
        return float(np.linalg.norm(d)), False
    ra, rb = np.linalg.norm(a - c), np.linalg.norm(b - c)
    angle = np.arccos(np.dot(a - c, b - c) / (ra * rb))
    arc = angle - np.arccos(r / ra) - np.arccos(r / rb)
    return float(np.sqrt(ra**2 - r**2) + np.sqrt(rb**2 - r**2) + r * arc), True


def hand_lengths(model, ref) -> tuple[dict[str, float], bool]:
    """Each muscle's length from DART's node transforms (a wrap's engagement too)."""
    out, engaged = {}, False
    for m in model.muscles:
        points = [world_point(ref, p.bone, p.at) if p.wrap is None else p.wrap for p in m.path]
        total = 0.0
        for k in range(1, len(points)):
            if not isinstance(points[k], np.ndarray):
                continue
            if isinstance(points[k - 1], np.ndarray):
                total += float(np.linalg.norm(points[k] - points[k - 1]))
            else:
                w = points[k - 1]
                length, on = sphere_wrapped(
                    points[k - 2], points[k], world_point(ref, w.bone, w.center), w.radius
                )
                total, engaged = total + length, engaged or on
        out[m.name] = total
    return out, engaged


@pytest.fixture(scope="module")
def muscled():
    return load_model(MUSCLES), dart_reference(ARM)


def test_muscle_file_builds_the_urdf_with_its_muscles(muscled):
    model, _ = muscled
    assert [m.name for m in model.muscles] == ["biceps", "triceps"]
    assert {b.name for b in model.bones if b.collide} == {"upper_arm", "hand"}
    assert model.task.hands == ["hand"] and model.no_collide == [("base", "hand")]
    assert model.gravity == (0.0, 0.0, -9.81)


def test_lengths_are_the_distances_between_the_points_in_the_world(muscled):
    model, ref = muscled
    poses = random_poses(model, POSES, seed=2)
    result = path_geometry(model, poses)["poses"]
    engaged = []
    for pose, got in zip(poses, result):
        for name, value in pose.items():
            ref.getDof(name).setPosition(value)
        want, on = hand_lengths(model, ref)
        engaged.append(on)
        for name, length in want.items():
            assert got["lengths"][name] == pytest.approx(length, abs=1e-12), name
    assert any(engaged) and not all(engaged)  # the triceps' wrap both engaged and not


def test_moment_arms_are_minus_dl_dq(muscled):
    model, _ = muscled
    h = 1e-6
    poses = random_poses(model, 5, seed=3)
    names = [c.name for c in model.implied_coordinates()]
    shifted = [{**p, n: p[n] + s} for p in poses for n in names for s in (h, -h)]
    at, moved = path_geometry(model, poses)["poses"], path_geometry(model, shifted)["poses"]
    for k, got in enumerate(at):
        for j, n in enumerate(names):
            up, down = moved[2 * (k * len(names) + j)], moved[2 * (k * len(names) + j) + 1]
            for m in ("biceps", "triceps"):
                want = -(up["lengths"][m] - down["lengths"][m]) / (2 * h)
                assert got["moment_arms"][m][n] == pytest.approx(want, abs=1e-8), (m, n)
    assert any(abs(p["moment_arms"]["biceps"]["shoulder"]) > 1e-3 for p in at)


def test_cosim_body_lengths_reads_the_muscle_file():
    r = subprocess.run(
        [sys.executable, "-m", "cosim", "body", "lengths", str(MUSCLES)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert r.returncode == 0, r.stderr
    assert '"triceps"' in r.stdout


# -- bad input ---------------------------------------------------------------------------------------

URDF_CASES = {
    "floating": ('type="continuous"', 'type="floating"', "joint[wrist]/type", "supported joint types"),
    "planar": ('name="slide" type="prismatic"', 'name="slide" type="planar"', "joint[slide]/type", "planar"),
    "missing_link": ('<child link="hand"/>', '<child link="palm"/>', "joint[palm]/child", "'palm'"),
    "no_limit": (
        '<limit lower="0" upper="2.5" effort="30" velocity="3"/>',
        "",
        "joint[elbow]/limit",
        "<limit",
    ),
    "bad_number": (
        '<mass value="1.1"/>',
        '<mass value="heavy"/>',
        "link[forearm]/inertial/mass/value",
        "heavy",
    ),
    "bad_xml": ("</robot>", "</robt>", "line", "well-formed XML"),
}


def broken(tmp_path: Path, old: str, new: str) -> Path:
    return edited_copy(ARM, tmp_path / "arm.urdf", old, new)


@pytest.mark.parametrize("case", URDF_CASES)
def test_bad_urdf_is_one_line_naming_file_and_element(tmp_path, case):
    old, new, field, words = URDF_CASES[case]
    p = broken(tmp_path, old, new)
    with pytest.raises(InputError) as e:
        read_urdf(p)
    assert e.value.field.startswith(field) and str(p) in str(e.value) and words in str(e.value)
    assert "\n" not in str(e.value)


MUSCLE_CASES = {
    "unknown_link": (
        "{bone: forearm, at: [-0.025",
        "{bone: elbow, at: [-0.025",
        "muscles[0].path[2].bone",
        "elbow",
    ),
    "missing_urdf": ("urdf: arm.urdf", "urdf: leg.urdf", "urdf", "leg.urdf"),
    "collide_massless": ("collide: [upper_arm, hand]", "collide: [tool]", "collide[0]", "no shape"),
    "unknown_key": ("task: {hands: [hand]}", "tasks: {hands: [hand]}", "tasks", "unknown key"),
}


def broken_muscles(tmp_path: Path, old: str, new: str) -> Path:
    (tmp_path / "arm.urdf").write_text(ARM.read_text())
    return edited_copy(MUSCLES, tmp_path / "arm.muscles.yaml", old, new)


@pytest.mark.parametrize("case", MUSCLE_CASES)
def test_bad_muscle_file_is_one_line_naming_file_and_field(tmp_path, case):
    old, new, field, words = MUSCLE_CASES[case]
    p = broken_muscles(tmp_path, old, new)
    with pytest.raises(InputError) as e:
        load_model(p)
    assert e.value.field == field and str(p) in str(e.value) and words in str(e.value)
    assert "\n" not in str(e.value)


def test_a_bad_urdf_under_a_muscle_file_names_the_urdf(tmp_path):
    p = broken_muscles(tmp_path, "urdf: arm.urdf", "urdf: arm.urdf")
    (tmp_path / "arm.urdf").write_text(ARM.read_text().replace('type="continuous"', 'type="floating"'))
    with pytest.raises(InputError) as e:
        load_model(p)
    assert e.value.file == str(tmp_path / "arm.urdf") and e.value.field == "joint[wrist]/type"


@pytest.mark.parametrize("case", ["unknown_link", "floating"])
def test_cosim_body_lengths_exits_2_with_one_line(tmp_path, case):
    if case == "floating":
        p = broken_muscles(tmp_path, "urdf: arm.urdf", "urdf: arm.urdf")
        (tmp_path / "arm.urdf").write_text(ARM.read_text().replace('type="continuous"', 'type="floating"'))
    else:
        p = broken_muscles(tmp_path, *MUSCLE_CASES[case][:2])
    r = subprocess.run(
        [sys.executable, "-m", "cosim", "body", "lengths", str(p)], capture_output=True, text=True, cwd=ROOT
    )
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and str(tmp_path) in r.stderr

"""body.osim reads back what the opensim API wrote: one small model per feature, compared with the
same file as OpenSim itself loads it; bad files give one-line InputErrors; `cosim body check`."""

from __future__ import annotations

import dataclasses
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

osim = pytest.importorskip("opensim")

from body.osim import read_osim  # noqa: E402
from body.osim import types as t  # noqa: E402
from common.errors import InputError  # noqa: E402
from tests.body import osim_models as om  # noqa: E402
from tests.body.edits import edited_copy  # noqa: E402

BUILDERS = {
    "custom": om.custom_joint_model,
    "frames": om.frames_model,
    "path_points": om.path_points_model,
    "wraps": om.wrap_model,
    "muscles": om.muscles_model,
}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """Every feature model, saved once: name -> path."""
    d = tmp_path_factory.mktemp("osim")
    out = {k: om.save(om.joint_model(k), d / f"{k}.osim") for k in om.JOINT_TYPES}
    out.update({k: om.save(b(), d / f"{k}.osim") for k, b in BUILDERS.items()})
    return out


def same_as_opensim(path) -> t.OsimModel:
    """The reader's model, checked field by field against OpenSim's reading of the same file."""
    got, want = read_osim(path), om.from_api(path)
    for f in dataclasses.fields(want):
        if f.name in ("frames", "dropped"):
            continue
        mine = getattr(got, f.name)
        if f.name == "bodies":
            mine = tuple(dataclasses.replace(b, geometry=()) for b in mine)
        assert mine == getattr(want, f.name), f.name
    return got


@pytest.mark.parametrize("kind", list(om.JOINT_TYPES))
def test_each_joint_type(files, kind):
    m = same_as_opensim(files[kind])
    elbow = m.joint("elbow")
    assert elbow.type == kind and len(elbow.coordinates) == om.JOINT_TYPES[kind]
    assert m.base_of(elbow.parent_frame).name == "upper" and m.base_of(elbow.child_frame).name == "lower"
    assert [f.name for f in elbow.frames] == ["upper_offset", "lower_offset"]
    assert elbow.frames[0].orientation == pytest.approx((0.1, 0.2, 0.3), abs=1e-15)  # via a rotation
    assert elbow.frames[0].translation == (0.01, -0.3, 0.02)
    if elbow.coordinates:
        q0 = elbow.coordinates[0]
        assert q0.range == (-1.0, 0.5) and q0.default_value == 0.1 and q0.clamped and not q0.locked
    if len(elbow.coordinates) > 1:
        assert elbow.coordinates[1].locked and elbow.coordinates[1].default_speed_value == -0.2
    assert m.gravity == (0.0, -9.81, 0.1) and m.name == f"joint_{kind}" and m.version >= 40000
    assert m.body("lower").inertia == (1.01, 1.02, 1.03, 0.001, -0.002, 0.003)


def test_custom_joint_functions_and_coupler(files):
    m = same_as_opensim(files["custom"])
    knee = m.joint("knee")
    axes = {a.name: a for a in knee.spatial_transform}
    assert list(axes) == [
        "rotation1",
        "rotation2",
        "rotation3",
        "translation1",
        "translation2",
        "translation3",
    ]
    assert axes["rotation1"].function == t.LinearFunction((-1.0, 0.0)) and axes["rotation1"].axis == (0, 0, 1)
    assert axes["rotation2"].function == t.Constant(0.0) and axes["rotation2"].coordinates == ()
    assert isinstance(axes["translation1"].function, t.SimmSpline)
    assert axes["translation2"].function.scale == 0.5
    assert axes["translation3"].function == t.PolynomialFunction((0.001, -0.002, 0.0005))
    assert knee.coordinates[0].motion_type == "rotational"  # slope -1 still counts
    pat = m.joint("patellofemoral")
    assert dict((a.name, a.function) for a in pat.spatial_transform)["translation1"] == t.Constant(0.05)
    assert isinstance(pat.spatial_transform[4].function, t.PiecewiseLinearFunction)
    (c,) = m.constraints
    assert c.independent_coordinate_names == ("knee_angle",) and c.dependent_coordinate_name == "beta"
    assert c.coupled_coordinates_function == t.LinearFunction((0.8, 0.05))


def test_natural_cubic_spline_is_a_simm_spline(files, tmp_path):
    text = files["custom"].read_text().replace("SimmSpline", "NaturalCubicSpline")
    p = tmp_path / "ncs.osim"
    p.write_text(text)
    f = read_osim(p).joint("knee").spatial_transform[3].function
    ref = read_osim(files["custom"]).joint("knee").spatial_transform[3].function
    assert type(f) is t.NaturalCubicSpline and isinstance(f, t.SimmSpline) and (f.x, f.y) == (ref.x, ref.y)


def test_offset_frames_everywhere(files):
    m = same_as_opensim(files["frames"])
    tip = m.frames["/bodyset/upper/elbow_site/tip"]
    assert tip.socket_parent == ".." and tip.parent == "/bodyset/upper/elbow_site"
    assert tip.orientation == (0.3, -0.2, 0.1) and m.base_of(tip.path).name == "upper"
    assert m.frames["/mount"].parent == "/ground" and m.frames["/mount"].orientation == (0.0, 0.5, 0.0)
    shoulder, elbow = m.joint("shoulder"), m.joint("elbow")
    assert shoulder.frames[0].parent == "/mount" and m.base_of(shoulder.parent_frame) == m.ground
    assert elbow.parent_frame == "/bodyset/upper/elbow_site/tip" and elbow.child_frame == "/bodyset/lower"


def test_each_path_point_type(files):
    m = same_as_opensim(files["path_points"])
    pts = m.muscle("flexor").path.points
    assert [p.type for p in pts] == ["PathPoint", "ConditionalPathPoint", "MovingPathPoint", "PathPoint"]
    via, moving = pts[1], pts[2]
    assert (
        via.coordinate == "/jointset/elbow/r"
        and via.range == (-0.5, 1.2)
        and via.parent_frame == "/bodyset/upper"
    )
    assert moving.x_location == t.SimmSpline((-1.0, 0.0, 1.0, 2.0), (0.02, 0.03, 0.035, 0.03))
    assert moving.y_location == t.LinearFunction((0.01, 0.12)) and moving.z_location == t.Constant(0.004)
    assert moving.x_coordinate == moving.y_coordinate == moving.z_coordinate == "/jointset/elbow/r"


def test_each_wrap_type(files):
    m = same_as_opensim(files["wraps"])
    got = [(w.type, w.name, w.quadrant, w.active) for w in m.body("upper").wrap_objects]
    assert got == list(om.WRAPS)
    egg = next(w for w in m.wrap_objects if w.name == "egg")
    assert egg.dimensions == (0.03, 0.02, 0.04) and egg.xyz_body_rotation == (0.2, -0.2, 0.6)
    tri, delt = m.muscle("triceps").path.wraps, m.muscle("deltoid").path.wraps
    assert [(w.wrap_object, w.method, w.range) for w in tri] == [
        ("cyl", "hybrid", (-1, -1)),
        ("ball", "midpoint", (2, 3)),
    ]
    assert [(w.wrap_object, w.method, w.range) for w in delt] == [
        ("egg", "axial", (-1, -1)),
        ("cyl_z", "hybrid", (1, 2)),
    ]


def test_muscle_classes_and_dropped_forces(files):
    m = same_as_opensim(files["muscles"])
    assert [(x.type, x.name) for x in m.muscles] == [
        ("Thelen2003Muscle", "biceps"),
        ("Millard2012EquilibriumMuscle", "brachialis"),
        ("DeGrooteFregly2016Muscle", "brachioradialis"),
    ]
    b = m.muscle("brachialis")
    assert (b.max_isometric_force, b.optimal_fiber_length, b.tendon_slack_length) == (987.26, 0.0858, 0.0535)
    assert (b.pennation_angle_at_optimal, b.max_contraction_velocity) == (0.05, 12.5)
    assert m.warnings == ("dropped ForceSet/CoordinateActuator[elbow_motor]: not a muscle",)


# -- bad files --------------------------------------------------------------------------------------


def edited(files, tmp_path, name, old, new, count=1):
    return edited_copy(files[name], tmp_path / f"bad_{name}.osim", old, new, count)


def one_line_error(path, element, words):
    with pytest.raises(InputError) as e:
        read_osim(path)
    msg = str(e.value)
    assert "\n" not in msg and str(path) in msg and element in e.value.field and words in msg, msg
    return msg


def test_not_xml(tmp_path):
    p = tmp_path / "a.osim"
    p.write_text("<OpenSimDocument Version='40000'><Model></OpenSimDocument>\n")
    one_line_error(p, "line 1", "expected OpenSim model XML")
    p.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    one_line_error(p, "line 1", "expected OpenSim model XML")


def test_not_an_opensim_document(tmp_path):
    p = tmp_path / "a.osim"
    p.write_text('<robot name="urdf"><link name="a"/></robot>')
    one_line_error(p, "robot", "expected an OpenSim model file")
    p.write_text('<OpenSimDocument Version="40000"><ForwardTool/></OpenSimDocument>')
    one_line_error(p, "OpenSimDocument", "expected a Model")


@pytest.mark.parametrize(
    "version, words", [("30505", "a pre-release of OpenSim 4"), ("20302", "Version 20302")]
)
def test_versions_not_read_are_named(files, tmp_path, version, words):
    p = tmp_path / "old.osim"
    p.write_text(re.sub(r'Version="\d+"', f'Version="{version}"', files["PinJoint"].read_text(), count=1))
    one_line_error(p, "OpenSimDocument", words)


def test_joint_naming_a_missing_body(files, tmp_path):
    p = edited(
        files,
        tmp_path,
        "PinJoint",
        "<socket_parent>/bodyset/upper</socket_parent>",
        "<socket_parent>/bodyset/humerus</socket_parent>",
    )
    msg = one_line_error(
        p,
        "JointSet/PinJoint[shoulder]/frames/PhysicalOffsetFrame[upper_offset]/socket_parent",
        "/bodyset/humerus",
    )
    assert "no such component" in msg


def test_unknown_function_on_a_joint_axis(files, tmp_path):
    tabs = "\n" + "\t" * 8
    old = f'<LinearFunction name="function">{tabs}<coefficients> -1 0</coefficients>'
    new = f'<StepFunction name="function">{tabs}<start_time>0</start_time>'
    s = files["custom"].read_text()
    assert s.count(old) == 1 and s.count("</LinearFunction>") > 1
    p = tmp_path / "step.osim"
    p.write_text(s.replace(old, new).replace("</LinearFunction>", "</StepFunction>", 1))
    msg = one_line_error(p, "JointSet/CustomJoint[knee]/SpatialTransform/rotation1/function", "StepFunction")
    assert "LinearFunction" in msg


def test_bad_numbers_and_names(files, tmp_path):
    p = edited(files, tmp_path, "wraps", "<quadrant>-y</quadrant>", "<quadrant>up</quadrant>")
    one_line_error(p, "BodySet/Body[upper]/WrapObjectSet/WrapCylinder[cyl]/quadrant", "'up'")
    p = edited(
        files,
        tmp_path,
        "muscles",
        "<max_isometric_force>400</max_isometric_force>",
        "<max_isometric_force>4OO</max_isometric_force>",
    )
    one_line_error(p, "ForceSet/Thelen2003Muscle[biceps]/max_isometric_force", "expected numbers")
    p = edited(files, tmp_path, "wraps", "<wrap_object>egg</wrap_object>", "<wrap_object>egg2</wrap_object>")
    one_line_error(
        p, "ForceSet/Thelen2003Muscle[deltoid]/GeometryPath/PathWrapSet/PathWrap[deltoid_over_egg]", "'egg2'"
    )
    p = edited(
        files,
        tmp_path,
        "path_points",
        "<socket_coordinate>/jointset/elbow/r</socket_coordinate>",
        "<socket_coordinate>/jointset/elbow/s</socket_coordinate>",
    )
    one_line_error(p, "ConditionalPathPoint[via]/socket_coordinate", "a coordinate")


# -- the CLI ----------------------------------------------------------------------------------------


def cosim(*args):
    return subprocess.run([sys.executable, "-m", "cosim", *args], capture_output=True, text=True, timeout=120)


def test_cosim_body_check(files, tmp_path):
    out = tmp_path / "check.json"
    r = cosim("body", "check", str(files["wraps"]), "--json", str(out))
    assert "Thelen2003Muscle: Thelen's curves" in r.stdout and "De Groote-Fregly 2016" in r.stdout
    assert "wrap objects 4: WrapCylinder 2, WrapEllipsoid 1, WrapSphere 1" in r.stdout
    s = json.loads(out.read_text())
    assert s["joints"] == {"PinJoint": 2} and s["muscles"] == {"Thelen2003Muscle": 2}
    assert s["coordinates"]["dof"] == 2 and s["bodies"] == ["upper", "lower"]
    assert r.returncode == 0, r.stderr
    assert s["platform"]["ok"] and s["platform"]["wraps"] == 4  # the inactive one counted, as OpenSim does


def test_cosim_body_check_says_what_the_platform_imports(tmp_path):
    out = tmp_path / "check.json"
    model = Path(__file__).resolve().parents[2] / "body" / "models" / "upper_limb.osim"
    r = cosim("body", "check", str(model), "--json", str(out))
    assert r.returncode == 0, r.stderr
    assert "platform: 5 bones (1 massless, between a joint's axes), 4 DOF, 6 muscles" in r.stdout
    assert json.loads(out.read_text())["platform"] == {
        "ok": True,
        "bones": 5,
        "massless": 1,
        "dof": 4,
        "muscles": 6,
        "conditional_points": 1,
        "wraps": 1,
    }


def test_cosim_body_check_counts_locked_and_coupled(files, tmp_path):
    r = cosim("body", "check", str(files["custom"]))
    assert "coordinates 2 (rotational 2): 1 DOF free; locked: none; coupled: beta" in r.stdout
    assert r.returncode == 0 and "platform: " in r.stdout, r.stderr


def test_cosim_body_check_exits_2_with_one_line(files, tmp_path):
    p = edited(
        files,
        tmp_path,
        "PinJoint",
        "<socket_parent>/bodyset/upper</socket_parent>",
        "<socket_parent>/bodyset/humerus</socket_parent>",
    )
    r = cosim("body", "check", str(p))
    assert r.returncode == 2 and r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "socket_parent" in lines[0] and "Traceback" not in r.stderr, r.stderr


def test_opensim_33_layout(tmp_path):
    """The 3.3 layout gives what OpenSim 4 makes of it (socket strings aside: each side writes its own)."""
    p = tmp_path / "legacy.osim"
    p.write_text(om.LEGACY_33)
    got, want = read_osim(p), om.from_api(p)
    assert got.version == 30000 == want.version

    def unsocketed(x):
        if dataclasses.is_dataclass(x):
            kw = {f.name: unsocketed(getattr(x, f.name)) for f in dataclasses.fields(x)}
            return type(x)(**{k: ("" if k.startswith("socket") else v) for k, v in kw.items()})
        return tuple(unsocketed(v) for v in x) if isinstance(x, tuple) else x

    for f in ("name", "gravity", "ground", "bodies", "joints", "constraints", "muscles"):
        assert unsocketed(getattr(got, f)) == unsocketed(getattr(want, f)), f
    elbow = got.joint("elbow")
    assert elbow.frames[0].name == "upper_offset" and elbow.frames[1].orientation == (0.1, 0.0, 0.0)
    assert got.body("upper").inertia == (0.012, 0.003, 0.011, 0.0001, 0.0, -0.0002)
    assert got.muscle("biceps").path.points[1].coordinate == "/jointset/elbow/elbow_flex"

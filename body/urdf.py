"""A URDF robot as the platform's body model (`read_urdf(path)`), and the muscle file that puts the
platform's muscles on a URDF's links (`read_muscle_file(path)`).

URDF's joint frame is its child link's frame, as a bone's frame is its joint's: each link is a
bone, each joint its child's joint (`origin` and `rpy` in the parent link, URDF's rpy being
body.model's fixed-axis roll-pitch-yaw), and each movable joint's DOF a coordinate by the joint's
name. A link's inertia is carried from its `<inertial>` frame into the link frame; a link without
one (or of mass 0) is massless and has no shape. The root link is welded to the world at the
origin; a root link named `world` is the world itself, its child joints attach links to it. A
link's shape is its first `<collision>` geometry (else its first `<visual>`): a box, cylinder or
sphere as such, a mesh (or nothing) as a capsule from the link's origin to its child joints.
Limits are the platform's (enforced stops); their effort and velocity are not read. XML is read
with xml.etree; joint types fixed, revolute, continuous and prismatic are supported, others
(floating, planar) and mimic joints raise a one-line `InputError` naming the file, the element
and what is supported.

The muscle file (YAML, any name, `arm.muscles.yaml` say) is told from a body model file by its
top-level `urdf:` key::

    urdf: arm.urdf              # the robot, relative to this file
    muscles:                    # as in a body model file (body.model.Muscle), on the URDF's links
      - name: biceps
        path:
          - {bone: base, at: [0.08, 0.04, 0.0]}
          - {wrap: {bone: upper_arm, type: sphere, center: [0, 0, -0.3], radius: 0.03}}
          - {bone: forearm, at: [0.02, 0.0, -0.05]}
    gravity: [0, 0, -9.81]      # optional, this is the default
    collide: [upper_arm, hand]  # optional: the links with collision geometry (each needs a shape)
    no_collide: [[base, hand]]  # optional, as in a body model file
    task: {hands: [hand]}       # optional, as in a body model file
    target: {zone_center: [0.3, 0, 0.4], zone_radius: 0.05}  # optional, as in a body model file
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from pydantic import Field, ValidationError

from body.model import (
    BodyModel,
    Bone,
    Coordinate,
    Joint,
    Muscle,
    Shape,
    Strict,
    Target,
    Task,
    Vec3,
    capsule_to,
    rotated_inertia,
    rpy_matrix,
)
from common import yamlio
from common.errors import InputError

#: URDF joint type -> the platform's
JOINT_TYPES = {"fixed": "weld", "revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic"}
SUPPORTED = "supported joint types: fixed, revolute, continuous, prismatic"


class MuscleFile(Strict):
    """A URDF robot (`urdf`, relative to this file) with the platform's muscles on its links."""

    urdf: str = Field(min_length=1)
    muscles: list[Muscle] = Field(default_factory=list)
    gravity: Vec3 = (0.0, 0.0, -9.81)
    #: The links that get collision geometry
    collide: list[str] = Field(default_factory=list)
    no_collide: list[tuple[str, str]] = Field(default_factory=list)
    task: Task = Field(default_factory=Task)
    target: Target | None = None


def read_urdf(path: Path) -> BodyModel:
    """The body model of a URDF file, without muscles (bad or unsupported input: InputError)."""
    return _Urdf(Path(path)).model()


def read_muscle_file(path: Path, data: dict | None = None) -> BodyModel:
    """The body model of a muscle file (its top-level mapping `data`, if read already): its URDF's
    bones with its muscles; bad input raises InputError naming the file and the field."""
    path = Path(path)
    data = yamlio.read_mapping(path) if data is None else data
    try:
        spec = MuscleFile.model_validate(data, context={"file": path})
    except ValidationError as e:
        raise yamlio.validation_error(path, e) from None
    urdf = path.parent / spec.urdf
    if not urdf.is_file():
        raise InputError(path, "urdf", f"expected an existing URDF file, got '{spec.urdf}' (not found)")
    robot = read_urdf(urdf)
    try:
        return BodyModel(
            name=robot.name,
            gravity=spec.gravity,
            bones=colliding(path, robot.bones, spec.collide),
            muscles=spec.muscles,
            task=spec.task,
            no_collide=spec.no_collide,
            target=spec.target,
            coordinates=robot.coordinates,
        )
    except ValidationError as e:
        raise yamlio.validation_error(path, e) from None


def colliding(path: Path, bones: list[Bone], names: list[str]) -> list[Bone]:
    """The bones, those named marked `collide` (each must be a link with a shape)."""
    shaped = {b.name: b.shape is not None for b in bones}
    for k, name in enumerate(names):
        if name not in shaped:
            raise InputError(path, f"collide[{k}]", f"expected one of the links, got '{name}'")
        if not shaped[name]:
            raise InputError(path, f"collide[{k}]", f"link '{name}' has no shape (it is massless)")
    return [b.model_copy(update={"collide": True}) if b.name in names else b for b in bones]


def axis_name(v: np.ndarray) -> str | tuple[float, float, float]:
    """'x', 'y' or 'z' for a unit vector along (or against) one of them, else the vector."""
    for k, name in enumerate("xyz"):
        if abs(abs(v[k]) - 1.0) < 1e-12:
            return name
    return tuple(float(a) for a in v)


def signed_permutation(R: np.ndarray) -> bool:
    """Whether a rotation only permutes and flips the axes (it keeps a box axis-aligned)."""
    return bool(np.all((np.abs(R) < 1e-9) | (np.abs(np.abs(R) - 1.0) < 1e-9)))


class _Urdf:
    def __init__(self, path: Path):
        self.file = path
        self.links: dict[str, ET.Element] = {}
        self.joints: dict[str, ET.Element] = {}  # by child link
        self.children: dict[str, list[ET.Element]] = {}  # link -> its child joints, in file order

    def error(self, element: str, expected: str) -> InputError:
        return InputError(self.file, element, expected)

    def model(self) -> BodyModel:
        robot = self.parse()
        self.index(robot)
        root = self.root()
        bones, coordinates = [], []
        for joint in self.tree_order(root):
            bones.append(self.bone(joint))
            coordinates += self.coordinate(joint)
        if root != "world":
            bones.insert(0, self.bone_of(root, "world", Joint(type="weld")))
        if not bones:
            raise self.error("robot", "expected a link besides 'world'")
        try:
            return BodyModel(name=robot.get("name") or "", bones=bones, coordinates=coordinates)
        except ValidationError as e:  # what the translation cannot express (the first fault)
            raise yamlio.validation_error(self.file, e) from None

    # -- the file -----------------------------------------------------------------------------------

    def parse(self) -> ET.Element:
        if not self.file.is_file():
            raise self.error("", "file not found" if not self.file.exists() else "expected a file")
        try:
            robot = ET.parse(self.file).getroot()
        except ET.ParseError as e:
            line, column = e.position
            raise self.error(f"line {line}, column {column + 1}", "expected well-formed XML") from None
        if robot.tag != "robot":
            raise self.error(robot.tag, "expected a <robot> element at the top")
        if not robot.get("name"):
            raise self.error("robot/name", "expected the robot's name")
        return robot

    def index(self, robot: ET.Element) -> None:
        for k, link in enumerate(robot.findall("link")):
            name = link.get("name")
            if not name:
                raise self.error(f"link #{k + 1}/name", "expected a link name")
            if name in self.links:
                raise self.error(f"link[{name}]", "expected one link of each name")
            self.links[name] = link
            self.children[name] = []
        names = set()
        for k, joint in enumerate(robot.findall("joint")):
            name = joint.get("name")
            if not name:
                raise self.error(f"joint #{k + 1}/name", "expected a joint name")
            if name in names:
                raise self.error(f"joint[{name}]", "expected one joint of each name")
            names.add(name)
            parent, child = (self.link_of(joint, end) for end in ("parent", "child"))
            if child in self.joints:
                other = self.joints[child].get("name")
                raise self.error(
                    f"joint[{name}]/child", f"expected a link no other joint moves ({other} does)"
                )
            self.joints[child] = joint
            self.children[parent].append(joint)

    def link_of(self, joint: ET.Element, end: str) -> str:
        where = f"joint[{joint.get('name')}]/{end}"
        el = joint.find(end)
        name = None if el is None else el.get("link")
        if not name:
            raise self.error(where, f'expected <{end} link="..."/>')
        if name not in self.links:
            raise self.error(where, f"expected one of the links, got '{name}'")
        return name

    def root(self) -> str:
        roots = [name for name in self.links if name not in self.joints]
        if len(roots) != 1:
            got = ", ".join(roots) if roots else "none (the joints form a loop)"
            raise self.error("robot", f"expected one root link (moved by no joint), got {got}")
        if "world" in self.links and roots[0] != "world":
            raise self.error("link[world]", "expected 'world' to be the root link")
        return roots[0]

    def tree_order(self, root: str) -> list[ET.Element]:
        """The joints, each after the joint of its parent link (depth first, in file order)."""
        out, stack = [], list(reversed(self.children[root]))
        while stack:
            joint = stack.pop()
            out.append(joint)
            stack += reversed(self.children[self.child(joint)])
        if len(out) != len(self.joints):
            cut = sorted(set(self.joints) - {self.child(j) for j in out})
            raise self.error(f"link[{cut[0]}]", "expected the joints to form a tree (they form a loop)")
        return out

    @staticmethod
    def child(joint: ET.Element) -> str:
        return joint.find("child").get("link")

    # -- numbers ------------------------------------------------------------------------------------

    def numbers(self, el: ET.Element | None, attr: str, n: int, where: str, default=None) -> tuple:
        """`n` finite numbers from an attribute (`default` where it or its element is absent)."""
        text = None if el is None else el.get(attr)
        if text is None:
            if default is None:
                raise self.error(f"{where}/{attr}", f"expected {n} number(s)")
            return default
        try:
            values = tuple(float(v) for v in text.split())
        except ValueError:
            values = ()
        if len(values) != n or not all(math.isfinite(v) for v in values):
            raise self.error(f"{where}/{attr}", f"expected {n} finite number(s), got '{text}'")
        return values

    def number(self, el: ET.Element | None, attr: str, where: str, default=None, low=None) -> float:
        v = self.numbers(el, attr, 1, where, None if default is None else (default,))[0]
        if low is not None and v < low:
            raise self.error(f"{where}/{attr}", f"expected a number >= {low}, got {v}")
        return v

    def origin(self, parent: ET.Element, where: str) -> tuple[tuple, tuple]:
        """The xyz and rpy of an element's <origin> (zero without one)."""
        el, here = parent.find("origin"), f"{where}/origin"
        return self.numbers(el, "xyz", 3, here, (0.0,) * 3), self.numbers(el, "rpy", 3, here, (0.0,) * 3)

    # -- joints -------------------------------------------------------------------------------------

    def joint(self, joint: ET.Element) -> Joint:
        where = f"joint[{joint.get('name')}]"
        kind = joint.get("type")
        if kind not in JOINT_TYPES:
            raise self.error(f"{where}/type", f"{SUPPORTED}, got '{kind}'")
        if joint.find("mimic") is not None:
            raise self.error(f"{where}/mimic", "expected independent joints: mimic joints are not supported")
        xyz, rpy = self.origin(joint, where)
        if kind == "fixed":
            return Joint(type="weld", origin=xyz, rpy=rpy)
        axis = self.numbers(joint.find("axis"), "xyz", 3, f"{where}/axis", (1.0, 0.0, 0.0))
        if math.hypot(*axis) < 1e-9:
            raise self.error(f"{where}/axis/xyz", "expected a non-zero axis")
        dyn, here = joint.find("dynamics"), f"{where}/dynamics"
        lower, upper = self.limits(joint, where) if kind != "continuous" else (None, None)
        return Joint(
            type=JOINT_TYPES[kind],
            origin=xyz,
            rpy=rpy,
            axis=axis,
            lower=lower,
            upper=upper,
            damping=self.number(dyn, "damping", here, 0.0, low=0.0),
            friction=self.number(dyn, "friction", here, 0.0, low=0.0),
        )

    def limits(self, joint: ET.Element, where: str) -> tuple[float, float]:
        """A revolute or prismatic joint's <limit lower upper> (URDF's defaults 0), lower < upper."""
        el = joint.find("limit")
        if el is None:
            raise self.error(f"{where}/limit", f"a {joint.get('type')} joint needs <limit lower upper>")
        lower, upper = (self.number(el, a, f"{where}/limit", 0.0) for a in ("lower", "upper"))
        if lower >= upper:
            raise self.error(f"{where}/limit", f"expected lower < upper, got lower={lower}, upper={upper}")
        return lower, upper

    def coordinate(self, joint: ET.Element) -> list[Coordinate]:
        """The joint's DOF by its name (none for a fixed joint)."""
        j = self.joint(joint)
        if j.dofs == 0:
            return []
        return [
            Coordinate(
                name=joint.get("name"),
                bone=self.child(joint),
                motion="translational" if j.type == "prismatic" else "rotational",
                range=None if j.lower is None else (j.lower, j.upper),
            )
        ]

    # -- links --------------------------------------------------------------------------------------

    def bone(self, joint: ET.Element) -> Bone:
        return self.bone_of(self.child(joint), joint.find("parent").get("link"), self.joint(joint))

    def bone_of(self, name: str, parent: str, joint: Joint) -> Bone:
        where = f"link[{name}]"
        mass, com, inertia = self.inertial(self.links[name], where)
        ends = [np.array(self.origin(j, f"joint[{j.get('name')}]")[0]) for j in self.children[name]]
        shape = None if mass == 0 else self.shape(self.links[name], where, ends or [2 * np.array(com)])
        try:
            return Bone(
                name=name, parent=parent, joint=joint, mass=mass, com=com, inertia=inertia, shape=shape
            )
        except ValidationError as e:
            raise self.error(where, e.errors()[0]["msg"].replace("Value error, ", "")) from None

    def inertial(self, link: ET.Element, where: str) -> tuple[float, tuple, tuple | None]:
        """Mass, com and inertia (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) about the com in the link frame; a
        link without <inertial> or of mass 0 is massless (its inertia, if any, dropped)."""
        el = link.find("inertial")
        if el is None:
            return 0.0, (0.0, 0.0, 0.0), None
        here = f"{where}/inertial"
        mass = self.number(el.find("mass"), "value", f"{here}/mass", low=0.0)
        xyz, rpy = self.origin(el, here)
        if mass == 0:
            return 0.0, xyz, None
        i = el.find("inertia")
        if i is None:
            raise self.error(f"{here}/inertia", "expected <inertia ixx ixy ixz iyy iyz izz>")
        xx, xy, xz, yy, yz, zz = (
            self.number(i, a, f"{here}/inertia") for a in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
        )
        return mass, xyz, rotated_inertia(rpy_matrix(rpy), (xx, yy, zz, xy, xz, yz))

    def shape(self, link: ET.Element, where: str, ends: list[np.ndarray]) -> Shape:
        """The first collision geometry (else visual) as a shape; a mesh, or none, as a capsule to `ends`."""
        for kind in ("collision", "visual"):
            for k, el in enumerate(link.findall(kind)):
                geometry = el.find("geometry")
                if geometry is not None and len(geometry):
                    return self.geometry(el, geometry[0], f"{where}/{kind}[{k}]", ends)
        return capsule_to(ends)

    def geometry(self, el: ET.Element, g: ET.Element, where: str, ends: list[np.ndarray]) -> Shape:
        xyz, rpy = self.origin(el, where)
        R, here = rpy_matrix(rpy), f"{where}/geometry/{g.tag}"
        if g.tag == "sphere":
            return Shape(type="sphere", radius=self.positive(g, "radius", here), center=xyz)
        if g.tag == "cylinder":  # along its frame's z: only that axis matters, a cylinder is round
            radius, length = (self.positive(g, a, here) for a in ("radius", "length"))
            return Shape(type="cylinder", radius=radius, length=length, axis=axis_name(R[:, 2]), center=xyz)
        if g.tag == "box":
            size = self.numbers(g, "size", 3, here)
            if min(size) <= 0:
                raise self.error(f"{here}/size", f"expected three positive numbers, got {size}")
            return self.box(np.array(size), R, xyz)
        return capsule_to(ends)  # a mesh (or what URDF does not define): from the origin to the children

    def box(self, size: np.ndarray, R: np.ndarray, center: tuple) -> Shape:
        """A box in the link's axes; a shape has no rotation, so a box turned off them becomes a
        capsule along its longest edge, as thick as its larger other edge."""
        if signed_permutation(R):
            return Shape(type="box", size=tuple(float(v) for v in np.abs(R) @ size), center=center)
        k = int(np.argmax(size))
        radius = float(max(np.delete(size, k))) / 2
        return Shape(
            type="capsule", radius=radius, length=float(size[k]), axis=axis_name(R[:, k]), center=center
        )

    def positive(self, el: ET.Element, attr: str, where: str) -> float:
        v = self.number(el, attr, where)
        if v <= 0:
            raise self.error(f"{where}/{attr}", f"expected a positive number, got {v}")
        return v

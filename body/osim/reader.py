"""Read an OpenSim model file (XML; 3.x rewritten first by body.osim.legacy) into body.osim.types:
one pass to learn every frame's and coordinate's component path, one to read the objects and resolve
the sockets that name them.

OpenSim omits a property at its default value, so each default here is OpenSim's own. A socket path
is absolute (`/bodyset/arm`) or relative to the component that owns the socket (a joint's
`arm_offset` is its own frame; an offset frame's `..` is the body that holds it)."""

from __future__ import annotations

import dataclasses
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import body.osim.legacy as legacy
import body.osim.types as t
from common.errors import InputError

#: Joint classes other than CustomJoint -> the motion types of their coordinates, in order
JOINT_MOTIONS = {
    "WeldJoint": (),
    "PinJoint": ("rotational",),
    "SliderJoint": ("translational",),
    "UniversalJoint": ("rotational", "rotational"),
    "BallJoint": ("rotational",) * 3,
    "GimbalJoint": ("rotational",) * 3,
    "PlanarJoint": ("rotational", "translational", "translational"),
    "FreeJoint": ("rotational",) * 3 + ("translational",) * 3,
}
JOINTS = (*JOINT_MOTIONS, "CustomJoint")
AXES = ("rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3")
AXIS_DEFAULTS = dict(zip(AXES, ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)) * 2))
FUNCTIONS = (
    "Constant",
    "LinearFunction",
    "SimmSpline",
    "NaturalCubicSpline",
    "PiecewiseLinearFunction",
    "PolynomialFunction",
    "MultiplierFunction",
)
WRAPS = ("WrapCylinder", "WrapSphere", "WrapEllipsoid")
QUADRANTS = {"all", "All", "ALL"} | {f"{s}{a}" for s in ("", "+", "-") for a in "xyzXYZ"}
POINTS = ("PathPoint", "ConditionalPathPoint", "MovingPathPoint")
#: Muscle classes -> the curves they use (force-length, force-velocity, tendon)
CURVES = {
    "Thelen2003Muscle": "Thelen's curves (Thelen 2003)",
    "Thelen2003Muscle_Deprecated": "Thelen's curves (Thelen 2003)",
    "Millard2012EquilibriumMuscle": "Millard's quintic Bezier curves (Millard et al. 2013)",
    "Millard2012AccelerationMuscle": "Millard's quintic Bezier curves (Millard et al. 2013)",
    "DeGrooteFregly2016Muscle": "De Groote-Fregly's curves (De Groote et al. 2016)",
    "Schutte1993Muscle_Deprecated": "Schutte's tabulated curves (Schutte 1993)",
    "Delp1990Muscle_Deprecated": "Delp's tabulated curves (Delp 1990)",
    "RigidTendonMuscle": "tabulated spline curves (its own properties) and a rigid tendon",
}
#: The elements of a Model the reader reads, or knows to hold nothing the platform uses
KNOWN = {
    "Ground",
    "gravity",
    "credits",
    "publications",
    "length_units",
    "force_units",
    "BodySet",
    "JointSet",
    "ConstraintSet",
    "ForceSet",
    "ControllerSet",
    "MarkerSet",
    "ContactGeometrySet",
    "ProbeSet",
    "ComponentSet",
    "components",
    "defaults",
    "assembly_accuracy",
    "ModelVisualPreferences",
    "validatedFromVersion",
}


#: Old class names OpenSim still reads, -> its current ones
RENAMED = {
    "Schutte1993Muscle": "Schutte1993Muscle_Deprecated",
    "Delp1990Muscle": "Delp1990Muscle_Deprecated",
    "MusclePoint": "PathPoint",
    "MuscleViaPoint": "ConditionalPathPoint",
    "MovingMusclePoint": "MovingPathPoint",
    "MuscleWrap": "PathWrap",
}


def read_osim(path: Path | str) -> t.OsimModel:
    """Read an OpenSim model file; bad input raises a one-line `InputError` naming file and element."""
    return _Reader(Path(path)).read()


def _norm(path: str) -> str:
    out: list[str] = []
    for part in path.split("/"):
        if part in ("", "."):
            continue
        if part == "..":
            if out:
                out.pop()
        else:
            out.append(part)
    return "/" + "/".join(out)


def _objects(el: ET.Element | None) -> list[ET.Element]:
    """The members of a Set (its <objects>) or of a list property."""
    if el is None:
        return []
    objs = el.find("objects")
    return list(objs if objs is not None else el)


def _label(el: ET.Element) -> str:
    return f"{el.tag}[{el.get('name', '')}]"


class _Reader:
    def __init__(self, file: Path):
        self.file = file
        self.dropped: list[t.Dropped] = []
        self.frame_paths: set[str] = set()
        self.coord_paths: dict[str, str] = {}  # absolute path -> coordinate name
        self.frames: dict[str, t.Body | t.Ground | t.PhysicalOffsetFrame] = {}
        self.dropped_wraps: set[str] = set()
        self.unread: dict[str, str] = {}  # path -> class of the components not read

    def error(self, where: str, expected: str) -> InputError:
        return InputError(self.file, where, expected)

    def drop(self, where: str, why: str) -> None:
        self.dropped.append(t.Dropped(where, why))

    # -- values -------------------------------------------------------------------------------------

    def text(self, el: ET.Element, tag: str, where: str, default: str | None = None) -> str:
        child = el.find(tag)
        if child is None:
            if default is None:
                raise self.error(f"{where}/{tag}", "required element is missing")
            return default
        return (child.text or "").strip()

    def floats(self, el, tag, where, default=None, n: int | None = None) -> tuple[float, ...]:
        child = el.find(tag)
        if child is None:
            if default is None:
                raise self.error(f"{where}/{tag}", "required element is missing")
            return tuple(default)
        words = (child.text or "").split()
        try:
            vals = tuple(float(w) for w in words)
        except ValueError:
            raise self.error(
                f"{where}/{tag}", f"expected numbers, got {(child.text or '').strip()!r}"
            ) from None
        if not all(math.isfinite(v) for v in vals):
            raise self.error(f"{where}/{tag}", f"expected finite numbers, got {(child.text or '').strip()!r}")
        if n is not None and len(vals) != n:
            raise self.error(f"{where}/{tag}", f"expected {n} numbers, got {len(vals)}")
        return vals

    def number(self, el, tag, where, default=None) -> float:
        return self.floats(el, tag, where, None if default is None else (default,), 1)[0]

    def flag(self, el, tag, where, default: bool) -> bool:
        word = self.text(el, tag, where, "true" if default else "false").lower()
        if word not in ("true", "false", "1", "0"):
            raise self.error(f"{where}/{tag}", f"expected true or false, got {word!r}")
        return word in ("true", "1")

    def names(self, el, tag) -> tuple[str, ...]:
        child = el.find(tag)
        return tuple((child.text or "").split()) if child is not None else ()

    # -- sockets ------------------------------------------------------------------------------------

    def resolve(self, path: str, owner: str, where: str, kind: str) -> str:
        """The absolute path of the frame or coordinate a socket names."""
        known = self.frame_paths if kind == "frame" else self.coord_paths
        what = "a frame (the ground, a body or an offset frame)" if kind == "frame" else "a coordinate"
        if not path:
            raise self.error(where, f"expected the path of {what}, got none")
        full = _norm(path if path.startswith("/") else f"{owner}/{path}")
        if full in known:
            return full
        hits = [p for p in known if p.rsplit("/", 1)[-1] == path]  # a bare name, as 3.x files give
        if "/" not in path and len(hits) == 1:
            return hits[0]
        if full in self.unread:
            raise self.error(
                where, f"expected the path of {what}, got {path!r}: a {self.unread[full]}, not read"
            )
        raise self.error(where, f"expected the path of {what} in the model, got {path!r}: no such component")

    # -- functions ----------------------------------------------------------------------------------

    def function_element(self, el: ET.Element, prop: str) -> ET.Element | None:
        """A Function-valued property: `<prop><Class>..</Class></prop>` or `<Class name="prop">`."""
        child = el.find(prop)
        if child is not None:
            inner = list(child)
            return inner[0] if inner else None
        for c in el:
            if c.get("name") == prop:
                return c
        return None

    def function(self, el: ET.Element | None, where: str, default: t.Function | None = None) -> t.Function:
        if el is None:
            if default is None:
                raise self.error(where, f"expected a function ({', '.join(FUNCTIONS)})")
            return default
        kind = el.tag if el.tag != "natCubicSpline" else "NaturalCubicSpline"
        if kind == "Constant":
            return t.Constant(self.number(el, "value", where, 0.0))
        if kind == "LinearFunction":
            return t.LinearFunction(self.floats(el, "coefficients", where, (1.0, 0.0), 2))
        if kind in ("SimmSpline", "NaturalCubicSpline", "PiecewiseLinearFunction"):
            x, y = self.floats(el, "x", where, ()), self.floats(el, "y", where, ())
            if len(x) != len(y):
                raise self.error(f"{where}/y", f"expected as many y as x ({len(x)}), got {len(y)}")
            if any(b <= a for a, b in zip(x, x[1:])):
                raise self.error(f"{where}/x", "expected increasing x")
            return getattr(t, kind)(x, y)
        if kind == "PolynomialFunction":
            return t.PolynomialFunction(self.floats(el, "coefficients", where, (1.0,)))
        if kind == "MultiplierFunction":
            inner = self.function(self.function_element(el, "function"), f"{where}/function")
            return t.MultiplierFunction(inner, self.number(el, "scale", where, 1.0))
        raise self.error(where, f"expected one of {', '.join(FUNCTIONS)}, got {kind}")

    # -- the document -------------------------------------------------------------------------------

    def read(self) -> t.OsimModel:
        if not self.file.is_file():
            raise self.error(
                "", "file not found" if not self.file.exists() else "expected a file, got a directory"
            )
        try:
            # OpenSim writes nested class names as tags (`HuntCrossleyForce::ContactParametersSet`)
            data = re.sub(rb"<(/?[A-Za-z_][\w.]*)::", rb"<\1__", self.file.read_bytes())
            root = ET.fromstring(data)
            for el in root.iter():
                el.tag = RENAMED.get(el.tag, el.tag)
        except ET.ParseError as e:
            line, col = e.position
            msg = re.sub(r": line \d+, column \d+$", "", e.msg)
            raise self.error(f"line {line}, column {col + 1}", f"expected OpenSim model XML: {msg}") from None
        except OSError as e:
            raise self.error("", f"cannot read the file: {e.strerror}") from None
        except (UnicodeDecodeError, ValueError) as e:
            raise self.error("", f"expected OpenSim model XML: {e}") from None
        if root.tag != "OpenSimDocument":
            raise self.error(root.tag, "expected an OpenSim model file (<OpenSimDocument Version=...>)")
        word = root.get("Version", "")
        if not word.isdigit():
            raise self.error("OpenSimDocument", f"expected a Version number, got {word!r}")
        version = int(word)
        model = root.find("Model")
        if model is None:
            kinds = ", ".join(sorted({c.tag for c in root})) or "nothing"
            raise self.error("OpenSimDocument", f"expected a Model, got {kinds}")
        if version < 30000:
            raise self.error(
                "OpenSimDocument",
                f"expected an OpenSim 3.x or 4.x model (Version 30000 or later), got Version {version}: "
                "open it in OpenSim 4 and save it to convert it",
            )
        if 30500 <= version < 40000:
            raise self.error(
                "OpenSimDocument",
                f"expected an OpenSim 3.x or 4.x model, got Version {version} (a pre-release of OpenSim 4): "
                "open it in OpenSim 4 and save it to convert it",
            )
        if version < 40000:
            legacy.upgrade(model)
        return self.model(model, version)

    def index_frames(self, owner: ET.Element, base: str, prop: str = "components") -> None:
        for el in _objects(owner.find(prop)):
            if el.tag == "PhysicalOffsetFrame":
                path = f"{base}/{el.get('name', '')}"
                self.frame_paths.add(path)
                self.index_frames(el, path)

    def index(self, model: ET.Element, ground: str) -> None:
        """Every frame's and coordinate's absolute path, before any socket is resolved."""
        self.frame_paths.add(f"/{ground}")
        self.index_frames(model, "")
        self.index_frames(model, "/componentset", "ComponentSet")
        for b in _objects(model.find("BodySet")):
            self.frame_paths.add(f"/bodyset/{b.get('name', '')}")
            self.index_frames(b, f"/bodyset/{b.get('name', '')}")
        for j in _objects(model.find("JointSet")):
            base = f"/jointset/{j.get('name', '')}"
            self.index_frames(j, base, "frames")
            names = [el.get("name", "") for el in _objects(j.find("coordinates"))]
            for axis in j.iter("TransformAxis"):
                names += (axis.findtext("coordinates") or "").split()
            for n in names:
                self.coord_paths[f"{base}/{n}"] = n

    @staticmethod
    def name_components(model: ET.Element) -> None:
        """OpenSim's names for unnamed objects (the class name in lower case) and for a repeated
        name among a component's subcomponents (`name_0`, `name_1`, ...), written into the tree."""

        def unique(elements: list[ET.Element]) -> None:
            names: set[str] = set()
            for el in elements:
                name = el.get("name") or el.tag.lower()
                new, count = name, 0
                while new in names:
                    new, count = f"{name}_{count}", count + 1
                names.add(new)
                el.set("name", new)

        for tag in ("BodySet", "JointSet", "ConstraintSet", "ForceSet"):
            unique(_objects(model.find(tag)))
        for path in model.iter("GeometryPath"):
            unique(_objects(path.find("PathPointSet")) + _objects(path.find("PathWrapSet")))

    def model(self, el: ET.Element, version: int) -> t.OsimModel:
        self.name_components(el)
        g = el.find("Ground")
        ground_name = g.get("name", "ground") if g is not None else "ground"
        self.index(el, ground_name)
        ground = t.Ground(ground_name)
        if g is not None:
            geometry = self.geometry(g, "Ground")
            ground = t.Ground(ground_name, geometry, self.wrap_objects(g, "Ground"))
        self.frames[ground.path] = ground
        bodies = tuple(self.body(b) for b in _objects(el.find("BodySet")))
        for b in bodies:
            self.frames[b.path] = b
        self.components(el, "", "")
        self.components(el, "/componentset", "", "ComponentSet")
        for b in _objects(el.find("BodySet")):
            self.components(b, f"/bodyset/{b.get('name', '')}", f"BodySet/{_label(b)}/")
        joints = tuple(self.joint(j) for j in _objects(el.find("JointSet")))
        self.check_frames()
        coords = {c.name for j in joints for c in j.coordinates}
        constraints = tuple(
            c for c in (self.constraint(c, coords) for c in _objects(el.find("ConstraintSet"))) if c
        )
        forces = [self.force(f, coords) for f in _objects(el.find("ForceSet"))]
        muscles = tuple(f for f in forces if isinstance(f, t.Muscle))
        limit_forces = tuple(f for f in forces if isinstance(f, t.CoordinateLimitForce))
        wraps = {w.name for f in self.frames.values() for w in f.wrap_objects}
        muscles = tuple(self.check_wraps(m, wraps) for m in muscles)
        for tag, what in (
            ("ControllerSet", "a controller"),
            ("MarkerSet", "a marker"),
            ("ContactGeometrySet", "contact geometry"),
            ("ProbeSet", "a probe"),
        ):
            for c in _objects(el.find(tag)):
                self.drop(f"{tag}/{_label(c)}", f"{what} (the platform runs without it)")
        for c in el:
            if c.tag not in KNOWN:
                self.drop(c.tag, "not read")
        length_units = self.text(el, "length_units", "Model", "meters")
        force_units = self.text(el, "force_units", "Model", "N")
        return t.OsimModel(
            file=str(self.file),
            version=version,
            name=el.get("name", ""),
            gravity=self.floats(el, "gravity", "Model", (0.0, -9.80665, 0.0), 3),
            credits=" ".join(self.text(el, "credits", "Model", "").split()),
            publications=" ".join(self.text(el, "publications", "Model", "").split()),
            length_units=length_units,
            force_units=force_units,
            ground=ground,
            bodies=bodies,
            joints=joints,
            constraints=constraints,
            muscles=muscles,
            limit_forces=limit_forces,
            frames=dict(self.frames),
            dropped=tuple(self.dropped),
        )

    # -- bodies -------------------------------------------------------------------------------------

    def geometry(self, el: ET.Element, where: str) -> tuple[str, ...]:
        """File names (or shape classes) of a frame's attached geometry, which only displays it."""
        out = []
        for g in _objects(el.find("attached_geometry")):
            out.append(self.text(g, "mesh_file", where, "") if g.tag == "Mesh" else g.tag)
        if out:
            self.drop(f"{where}/attached_geometry", f"display geometry {', '.join(out)} (not needed)")
        return tuple(out)

    def wrap_objects(self, el: ET.Element, where: str) -> tuple[t.WrapObject, ...]:
        out = []
        for w in _objects(el.find("WrapObjectSet")):
            here = f"{where}/WrapObjectSet/{_label(w)}"
            if w.tag not in WRAPS:
                self.dropped_wraps.add(w.get("name", ""))
                self.drop(here, f"the platform wraps over {', '.join(WRAPS)} only")
                continue
            quadrant = self.text(w, "quadrant", here, "all")
            if quadrant == "Unassigned":
                quadrant = "all"
            if quadrant not in QUADRANTS:
                raise self.error(f"{here}/quadrant", f"expected all, x, -x, y, -y, z or -z, got {quadrant!r}")
            common = dict(
                name=w.get("name", ""),
                xyz_body_rotation=self.floats(w, "xyz_body_rotation", here, (0.0,) * 3, 3),
                translation=self.floats(w, "translation", here, (0.0,) * 3, 3),
                quadrant=quadrant,
                active=self.flag(w, "active", here, True),
            )
            if w.tag == "WrapCylinder":
                obj = t.WrapCylinder(
                    **common,
                    radius=self.number(w, "radius", here, 1.0),
                    length=self.number(w, "length", here, 1.0),
                )
            elif w.tag == "WrapSphere":
                obj = t.WrapSphere(**common, radius=self.number(w, "radius", here, 0.05))
            else:
                obj = t.WrapEllipsoid(**common, dimensions=self.floats(w, "dimensions", here, (0.05,) * 3, 3))
            sizes = [
                getattr(obj, "radius", 1.0),
                getattr(obj, "length", 1.0),
                *getattr(obj, "dimensions", ()),
            ]
            if min(sizes) <= 0:
                raise self.error(here, f"expected positive sizes, got {', '.join(map(str, sizes))}")
            out.append(obj)
        return tuple(out)

    def body(self, el: ET.Element) -> t.Body:
        if el.tag != "Body":
            raise self.error(f"BodySet/{_label(el)}", f"expected a Body, got {el.tag}")
        where = f"BodySet/{_label(el)}"
        mass = self.number(el, "mass", where)
        if mass < 0:
            raise self.error(f"{where}/mass", f"expected a mass >= 0, got {mass}")
        return t.Body(
            name=el.get("name", ""),
            mass=mass,
            mass_center=self.floats(el, "mass_center", where, (0.0,) * 3, 3),
            inertia=self.floats(el, "inertia", where, (0.0,) * 6, 6),
            geometry=self.geometry(el, where),
            wrap_objects=self.wrap_objects(el, where),
        )

    def offset_frame(self, el: ET.Element, base: str, where: str) -> t.PhysicalOffsetFrame:
        here = f"{where}/{_label(el)}"
        path = f"{base}/{el.get('name', '')}"
        socket = self.text(el, "socket_parent", here)
        f = t.PhysicalOffsetFrame(
            name=el.get("name", ""),
            path=path,
            socket_parent=socket,
            parent=self.resolve(socket, path, f"{here}/socket_parent", "frame"),
            translation=self.floats(el, "translation", here, (0.0,) * 3, 3),
            orientation=self.floats(el, "orientation", here, (0.0,) * 3, 3),
        )
        self.geometry(el, here)
        wraps = self.wrap_objects(el, here)
        if wraps:
            f = dataclasses.replace(f, wrap_objects=wraps)
        self.frames[path] = f
        self.components(el, path, f"{here}/")
        return f

    def components(self, owner: ET.Element, base: str, where: str, prop: str = "components") -> None:
        """The offset frames among a component's subcomponents (any depth); others are dropped."""
        for el in _objects(owner.find(prop)):
            here = f"{where}{prop}/{_label(el)}"
            if el.tag == "PhysicalOffsetFrame":
                self.offset_frame(el, base, f"{where}{prop}")
            elif el.tag == "Body" or el.tag in JOINTS or el.find("GeometryPath") is not None:
                raise self.error(here, f"expected a {el.tag} in its Set (BodySet, JointSet, ForceSet)")
            else:
                self.unread[f"{base}/{el.get('name', '')}"] = el.tag
                self.drop(here, "not read")

    def check_frames(self) -> None:
        for path, f in self.frames.items():
            seen = {path}
            while isinstance(f, t.PhysicalOffsetFrame):
                if f.parent in seen:
                    raise self.error(
                        path, "expected offset frames to end at a body or the ground, got a loop"
                    )
                seen.add(f.parent)
                f = self.frames[f.parent]

    # -- joints -------------------------------------------------------------------------------------

    def joint(self, el: ET.Element) -> t.Joint:
        where = f"JointSet/{_label(el)}"
        if el.tag not in JOINTS:
            raise self.error(where, f"expected one of {', '.join(JOINTS)}, got {el.tag}")
        name = el.get("name", "")
        base = f"/jointset/{name}"
        frames = tuple(self.offset_frame(f, base, f"{where}/frames") for f in _objects(el.find("frames")))
        sp, sc = (self.text(el, s, where) for s in ("socket_parent_frame", "socket_child_frame"))
        parent = self.resolve(sp, base, f"{where}/socket_parent_frame", "frame")
        child = self.resolve(sc, base, f"{where}/socket_child_frame", "frame")
        coord_els = _objects(el.find("coordinates"))
        axes: tuple[t.TransformAxis, ...] = ()
        if el.tag == "CustomJoint":
            axes = self.spatial_transform(el, where)
            order: list[str] = []
            for a in axes:
                order += [c for c in a.coordinates if c not in order]
            by_name = {c.get("name", ""): c for c in coord_els}
            for c in order:  # as OpenSim does, a coordinate the axes name but the joint lacks: defaults
                by_name.setdefault(c, ET.Element("Coordinate", name=c))
            for c in by_name:
                if c not in order:
                    raise self.error(
                        f"{where}/coordinates/Coordinate[{c}]",
                        "expected a transform axis to use this coordinate",
                    )
            coord_els = [by_name[c] for c in order]
            motions = tuple(self.motion_type(c, axes) for c in order)
        else:
            motions = JOINT_MOTIONS[el.tag]
            if len(coord_els) != len(motions):
                raise self.error(
                    f"{where}/coordinates",
                    f"expected {len(motions)} Coordinate for a {el.tag}, got {len(coord_els)}",
                )
        coords = tuple(
            self.coordinate(c, name, m, f"{where}/coordinates") for c, m in zip(coord_els, motions)
        )
        return t.Joint(el.tag, name, sp, sc, parent, child, frames, coords, axes)

    def spatial_transform(self, el: ET.Element, where: str) -> tuple[t.TransformAxis, ...]:
        st = el.find("SpatialTransform")
        if st is None:
            raise self.error(f"{where}/SpatialTransform", "required element is missing")
        given = {a.get("name", ""): a for a in st if a.tag == "TransformAxis"}
        for n in given:
            if n not in AXES:
                raise self.error(
                    f"{where}/SpatialTransform/TransformAxis[{n}]", f"expected one of {', '.join(AXES)}"
                )
        out = []
        for n in AXES:
            here = f"{where}/SpatialTransform/{n}"
            a = given.get(n)
            if a is None:
                out.append(t.TransformAxis(n, (), AXIS_DEFAULTS[n], t.Constant(0.0)))
                continue
            axis = self.floats(a, "axis", here, AXIS_DEFAULTS[n], 3)
            if math.hypot(*axis) < 1e-12:
                raise self.error(f"{here}/axis", "expected a non-zero axis")
            fn = self.function(self.function_element(a, "function"), f"{here}/function", t.Constant(0.0))
            out.append(t.TransformAxis(n, self.names(a, "coordinates"), axis, fn))
        return tuple(out)

    @staticmethod
    def motion_type(coord: str, axes: tuple[t.TransformAxis, ...]) -> str:
        """OpenSim's rule: rotational (translational) if some rotation (translation) axis is a
        linear function of slope +-1 of the coordinate; else coupled."""
        mt = "undefined"
        for i, a in enumerate(axes):
            if coord not in a.coordinates:
                continue
            f = a.function
            if isinstance(f, t.LinearFunction) and abs(f.slope) == 1.0:
                mt = "rotational" if i < 3 else "translational"
            elif mt == "undefined":
                mt = "coupled"
        return mt

    def coordinate(self, el: ET.Element, joint: str, motion: str, where: str) -> t.Coordinate:
        here = f"{where}/{_label(el)}"
        lo, hi = self.floats(el, "range", here, (-10.0, 10.0), 2)
        if lo > hi:
            raise self.error(f"{here}/range", f"expected min <= max, got {lo} {hi}")
        fn = self.function_element(el, "prescribed_function")
        return t.Coordinate(
            name=el.get("name", ""),
            joint=joint,
            motion_type=motion,
            default_value=self.number(el, "default_value", here, 0.0),
            default_speed_value=self.number(el, "default_speed_value", here, 0.0),
            range=(lo, hi),
            clamped=self.flag(el, "clamped", here, False),
            locked=self.flag(el, "locked", here, False),
            prescribed=self.flag(el, "prescribed", here, False),
            prescribed_function=None if fn is None else self.function(fn, f"{here}/prescribed_function"),
        )

    def constraint(self, el: ET.Element, coords: set[str]) -> t.CoordinateCouplerConstraint | None:
        where = f"ConstraintSet/{_label(el)}"
        if el.tag != "CoordinateCouplerConstraint":
            self.drop(where, "the platform keeps CoordinateCouplerConstraint only")
            return None
        indep = self.names(el, "independent_coordinate_names")
        dep = self.text(el, "dependent_coordinate_name", where, "")
        for n, tag in [(n, "independent_coordinate_names") for n in indep] + [
            (dep, "dependent_coordinate_name")
        ]:
            if n not in coords:
                raise self.error(
                    f"{where}/{tag}", f"expected the name of a coordinate in the model, got {n!r}"
                )
        if not indep:
            raise self.error(f"{where}/independent_coordinate_names", "expected at least one coordinate name")
        fn = self.function(
            self.function_element(el, "coupled_coordinates_function"), f"{where}/coupled_coordinates_function"
        )
        return t.CoordinateCouplerConstraint(
            name=el.get("name", ""),
            independent_coordinate_names=indep,
            dependent_coordinate_name=dep,
            coupled_coordinates_function=fn,
            scale_factor=self.number(el, "scale_factor", where, 1.0),
            enforced=self.flag(el, "isEnforced", where, True),
        )

    # -- muscles ------------------------------------------------------------------------------------

    def force(self, el: ET.Element, coords: set[str]) -> t.Muscle | t.CoordinateLimitForce | None:
        where = f"ForceSet/{_label(el)}"
        if el.tag == "CoordinateLimitForce":
            return self.limit_force(el, where, coords)
        is_muscle = el.tag in CURVES or (
            el.find("max_isometric_force") is not None and el.find("optimal_fiber_length") is not None
        )
        if not is_muscle:
            self.drop(where, "not a muscle")
            return None
        path = el.find("GeometryPath")
        if path is None:
            other = next((c.tag for c in el if c.tag.endswith("Path")), "none")
            raise self.error(f"{where}/path", f"expected a GeometryPath, got {other}")
        return t.Muscle(
            type=el.tag,
            name=el.get("name", ""),
            path=self.geometry_path(path, f"{where}/GeometryPath", f"/forceset/{el.get('name', '')}"),
            max_isometric_force=self.number(el, "max_isometric_force", where, 1000.0),
            optimal_fiber_length=self.number(el, "optimal_fiber_length", where, 0.1),
            tendon_slack_length=self.number(el, "tendon_slack_length", where, 0.2),
            pennation_angle_at_optimal=self.number(el, "pennation_angle_at_optimal", where, 0.0),
            max_contraction_velocity=self.number(el, "max_contraction_velocity", where, 10.0),
            applies_force=self.flag(el, "appliesForce", where, True),
        )

    def limit_force(self, el: ET.Element, where: str, coords: set[str]) -> t.CoordinateLimitForce:
        name = self.text(el, "coordinate", where, "UNASSIGNED")
        if name not in coords:
            raise self.error(f"{where}/coordinate", f"expected a coordinate of the model, got {name!r}")
        defaults = t.CoordinateLimitForce("", "")
        return t.CoordinateLimitForce(
            name=el.get("name", ""),
            coordinate=name,
            **{k: self.number(el, k, where, getattr(defaults, k)) for k in t.CoordinateLimitForce.NUMBERS},
            applies_force=self.flag(el, "appliesForce", where, True),
        )

    def geometry_path(self, el: ET.Element, where: str, owner: str) -> t.GeometryPath:
        """A muscle's path; `owner`: the muscle's component path."""
        base = f"{owner}/{el.get('name', 'path')}"
        points = []
        for p in _objects(el.find("PathPointSet")):
            here = f"{where}/PathPointSet/{_label(p)}"
            if p.tag not in POINTS:
                raise self.error(here, f"expected one of {', '.join(POINTS)}, got {p.tag}")
            socket = self.text(p, "socket_parent_frame", here)
            owner = f"{base}/{p.get('name', '')}"
            frame = self.resolve(socket, owner, f"{here}/socket_parent_frame", "frame")
            name = p.get("name", "")
            if p.tag == "MovingPathPoint":
                kw = {}
                for ax in "xyz":
                    fn = self.function_element(p, f"{ax}_location")
                    kw[f"{ax}_location"] = self.function(fn, f"{here}/{ax}_location", t.Constant(0.0))
                    s = self.text(p, f"socket_{ax}_coordinate", here, "")
                    kw[f"{ax}_coordinate"] = (
                        self.resolve(s, owner, f"{here}/socket_{ax}_coordinate", "coordinate") if s else ""
                    )
                points.append(t.MovingPathPoint(name, socket, frame, **kw))
                continue
            loc = self.floats(p, "location", here, (0.0,) * 3, 3)
            if p.tag == "PathPoint":
                points.append(t.PathPoint(name, socket, frame, loc))
                continue
            s = self.text(p, "socket_coordinate", here)
            lo, hi = self.floats(p, "range", here, (0.0, 0.0), 2)
            coord = self.resolve(s, owner, f"{here}/socket_coordinate", "coordinate")
            points.append(t.ConditionalPathPoint(name, socket, frame, loc, s, coord, (lo, hi)))
        if len(points) < 2:
            raise self.error(f"{where}/PathPointSet", f"expected at least 2 path points, got {len(points)}")
        wraps = []
        for w in _objects(el.find("PathWrapSet")):
            here = f"{where}/PathWrapSet/{_label(w)}"
            rng = self.floats(w, "range", here, (-1.0, -1.0), 2)
            if any(v != int(v) for v in rng):
                raise self.error(f"{here}/range", f"expected two path point numbers, got {rng}")
            method = self.text(w, "method", here, "hybrid")
            if method not in ("hybrid", "midpoint", "axial"):
                raise self.error(f"{here}/method", f"expected hybrid, midpoint or axial, got {method!r}")
            wraps.append(
                t.PathWrap(
                    w.get("name", ""), self.text(w, "wrap_object", here), method, (int(rng[0]), int(rng[1]))
                )
            )
        return t.GeometryPath(tuple(points), tuple(wraps))

    def check_wraps(self, m: t.Muscle, names: set[str]) -> t.Muscle:
        keep = []
        for w in m.path.wraps:
            here = f"ForceSet/{m.type}[{m.name}]/GeometryPath/PathWrapSet/PathWrap[{w.name}]/wrap_object"
            if w.wrap_object in self.dropped_wraps:
                self.drop(here, f"wraps over the dropped {w.wrap_object!r}")
            elif w.wrap_object not in names:
                raise self.error(
                    here, f"expected the name of a wrap object in the model, got {w.wrap_object!r}"
                )
            else:
                keep.append(w)
        if len(keep) == len(m.path.wraps):
            return m
        return dataclasses.replace(m, path=t.GeometryPath(m.path.points, tuple(keep)))

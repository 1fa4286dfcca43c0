"""The body model file: bones, joints, shapes and muscle paths, as data (YAML), checked on load.

Frames: each bone's frame sits at its parent joint; `joint.origin`/`joint.rpy` place that joint
in the parent's frame (the world for `parent: world`). `com` and path points are in the bone's
own frame. SI units throughout (m, kg, rad, N m s/rad).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator, field_validator

from cosim import yamlio

Finite = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNeg = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Vec3 = tuple[Finite, Finite, Finite]


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Shape(Strict):
    """Collision and visual geometry, centred at `center`, long axis along `axis` (capsule, cylinder)."""

    type: Literal["capsule", "cylinder", "sphere", "box"]
    radius: Positive | None = None
    length: Positive | None = None
    size: tuple[Positive, Positive, Positive] | None = None
    axis: Literal["x", "y", "z"] = "z"
    center: Vec3 = (0.0, 0.0, 0.0)

    @model_validator(mode="after")
    def _dims(self):
        need = {"capsule": ("radius", "length"), "cylinder": ("radius", "length"),
                "sphere": ("radius",), "box": ("size",)}[self.type]
        for f in need:
            if getattr(self, f) is None:
                raise ValueError(f"a {self.type} needs '{f}'")
        return self


class Joint(Strict):
    type: Literal["weld", "revolute", "ball"]
    origin: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)
    axis: Vec3 | None = None
    lower: Finite | None = None
    upper: Finite | None = None
    q0: tuple[Finite, ...] | Finite = 0.0
    stiffness: NonNeg = 0.0
    damping: NonNeg = 0.0
    friction: NonNeg = 0.0

    @model_validator(mode="after")
    def _axis(self):
        if self.type == "revolute":
            if self.axis is None:
                raise ValueError("a revolute joint needs 'axis'")
            if math.hypot(*self.axis) < 1e-9:
                raise ValueError("expected a non-zero axis")
        if self.lower is not None and self.upper is not None and self.lower >= self.upper:
            raise ValueError(f"expected lower < upper, got lower={self.lower}, upper={self.upper}")
        return self

    @property
    def dofs(self) -> int:
        return {"weld": 0, "revolute": 1, "ball": 3}[self.type]


class Bone(Strict):
    name: str = Field(min_length=1)
    parent: str = Field(min_length=1)
    joint: Joint
    mass: Positive
    com: Vec3 = (0.0, 0.0, 0.0)
    inertia: tuple[Positive, Positive, Positive] | None = None  # principal moments about the com
    shape: Shape
    collide: bool = False
    color: tuple[int, int, int] = (200, 190, 170)

    def moments(self) -> tuple[float, float, float]:
        """Principal moments: given, or those of the shape as a solid of the bone's mass."""
        if self.inertia is not None:
            return self.inertia
        s, m = self.shape, self.mass
        if s.type == "sphere":
            i = 0.4 * m * s.radius**2
            return (i, i, i)
        if s.type == "box":
            x, y, z = s.size
            return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)
        r, length = s.radius, s.length + (4 * s.radius / 3 if s.type == "capsule" else 0.0)
        along, across = 0.5 * m * r * r, m * (3 * r * r + length * length) / 12
        return tuple(along if a == s.axis else across for a in "xyz")


class PathPoint(Strict):
    """A point the cable passes: its origin, a via point (pulley) or its insertion."""

    bone: str = Field(min_length=1)
    at: Vec3


class Muscle(Strict):
    name: str = Field(min_length=1)
    path: list[PathPoint] = Field(min_length=2)


class BodyModel(Strict):
    name: str = Field(min_length=1)
    gravity: Vec3 = (0.0, 0.0, -9.81)
    bones: list[Bone] = Field(min_length=1)
    muscles: list[Muscle] = Field(default_factory=list)

    @field_validator("bones")
    @classmethod
    def _tree(cls, bones: list[Bone]):
        seen: set[str] = set()
        for i, b in enumerate(bones):
            if b.name in seen or b.name == "world":
                raise ValueError(f"bones[{i}].name: duplicate bone name '{b.name}'")
            if b.parent != "world" and b.parent not in seen:
                raise ValueError(f"bones[{i}].parent: expected 'world' or a bone listed before it, got '{b.parent}'")
            seen.add(b.name)
        return bones

    @model_validator(mode="after")
    def _muscles(self):
        names = [b.name for b in self.bones]
        seen: set[str] = set()
        for i, m in enumerate(self.muscles):
            if m.name in seen:
                raise ValueError(f"muscles[{i}].name: duplicate muscle name '{m.name}'")
            seen.add(m.name)
            for k, p in enumerate(m.path):
                if p.bone not in names:
                    raise ValueError(f"muscles[{i}].path[{k}].bone: expected one of the bones, got '{p.bone}'")
        return self

    @property
    def dofs(self) -> int:
        return sum(b.joint.dofs for b in self.bones)

    def bone_index(self, name: str) -> int:
        return [b.name for b in self.bones].index(name)


def load_model(path: Path) -> BodyModel:
    """Read and check a body model file; bad input raises `InputError` naming file and field."""
    return yamlio.load(Path(path), BodyModel)


def rpy_matrix(rpy) -> "np.ndarray":
    """Rotation from roll-pitch-yaw (about fixed x, then y, then z): R = Rz(yaw) Ry(pitch) Rx(roll)."""
    import numpy as np

    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])

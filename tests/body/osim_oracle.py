"""OpenSim's own muscle geometry for a model file, the reference the platform's is compared with:
path lengths (`GeometryPath.getLength`) and moment arms (`computeMomentArm`) at given poses, and a
seeded sampler of poses within the coordinates' ranges.

A pose is a dict of coordinate values by name (radians, metres); coordinates it leaves out keep their
default values, and the dependent coordinate of an enforced CoordinateCouplerConstraint follows its
constraint (dependent = scale_factor * f(independent...)). Free coordinates are those neither locked,
prescribed nor dependent: a pose may set only those, and moment arms are taken about each of them.
Where a path spirals over a WrapCylinder, OpenSim's moment arm and -dL/dq of its own lengths differ a
little (up to 3e-5 m for the shipped upper-limb model's triceps at full elbow flexion).

    result = geometry("model.osim", [{"elbow_flex": 1.2}, {}])
    result["poses"][0]["lengths"]["biceps"], result["poses"][0]["moment_arms"]["biceps"]["elbow_flex"]

Import only after `pytest.importorskip("opensim")`."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import opensim as osim

osim.Logger.removeFileSink()  # no opensim.log in the working directory


class Oracle:
    """One model file loaded into OpenSim, to evaluate at many poses."""

    def __init__(self, path: Path | str):
        self.model = osim.Model(str(path))
        self.state = self.model.initSystem()
        cs = self.model.getCoordinateSet()
        self.coordinates = {cs.get(i).getName(): cs.get(i) for i in range(cs.getSize())}
        self.couplers = []  # (dependent, independents, function, scale), in the file's order
        constraints = self.model.getConstraintSet()
        for i in range(constraints.getSize()):
            c = osim.CoordinateCouplerConstraint.safeDownCast(constraints.get(i))
            if c is None or not c.get_isEnforced():
                continue
            names = c.getIndependentCoordinateNames()
            scale = osim.PropertyHelper.getValueDouble(c.getPropertyByName("scale_factor"))
            indep = tuple(names.get(k) for k in range(names.getSize()))
            self.couplers.append((c.getDependentCoordinateName(), indep, c.getFunction(), scale))
        dependent = {d for d, *_ in self.couplers}
        self.free = [
            n
            for n, c in self.coordinates.items()
            if n not in dependent and not c.getDefaultLocked() and not c.getDefaultIsPrescribed()
        ]
        ms = self.model.getMuscles()
        self.muscles = {ms.get(i).getName(): ms.get(i) for i in range(ms.getSize())}

    def set_pose(self, pose: dict[str, float]) -> dict[str, float]:
        """Put the state in `pose` (realized to positions); returns every coordinate's value."""
        unknown = sorted(set(pose) - set(self.free))
        if unknown:
            raise ValueError(f"not free coordinates of the model: {', '.join(unknown)} (free: {self.free})")
        values = {n: c.getDefaultValue() for n, c in self.coordinates.items()}
        values.update({n: float(v) for n, v in pose.items()})
        for _ in self.couplers:  # enough passes for couplers that depend on one another
            for dep, indep, f, scale in self.couplers:
                values[dep] = scale * f.calcValue(osim.Vector([values[n] for n in indep]))
        for n, c in self.coordinates.items():
            if not c.getDefaultLocked():
                c.setValue(self.state, values[n], False)
        self.model.realizePosition(self.state)
        err = self.state.getQErr()
        worst = max((abs(err.get(i)) for i in range(err.size())), default=0.0)
        if worst > 1e-9:
            raise ValueError(f"the pose violates the model's constraints by {worst:g}")
        return values

    def evaluate(self, poses: list[dict[str, float]], moment_arms: bool = True) -> dict:
        """`{"poses": [{"coordinates": {name: value}, "lengths": {muscle: m},
        "moment_arms": {muscle: {free coordinate: m}}}]}`, one entry per pose, in order."""
        out = []
        for pose in poses:
            values = self.set_pose(pose)
            entry = {
                "coordinates": values,
                "lengths": {n: m.getGeometryPath().getLength(self.state) for n, m in self.muscles.items()},
            }
            if moment_arms:
                entry["moment_arms"] = {
                    n: {c: m.computeMomentArm(self.state, self.coordinates[c]) for c in self.free}
                    for n, m in self.muscles.items()
                }
            out.append(entry)
        return {"poses": out}

    def random_poses(self, n: int, seed: int = 0) -> list[dict[str, float]]:
        """`n` poses, each free coordinate uniform over its range (seeded: the same every call)."""
        rng = np.random.default_rng(seed)
        ranges = {
            c: (self.coordinates[c].getRangeMin(), self.coordinates[c].getRangeMax()) for c in self.free
        }
        return [{c: float(rng.uniform(lo, hi)) for c, (lo, hi) in ranges.items()} for _ in range(n)]


def geometry(path: Path | str, poses: list[dict[str, float]], moment_arms: bool = True) -> dict:
    """OpenSim's path lengths and moment arms of every muscle of the model file at each pose."""
    return Oracle(path).evaluate(poses, moment_arms)


def random_poses(path: Path | str, n: int, seed: int = 0) -> list[dict[str, float]]:
    """`n` seeded random poses of the model file's free coordinates, within their ranges."""
    return Oracle(path).random_poses(n, seed)


def finite(result: dict) -> bool:
    """Every length and moment arm in an `evaluate` result is a finite number."""
    values = [v for p in result["poses"] for v in p["lengths"].values()]
    values += [v for p in result["poses"] for m in p.get("moment_arms", {}).values() for v in m.values()]
    return all(math.isfinite(v) for v in values)


def forward(
    path: Path | str, pose: dict[str, float], excitation: dict[str, float], activation: float, duration: float
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """OpenSim's forward simulation of the model file from `pose` at rest (coupled coordinates on their
    constraints): each muscle at a constant
    excitation (0 where not given), every activation starting at `activation` and its fibre at
    equilibrium (equilibrateMuscles), integrated to `duration` with accuracy 1e-9. Returns the times
    and each coordinate's values at them."""
    model = osim.Model(str(path))
    controller = osim.PrescribedController()
    muscles = model.getMuscles()
    for i in range(muscles.getSize()):
        m = muscles.get(i)
        controller.addActuator(m)
        controller.prescribeControlForActuator(m.getName(), osim.Constant(excitation.get(m.getName(), 0.0)))
    model.addController(controller)
    state = model.initSystem()
    values = dict(pose)
    constraints = model.getConstraintSet()
    for i in range(constraints.getSize()):  # the coupled coordinates on their constraints, as set_pose
        c = osim.CoordinateCouplerConstraint.safeDownCast(constraints.get(i))
        if c is not None and c.get_isEnforced():
            names = c.getIndependentCoordinateNames()
            indep = [
                values.get(names.get(k), model.getCoordinateSet().get(names.get(k)).getDefaultValue())
                for k in range(names.getSize())
            ]
            scale = osim.PropertyHelper.getValueDouble(c.getPropertyByName("scale_factor"))
            values[c.getDependentCoordinateName()] = scale * c.getFunction().calcValue(osim.Vector(indep))
    for name, value in values.items():
        model.getCoordinateSet().get(name).setValue(state, float(value), False)
    for i in range(muscles.getSize()):
        muscles.get(i).setActivation(state, activation)
    model.equilibrateMuscles(state)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(1e-9)
    state.setTime(0.0)
    manager.initialize(state)
    manager.integrate(duration)
    table = manager.getStatesTable()
    times = np.array(table.getIndependentColumn())
    labels = list(table.getColumnLabels())
    out = {}
    cs = model.getCoordinateSet()
    for i in range(cs.getSize()):
        name = cs.get(i).getName()
        column = table.getDependentColumn(next(k for k in labels if k.endswith(f"/{name}/value")))
        out[name] = np.array([column[k] for k in range(column.size())])
    return times, out

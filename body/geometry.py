"""Muscle path lengths and moment arms of a body model at given poses (`cosim body lengths`).

A pose is a dict of coordinate values by the model's coordinate names (radians, metres); the
coordinates it leaves out keep their defaults. Moment arms follow OpenSim's sign convention and
definition: the generalized force of a unit tension about each coordinate's speed: -dL/dq for a
coordinate whose speed is its rate, the torque component in the joint's parent frame for the
rotations of a ball or free joint (`Coordinate.speed == "spin"`).
"""

from __future__ import annotations

import numpy as np

from body.model import BodyModel


def path_geometry(model: BodyModel, poses: list[dict[str, float]]) -> dict:
    """{"poses": [{"lengths": {muscle: m}, "moment_arms": {muscle: {coordinate: m}}}]} in pose order;
    ValueError names a pose's coordinate that is not one of the model's free ones."""
    from body.dart_body import DartBody

    body = DartBody(model, friction="dart")  # friction does not change the geometry
    coords = model.implied_coordinates()
    index = [model.dof_index(c) for c in coords]
    scale = np.array([c.scale for c in coords])
    column = {c.name: k for k, c in enumerate(coords)}
    held = {x.dependent for x in model.couplers}
    free = [k for k, c in enumerate(coords) if c.name not in held]
    names = body.muscle_names
    out = []
    for k, pose in enumerate(poses):
        try:
            q = model.positions(pose)
        except ValueError as e:
            raise ValueError(f"pose {k}: {e}") from None
        body.set_positions(q)
        lengths = body.muscle_state()[0]
        spins = spin_frames(model, body)
        arms = np.empty((len(names), len(coords)))
        for m in range(len(names)):
            unit = np.zeros(len(names))
            unit[m] = 1.0
            tau = body.generalized_forces(unit)
            arms[m] = tau[index] * scale
            for cols, dofs, W, F in spins:  # the three rates' forces -> the torque, in the parent frame
                arms[m, cols] = F.T @ np.linalg.solve(W.T, tau[dofs])
            for c in reversed(model.couplers):  # a coupled coordinate moves with its independent one
                slope = c.at(q[index[column[c.independent]]] / scale[column[c.independent]])[1]
                arms[m, column[c.independent]] += slope * arms[m, column[c.dependent]]
        out.append(
            {
                "lengths": {n: float(v) for n, v in zip(names, lengths)},
                "moment_arms": {
                    n: {coords[k].name: float(row[k]) for k in free} for n, row in zip(names, arms)
                },
            }
        )
    return {"poses": out}


def spin_frames(model: BodyModel, body) -> list[tuple[list[int], list[int], np.ndarray, np.ndarray]]:
    """Per group of three "spin" coordinates: their columns, their DOF, the world axes of their
    rotations (3x3, one per column) and the parent frame's axes (3x3), at the body's present pose."""
    from body.model import rpy_matrix

    coords = model.implied_coordinates()
    R = body.kinematics()[0]
    bones = {b.name: i for i, b in enumerate(model.bones)}
    groups, out = [], []
    for k, c in enumerate(coords):
        if c.speed == "spin":
            if not groups or len(groups[-1]) == 3:
                groups.append([])
            groups[-1].append(k)
    for cols in groups:
        axes, F = [], None
        for k in cols:
            bone = model.bones[bones[coords[k].bone]]
            frame = (np.eye(3) if bone.parent == "world" else R[bones[bone.parent]]) @ rpy_matrix(
                bone.joint.rpy
            )
            F = frame if F is None else F
            second = bone.joint.type == "universal" and coords[k].dof == 1  # about axis2, in the bone's frame
            axis = np.asarray(bone.joint.axis2 if second else bone.joint.axis, dtype=float)
            axes.append((R[bones[bone.name]] if second else frame) @ (axis / np.linalg.norm(axis)))
        out.append((cols, [model.dof_index(coords[k]) for k in cols], np.array(axes).T, F))
    return out

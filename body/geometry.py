"""Muscle path lengths and moment arms of a body model at given poses (`cosim body lengths`).

A pose is a dict of coordinate values by the model's coordinate names (radians, metres); the
coordinates it leaves out keep their defaults. Moment arms follow OpenSim's sign convention: the
generalized force of a unit tension about each coordinate, -dL/dq for a coordinate that is a joint
angle or slide.
"""

from __future__ import annotations

import numpy as np

from body.model import BodyModel


def path_geometry(model: BodyModel, poses: list[dict[str, float]]) -> dict:
    """{"poses": [{"lengths": {muscle: m}, "moment_arms": {muscle: {coordinate: m}}}]} in pose order;
    ValueError names a pose's coordinate that is not one of the model's free ones."""
    from body.dart_body import DartBody

    body = DartBody(model)
    coords = model.implied_coordinates()
    index = [model.dof_index(c) for c in coords]
    scale = np.array([c.scale for c in coords])
    names = body.muscle_names
    out = []
    for k, pose in enumerate(poses):
        try:
            q = model.positions(pose)
        except ValueError as e:
            raise ValueError(f"pose {k}: {e}") from None
        body.set_positions(q)
        lengths = body.muscle_state()[0]
        arms = np.empty((len(names), len(coords)))
        for m in range(len(names)):
            unit = np.zeros(len(names))
            unit[m] = 1.0
            arms[m] = body.generalized_forces(unit)[index] * scale
        out.append(
            {
                "lengths": {n: float(v) for n, v in zip(names, lengths)},
                "moment_arms": {
                    n: {c.name: float(a) for c, a in zip(coords, row)} for n, row in zip(names, arms)
                },
            }
        )
    return {"poses": out}

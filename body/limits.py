"""Springs and dampers beyond coordinates' limits (body.model.LimitForce), as OpenSim's
CoordinateLimitForce computes them, as generalized forces on the skeleton's DOF:

    f = -K_up(q) (q - q_up) + K_low(q) (q_low - q) - c (K_up(q) / K_up + K_low(q) / K_low) qdot

where K_up(q) rises from 0 to K_up over [q_up, q_up + transition] and K_low(q) falls from K_low to 0
over [q_low - transition, q_low], both by Simbody's quintic step 10 t^3 - 15 t^4 + 6 t^5.
"""

from __future__ import annotations

import numpy as np

from body.model import BodyModel


def smooth_step(t: float) -> float:
    """Simbody's step: 0 below 0, 1 above 1, 10 t^3 - 15 t^4 + 6 t^5 between."""
    t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
    return t * t * t * (10.0 + t * (6.0 * t - 15.0))


class CoordinateLimits:
    """The model's limit forces, evaluated from the skeleton's positions and velocities (a plain loop:
    a model has a few, and a step evaluates them once)."""

    def __init__(self, model: BodyModel):
        coords = {c.name: c for c in model.implied_coordinates()}
        self.limits = [
            (model.dof_index(coords[f.coordinate]), coords[f.coordinate].scale, f) for f in model.limit_forces
        ]

    def forces(self, positions: np.ndarray, velocities: np.ndarray) -> np.ndarray:
        """Generalized forces (the skeleton's DOF) at joint positions and velocities."""
        return self.add_to(np.zeros(len(positions)), positions, velocities)

    def add_to(self, tau: np.ndarray, positions, velocities) -> np.ndarray:
        """`tau` (the skeleton's DOF) plus the limit forces, in place; within every limit, untouched."""
        for dof, scale, f in self.limits:
            q = positions[dof] / scale
            if f.lower < q < f.upper:
                continue  # no stiffness, no damping
            qd = velocities[dof] / scale
            k_up = f.k_upper * smooth_step((q - f.upper) / f.transition)
            k_low = f.k_lower * (1.0 - smooth_step((q - f.lower + f.transition) / f.transition))
            force = -k_up * (q - f.upper) + k_low * (f.lower - q)
            force -= f.damping * (k_up / f.k_upper + k_low / f.k_lower) * qd
            tau[dof] += force / scale
        return tau

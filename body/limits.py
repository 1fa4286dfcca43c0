"""Springs and dampers beyond coordinates' limits (body.model.LimitForce), as OpenSim's
CoordinateLimitForce computes them, as generalized forces on the skeleton's DOF:

    f = -K_up(q) (q - q_up) + K_low(q) (q_low - q) - c (K_up(q) / K_up + K_low(q) / K_low) qdot

where K_up(q) rises from 0 to K_up over [q_up, q_up + transition] and K_low(q) falls from K_low to 0
over [q_low - transition, q_low], both by Simbody's quintic step 10 t^3 - 15 t^4 + 6 t^5.
"""

from __future__ import annotations

import numpy as np

from body.model import BodyModel


def smooth_step(t: np.ndarray) -> np.ndarray:
    """Simbody's step: 0 below 0, 1 above 1, 10 t^3 - 15 t^4 + 6 t^5 between."""
    t = np.clip(t, 0.0, 1.0)
    return t * t * t * (10.0 + t * (6.0 * t - 15.0))


class CoordinateLimits:
    """The model's limit forces, evaluated from the skeleton's positions and velocities."""

    def __init__(self, model: BodyModel):
        coords = {c.name: c for c in model.implied_coordinates()}
        fs = model.limit_forces
        self.dof = np.array([model.dof_index(coords[f.coordinate]) for f in fs], dtype=np.intp)
        self.scale = np.array([coords[f.coordinate].scale for f in fs])
        for k in ("lower", "upper", "k_lower", "k_upper", "damping", "transition"):
            setattr(self, k, np.array([getattr(f, k) for f in fs]))

    def forces(self, positions: np.ndarray, velocities: np.ndarray) -> np.ndarray:
        """Generalized forces (the skeleton's DOF) at joint positions and velocities."""
        q = positions[self.dof] / self.scale
        qd = velocities[self.dof] / self.scale
        k_up = self.k_upper * smooth_step((q - self.upper) / self.transition)
        k_low = self.k_lower * (1.0 - smooth_step((q - self.lower + self.transition) / self.transition))
        f = -k_up * (q - self.upper) + k_low * (self.lower - q)
        f -= self.damping * (k_up / self.k_upper + k_low / self.k_lower) * qd
        tau = np.zeros(len(positions))
        np.add.at(tau, self.dof, f / self.scale)
        return tau

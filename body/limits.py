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


def limit_table(model: BodyModel) -> tuple[np.ndarray, np.ndarray]:
    """The model's limit forces as the path kernel takes them: each one's DOF (the skeleton's), and its
    scale, lower, upper, k_lower, k_upper, damping, transition (L, 7)."""
    coords = {c.name: c for c in model.implied_coordinates()}
    dof, par = [], []
    for f in model.limit_forces:
        c = coords[f.coordinate]
        dof.append(model.dof_index(c))
        par.append((c.scale, f.lower, f.upper, f.k_lower, f.k_upper, f.damping, f.transition))
    return np.array(dof, dtype=np.int32), np.array(par, dtype=np.float64).reshape(-1, 7)


class CoordinateLimits:
    """The model's limit forces in plain Python: the reference of the path kernel's (a body steps
    with the kernel's, `Kernel.add_limit_forces`)."""

    def __init__(self, model: BodyModel):
        dof, par = limit_table(model)
        self.limits = [(int(d), tuple(map(float, c))) for d, c in zip(dof, par)]

    def forces(self, positions: np.ndarray, velocities: np.ndarray) -> np.ndarray:
        """Generalized forces (the skeleton's DOF) at joint positions and velocities."""
        return self.add_to(np.zeros(len(positions)), positions, velocities)

    def add_to(self, tau: np.ndarray, positions, velocities) -> np.ndarray:
        """`tau` (the skeleton's DOF) plus the limit forces, in place; within every limit, untouched."""
        for dof, (scale, lower, upper, k_lower, k_upper, damping, transition) in self.limits:
            q = positions[dof] / scale
            if lower < q < upper:
                continue  # no stiffness, no damping
            qd = velocities[dof] / scale
            k_up = k_upper * smooth_step((q - upper) / transition)
            k_low = k_lower * (1.0 - smooth_step((q - lower + transition) / transition))
            force = -k_up * (q - upper) + k_low * (lower - q)
            force -= damping * (k_up / k_upper + k_low / k_lower) * qd
            tau[dof] += force / scale
        return tau

"""Coupled coordinates (body.model.Coupler) held on their curves by DART's step, as an impulse.

Each coupler is a constraint g = q_d - f(q_i) = 0 on the skeleton's joint positions theta
(q = theta / scale), with Jacobian J (f' at the present pose). Before DART's step the body asks for
the impulse that brings the unconstrained velocities v* = v + h a (a: forward dynamics with this
step's forces) onto the constraint and its drift back to zero, J (v* + M^-1 J^T lambda) = -g / h,
and adds J^T lambda / h to the generalized forces: DART's step then moves the coordinates together,
as OpenSim's constraint (or function-based joint) does.
"""

from __future__ import annotations

import numpy as np

from body.model import BodyModel


class Couplers:
    """The model's couplers as one constraint system on the skeleton's DOF."""

    def __init__(self, model: BodyModel):
        coords = {c.name: c for c in model.implied_coordinates()}
        self.rows = []  # (coupler, dependent DOF, its scale, independent DOF, its scale)
        for c in model.couplers:
            dep, ind = coords[c.dependent], coords[c.independent]
            self.rows.append((c, model.dof_index(dep), dep.scale, model.dof_index(ind), ind.scale))
        self.n = model.dofs

    def jacobian(self, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """J and g at joint positions: each coupler's gradient and how far it is off its curve."""
        J, g = np.zeros((len(self.rows), self.n)), np.zeros(len(self.rows))
        for k, (c, d, sd, i, si) in enumerate(self.rows):
            value, slope = c.at(positions[i] / si)
            J[k, d] += 1.0 / sd
            J[k, i] -= slope / si
            g[k] = positions[d] / sd - value
        return J, g

    def violation(self, positions: np.ndarray) -> np.ndarray:
        """g at joint positions: how far each coupled coordinate is off its curve."""
        return self.jacobian(positions)[1]

    def forces(self, skel, tau: np.ndarray, h: float) -> np.ndarray:
        """The generalized forces `tau` plus the couplers' impulse over a step of h (DART skeleton)."""
        skel.setForces(tau)
        skel.computeForwardDynamics()
        v_free = skel.getVelocities() + h * skel.getAccelerations()
        J, g = self.jacobian(skel.getPositions())
        Minv = skel.getInvMassMatrix()
        lam = np.linalg.solve(J @ Minv @ J.T, -(J @ v_free) - g / h)
        return tau + J.T @ lam / h

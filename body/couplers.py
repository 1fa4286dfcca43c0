"""Coupled coordinates (body.model.Coupler) held on their lines by DART's step, as an impulse.

Each coupler is a constraint g = q_d - (m q_i + b) = 0 on the skeleton's joint positions theta
(q = theta / scale), with Jacobian J. Before DART's step the body asks for the impulse that brings
the unconstrained velocities v* = v + h a (a: forward dynamics with this step's forces) onto the
constraint and its drift back to zero, J (v* + M^-1 J^T lambda) = -g / h, and adds J^T lambda / h to
the generalized forces: DART's step then moves the coordinates together, as OpenSim's constraint does.
"""

from __future__ import annotations

import numpy as np

from body.model import BodyModel


class Couplers:
    """The model's couplers as one constraint system on the skeleton's DOF."""

    def __init__(self, model: BodyModel):
        coords = {c.name: c for c in model.implied_coordinates()}
        n = model.dofs
        self.J = np.zeros((len(model.couplers), n))
        self.b = np.array([c.intercept for c in model.couplers])
        for k, c in enumerate(model.couplers):
            dep, ind = coords[c.dependent], coords[c.independent]
            self.J[k, model.dof_index(dep)] += 1.0 / dep.scale
            self.J[k, model.dof_index(ind)] -= c.slope / ind.scale

    def violation(self, positions: np.ndarray) -> np.ndarray:
        """g at joint positions: how far each coupled coordinate is off its line."""
        return self.J @ positions - self.b

    def forces(self, skel, tau: np.ndarray, h: float) -> np.ndarray:
        """The generalized forces `tau` plus the couplers' impulse over a step of h (DART skeleton)."""
        skel.setForces(tau)
        skel.computeForwardDynamics()
        v_free = skel.getVelocities() + h * skel.getAccelerations()
        J, Minv = self.J, skel.getInvMassMatrix()
        lam = np.linalg.solve(J @ Minv @ J.T, -(J @ v_free) - self.violation(skel.getPositions()) / h)
        return tau + J.T @ lam / h

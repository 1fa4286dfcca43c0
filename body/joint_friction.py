"""Joint Coulomb friction solved exactly in C (``src/friction.c``) instead of in DART's LCP.

The problem, per DOF: the impulse in [-h F, h F] that stops it if it can, all DOFs coupled through
the skeleton's mass matrix. It is solved from the joint tree: the mass matrix by composite rigid
bodies, the impulses by pivoting on the stuck / sliding sets, warm-started from the last step.
The body applies them as a generalized force before DART's (frictionless) step, so DART's own
constraint solver then only sees joint limits and contacts (docs/decisions/joint-friction-in-c.md).

One deliberate difference: DART's friction impulses change the velocities through M^-1, while
its joint dampers and springs are implicit (M + h D + h^2 K); here the impulses act through
M + h D + h^2 K too, i.e. friction, dampers and springs make one implicit-Euler step (a damped
hinge follows (I + h c) w' = I w - h F sign w exactly). Where a joint's h D is not small against
its inertia (the torso's hands) DART's version under-brakes. With no dampers or springs, limits
or contacts, the two agree to DART's LCP tolerance (tests/body/test_joint_friction.py); with a
limit or contact active, friction and those impulses are solved one after the other, not together.
"""

from __future__ import annotations

import ctypes
from ctypes import Structure, c_double, c_int, c_void_p

import numpy as np

from body.cpaths import SOURCE as _PATHS_SOURCE
from body.cpaths import _addr, _f64, joint_tree, library_path
from body.model import BodyModel

SOURCE = _PATHS_SOURCE.with_name("friction.c")
_lib: list[ctypes.CDLL] = []


class _Tree(Structure):
    _fields_ = (
        [("n_bones", c_int), ("n_dofs", c_int)]
        + [
            (k, c_void_p)
            for k in (
                "parent",
                "jtype",
                "dof",
                "axis",
                "mass",
                "com",
                "moments",
                "damping",
                "stiffness",
                "friction",
                "state",
                "work",
            )
        ]
        + [("fallbacks", c_int)]
    )


def library() -> ctypes.CDLL:
    if not _lib:
        lib = ctypes.CDLL(str(library_path(SOURCE, "friction")))
        lib.jf_mass_matrix.argtypes = [c_void_p, c_void_p, c_void_p, c_double, c_void_p]
        lib.jf_mass_matrix.restype = None
        lib.jf_solve.argtypes = [c_void_p, c_void_p, c_void_p, c_double, c_void_p]
        lib.jf_solve.restype = c_int
        lib.jf_step.argtypes = [c_void_p] * 6 + [c_double] + [c_void_p] * 4
        lib.jf_step.restype = c_int
        _lib.append(lib)
    return _lib[0]


def unsupported(model: BodyModel) -> str | None:
    """Why the friction solver cannot take the model (a prismatic joint, inertia products), or None."""
    for bone in model.bones:
        if bone.joint.type in ("prismatic", "universal") or (
            bone.inertia is not None and len(bone.inertia) == 6
        ):
            moving = bone.joint.type in ("prismatic", "universal")
            what = f"a {bone.joint.type} joint" if moving else "products of inertia"
            takes = "weld, revolute and ball joints and principal inertias"
            return f"bone {bone.name} has {what}: the friction solver takes {takes}"
    return None


class JointFriction:
    """The friction solve of one model's joint tree (its per-DOF state persists between steps)."""

    def __init__(self, model: BodyModel):
        why = unsupported(model)
        if why is not None:
            raise ValueError(f"{why} (use DART's friction)")
        tree = joint_tree(model)
        n, B = tree["n_dofs"], len(model.bones)
        per_dof = lambda f: np.ascontiguousarray(  # noqa: E731
            [getattr(b.joint, f) for b in model.bones for _ in range(b.joint.dofs)], dtype=np.float64
        )
        f64 = lambda a: np.ascontiguousarray(a, dtype=np.float64).reshape(-1)  # noqa: E731
        self._arrays = dict(
            parent=tree["parent"],
            jtype=tree["jtype"],
            dof=tree["dof"],
            axis=tree["axis"],
            mass=f64([b.mass for b in model.bones]),
            com=f64([b.com for b in model.bones]),
            moments=f64([b.moments() for b in model.bones]),
            damping=per_dof("damping"),
            stiffness=per_dof("stiffness"),
            friction=per_dof("friction"),
            state=np.zeros(max(n, 1), dtype=np.int32),
            work=np.zeros(n * n + 10 * n + 13 * B + 1),
        )
        # no NULLs: an empty array gets one element
        self._arrays = {k: a if len(a) else np.zeros(1, a.dtype) for k, a in self._arrays.items()}
        self.tree = _Tree(B, n, **{k: a.ctypes.data for k, a in self._arrays.items()}, fallbacks=0)
        self.ref = ctypes.addressof(self.tree)
        self.n_dofs = n
        self.friction = self._arrays["friction"]
        self.lib = library()
        self._M = np.zeros((n, n))
        self._lam = np.zeros(max(n, 1))
        self._vs = np.zeros(max(n, 1))
        self._M_addr, self._lam_addr, self._vs_addr = _addr(self._M), _addr(self._lam), _addr(self._vs)

    @property
    def fallbacks(self) -> int:
        """Solves that needed the coordinate-descent fallback (pivoting did not finish)."""
        return self.tree.fallbacks

    def reset(self) -> None:
        """Forget the warm start (every DOF starts stuck)."""
        self._arrays["state"][:] = 0

    def mass_matrix(self, R, p, h: float) -> np.ndarray:
        """M + h D + h^2 K (DART's augmented mass matrix) at bone rotations R (B,3,3), origins p (B,3)."""
        R, p = _f64(R), _f64(p)
        self.lib.jf_mass_matrix(self.ref, _addr(R), _addr(p), h, _addr(self._M))
        return self._M

    def impulses(self, M: np.ndarray, v_free: np.ndarray, h: float) -> np.ndarray:
        """The friction impulses (n) for velocities `v_free` after an unconstrained step of `h`."""
        M, v = _f64(M), _f64(v_free)
        if M.shape != (self.n_dofs, self.n_dofs) or v.shape != (self.n_dofs,):
            raise ValueError(f"expected M ({self.n_dofs}, {self.n_dofs}) and v ({self.n_dofs},)")
        self.lib.jf_solve(self.ref, _addr(M), _addr(v), h, _addr(self._lam))
        return self._lam[: self.n_dofs].copy()

    def step_forces(self, R, p, v, a, tau, h: float, at=None) -> np.ndarray:
        """The generalized forces with this step's friction,
        tau + impulses(mass_matrix(R, p, h), v + h a, h) / h, in one C call (the same operations, so
        the same bits): what the body sets before DART's step.
        `at`: the path kernel's data addresses of the state R and p are from (`Kernel.state_at`)."""
        v, a, tau = _f64(v), _f64(a), _f64(tau)
        n = self.n_dofs
        if v.shape != (n,) or a.shape != (n,) or tau.shape != (n,):
            raise ValueError(f"expected v, a and tau of {n} DOFs")
        a_R, a_p = at[:2] if at else (_addr(_f64(R)), _addr(_f64(p)))
        out = np.empty(max(n, 1))
        self.lib.jf_step(
            self.ref,
            a_R,
            a_p,
            _addr(v),
            _addr(a),
            _addr(tau),
            h,
            self._M_addr,
            self._vs_addr,
            self._lam_addr,
            _addr(out),
        )
        return out[:n]

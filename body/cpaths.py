"""The compiled muscle-path kernel (``src/paths.c``): one C call each for forward kinematics, path
evaluation, per-bone wrenches, joint forces (J^T of the wrenches) and drawing points.

``body.paths.MusclePaths`` (``compiled=True``, the default) calls it; its numpy code stays the
reference (``compiled=False``), and tests/body/test_cpaths.py checks they agree to 1e-12.

The C file is compiled with the same compiler and flags as the FMUs, into the project's one C
cache (``common.cbuild``: ``$XDG_CACHE_HOME/cosim/paths/<hash>/``).
"""

from __future__ import annotations

import ctypes
import threading
from ctypes import Structure, c_char, c_int, c_void_p
from pathlib import Path

import numpy as np

from common.cbuild import build_library

SOURCE = Path(__file__).resolve().parent / "src" / "paths.c"
_lock = threading.Lock()
_lib: list[ctypes.CDLL] = []


def library_path(source: Path = SOURCE, name: str = "paths") -> Path:
    """Compile `source` into a cached shared library (built on first use) and return its path."""
    return build_library(source, name, headers=tuple(sorted(source.parent.glob("*.h"))))


class _Plan(Structure):
    _fields_ = (
        [
            (k, c_int)
            for k in (
                "n_bones",
                "n_nodes",
                "n_fixed",
                "n_seg",
                "n_wraps",
                "n_muscles",
                "arc_samples",
                "n_draw",
            )
        ]
        + [
            (k, c_void_p)
            for k in (
                "node_bone",
                "fixed",
                "seg_a",
                "seg_muscle",
                "w_t1",
                "w_bone",
                "w_cyl",
                "w_muscle",
                "draw_index",
                "local",
                "w_center",
                "w_axis",
                "w_radius",
                "parent",
                "jtype",
                "dof",
                "R0",
                "o",
                "axis",
                "work",
            )
        ]
        + [("n_cond", c_int)]
        + [
            (k, c_void_p)
            for k in (
                "pt_prev",
                "pt_next",
                "c_node",
                "c_dof",
                "c_scale",
                "c_lo",
                "c_hi",
                "w_osim",
                "w_group",
                "w_pa",
                "w_pb",
                "w_first",
                "w_last",
                "w_single",
                "w_qaxis",
                "w_qsign",
                "w_rot",
                "w_length",
                "w_dims",
                "w_method",
                "axis2",
            )
        ]
        + [("w_off", c_void_p)]
        + [("n_move", c_int)]
        + [
            (k, c_void_p)
            for k in (
                "mv_node",
                "mv_dof",
                "mv_curve",
                "mv_first",
                "mv_last",
                "mv_muscle",
                "mv_iter",
                "mv_scale",
                "mv_lo",
                "mv_hi",
                "mv_R",
                "mv_o",
                "cv_start",
                "cv_n",
                "cv_knots",
                "cv_coef",
                "cv_before",
                "cv_after",
                "node_wrap",
            )
        ]
        + [("n_iter", c_int), ("n_ipath", c_int)]
        + [(k, c_void_p) for k in ("im_first", "im_npts", "im_wrap0", "im_nwraps", "im_muscle", "im_path0")]
        + [("n_lim", c_int), ("lim_dof", c_void_p), ("lim_par", c_void_p)]
    )


def library() -> ctypes.CDLL:
    with _lock:
        if not _lib:
            lib = ctypes.CDLL(str(library_path()))
            vp = c_void_p
            for fn, args in (
                ("cp_fk", [vp] * 7),
                ("cp_evaluate", [vp] * 6),
                ("cp_evaluate_q", [vp] * 8),
                ("cp_wrench", [vp] * 5),
                ("cp_joint_forces", [vp] * 6),
                ("cp_draw", [vp] * 3),
                ("cp_generalized", [vp] * 10),
                ("cp_limit_forces", [vp] * 4),
            ):
                getattr(lib, fn).argtypes = args
                getattr(lib, fn).restype = None
            lib.cp_state.argtypes = [vp, c_int] + [vp] * 4
            lib.cp_state.restype = c_int
            lib.cp_buffer_size.argtypes = [vp]
            lib.cp_buffer_size.restype = c_int
            _lib.append(lib)
        return _lib[0]


_JTYPES = {"weld": 0, "revolute": 1, "ball": 2, "prismatic": 3, "universal": 4}


def joint_tree(model) -> dict:
    """The model's joint tree as the C kernels take it: per bone its parent (-1: the world), joint
    type, first DOF, joint frame in the parent (R0, o) and revolute or prismatic axis (unit; z
    otherwise);
    plus `n_dofs`. Bones come parents first (the model file's order)."""
    from body.model import rpy_matrix

    names = [b.name for b in model.bones]
    parent, jtype, dof, R0, o, axis, axis2 = [], [], [], [], [], [], []
    n = 0
    for bone in model.bones:
        j = bone.joint
        parent.append(-1 if bone.parent == "world" else names.index(bone.parent))
        jtype.append(_JTYPES[j.type])
        dof.append(n)
        n += j.dofs
        R0.append(rpy_matrix(j.rpy))
        o.append(np.asarray(j.origin, dtype=float))
        a = np.asarray(
            j.axis if j.type in ("revolute", "prismatic", "universal") else (0.0, 0.0, 1.0), dtype=float
        )
        axis.append(a / np.linalg.norm(a))
        a2 = np.asarray(j.axis2 if j.type == "universal" else (1.0, 0.0, 0.0), dtype=float)
        axis2.append(a2 / np.linalg.norm(a2))
    i32 = lambda a: np.ascontiguousarray(a, dtype=np.int32).reshape(-1)  # noqa: E731
    f64 = lambda a: np.ascontiguousarray(a, dtype=np.float64).reshape(-1)  # noqa: E731
    return dict(
        parent=i32(parent),
        jtype=i32(jtype),
        dof=i32(dof),
        R0=f64(R0),
        o=f64(o),
        axis=f64(axis),
        axis2=f64(axis2),
        n_dofs=n,
    )


def _addr(a: np.ndarray) -> int:
    """Address of a C-contiguous float64 array's data (cheaper than a.ctypes.data when writable)."""
    try:
        return ctypes.addressof(c_char.from_buffer(a))
    except (TypeError, ValueError, BufferError):
        return a.ctypes.data


def _f64(a) -> np.ndarray:
    if type(a) is np.ndarray and a.dtype == np.float64 and a.flags.c_contiguous:
        return a
    return np.ascontiguousarray(a, dtype=np.float64)


def kinematics_views(kin: np.ndarray, B: int):
    """The views R (B,3,3), p, v, w (B,3) of a flat kinematics array: R, p, v, w of B bones in turn."""
    return (
        kin[: 9 * B].reshape(B, 3, 3),
        kin[9 * B : 12 * B].reshape(B, 3),
        kin[12 * B : 15 * B].reshape(B, 3),
        kin[15 * B :].reshape(B, 3),
    )


class Kernel:
    """The C plan of one MusclePaths (and, given the model, its joint tree)."""

    def __init__(self, paths, model=None):
        self.lib = library()
        B = paths.n_bones
        i32 = lambda a: np.ascontiguousarray(a, dtype=np.int32).reshape(-1)  # noqa: E731
        f64 = lambda a: np.ascontiguousarray(a, dtype=np.float64).reshape(-1)  # noqa: E731
        arrays = dict(
            node_bone=i32(paths.bone),
            fixed=i32(paths.fixed),
            seg_a=i32(paths.seg_a),
            seg_muscle=i32(paths.seg_muscle),
            w_t1=i32(paths.w_t1),
            w_bone=i32(paths.w_bone),
            w_cyl=i32(paths.w_cyl),
            w_muscle=i32(paths.w_muscle),
            draw_index=i32(paths.draw_index),
            local=f64(paths.local),
            w_center=f64(paths.w_center),
            w_axis=f64(paths.w_axis),
            w_radius=f64(paths.w_radius),
            work=np.zeros(3 * max(len(paths.bone), 1)),
            **{k: i32(a) if a.dtype.kind in "iub" else f64(a) for k, a in paths.imported.items()},
        )
        self.n_dofs = n_lim = 0
        if model is not None:
            from body.limits import limit_table

            tree = joint_tree(model)
            self.n_dofs = tree.pop("n_dofs")
            arrays.update(tree)
            lim_dof, lim_par = limit_table(model)
            arrays.update(lim_dof=lim_dof, lim_par=f64(lim_par))
            n_lim = len(lim_dof)
        self._arrays = {k: a if len(a) else np.zeros(1, a.dtype) for k, a in arrays.items()}
        I = self.n_ipath(paths)  # noqa: E741
        ptr = {k: a.ctypes.data for k, a in self._arrays.items()}
        self.plan = _Plan(
            B,
            len(paths.bone),
            len(paths.fixed),
            len(paths.seg_a),
            paths.n_wraps,
            paths.n_muscles,
            paths.arc_samples,
            paths.n_draw,
            n_cond=len(paths.imported["c_node"]),
            n_move=len(paths.imported["mv_node"]),
            n_iter=len(paths.imported["im_first"]),
            n_ipath=I,
            n_lim=n_lim,
            **ptr,
        )
        self.ref = ctypes.addressof(self.plan)
        self.size = self.lib.cp_buffer_size(self.ref)
        N, S, M, W = len(paths.bone), len(paths.seg_a), paths.n_muscles, paths.n_wraps
        V = len(paths.imported["mv_node"])
        offs = np.cumsum(
            [0, 3 * N, 3 * N, 3 * S, M, M, W, 3 * W, 3 * W, 3 * W, 3 * W, W, W, W, W, W, N, 3 * V, I, 3 * I]
        )
        self._slices = [(int(a), int(b)) for a, b in zip(offs[:-1], offs[1:])]
        self._shapes = [
            (N, 3),
            (N, 3),
            (S, 3),
            (M,),
            (M,),
            (W,),
            (W, 3),
            (W, 3),
            (W, 3),
            (W, 3),
            (W,),
            (W,),
            (W,),
            (W,),
            (W,),
            (N,),
            (V, 3),
            (I,),
            (I, 3),
        ]
        self.B = B
        self._fk, self._eval, self._wrench = self.lib.cp_fk, self.lib.cp_evaluate, self.lib.cp_wrench
        self._jf, self._draw, self._gen = self.lib.cp_joint_forces, self.lib.cp_draw, self.lib.cp_generalized
        self._state, self._limits = self.lib.cp_state, self.lib.cp_limit_forces
        self._scratch = np.empty((2, max(B, 1), 3))
        self._scratch_addr = _addr(self._scratch)
        self._wrenches_at = (
            self._scratch_addr,
            self._scratch_addr + 24 * max(B, 1),
        )  # cp_generalized's scratch

    # ------------------------------------------------------------------------------------------
    def fk(self, q: np.ndarray, qd: np.ndarray):
        """Bone R (B,3,3), origins, origin velocities, spins (world) from generalized q, qd."""
        q, qd = _f64(q), _f64(qd)
        B = self.B
        out = np.empty(18 * B)
        a = _addr(out)
        self._fk(self.ref, _addr(q), _addr(qd), a, a + 72 * B, a + 96 * B, a + 120 * B)
        return self.kinematics(out)

    def evaluate(self, R, p, v, w):
        """The raw output buffer and its views: x, r, u, length, speed, active, C, e1, e2, n, th1, phi,
        h1, h2, arc_len, host, dP/dq."""
        buf = self.buffer(R, p, v, w)
        return buf, self.views(buf)

    def buffer(self, R, p, v, w, q=None, qd=None) -> np.ndarray:
        """The raw output buffer alone (evaluate without the views: a step reads it as it is); the
        joint positions and velocities q, qd place conditional and moving points (needed if any)."""
        if q is None:
            self._no_conditions()
        R, p, v, w = _f64(R), _f64(p), _f64(v), _f64(w)
        if (
            R.shape != (self.B, 3, 3)
            or p.shape != (self.B, 3)
            or v.shape != (self.B, 3)
            or w.shape != (self.B, 3)
        ):
            raise ValueError(f"expected R (B,3,3) and p, v, w (B,3) with B = {self.B}")
        buf = np.empty(max(self.size, 1))
        if q is None:
            self._eval(self.ref, _addr(R), _addr(p), _addr(v), _addr(w), _addr(buf))
            return buf
        q, qd = _f64(q), _f64(np.zeros_like(q) if qd is None else qd)
        if len(q) != self.n_dofs or len(qd) != self.n_dofs:
            raise ValueError(f"expected q and qd of {self.n_dofs} DOFs")
        self.lib.cp_evaluate_q(
            self.ref, _addr(q), _addr(qd), _addr(R), _addr(p), _addr(v), _addr(w), _addr(buf)
        )
        return buf

    def buffer_at(self, kin: np.ndarray) -> np.ndarray:
        """buffer() of a flat kinematics array (`kinematics_views`' layout, float64): one address
        for the four arrays and no checks of their shapes."""
        self._no_conditions()
        if kin.dtype != np.float64 or kin.shape != (18 * self.B,):
            raise ValueError(f"expected a flat float64 kinematics array of {18 * self.B}")
        buf = np.empty(max(self.size, 1))
        a = _addr(kin)
        self._eval(self.ref, a, a + 72 * self.B, a + 96 * self.B, a + 120 * self.B, _addr(buf))
        return buf

    @staticmethod
    def n_ipath(paths) -> int:
        """The buffer's room for the iterated muscles' paths: their points and tangent points."""
        return int(sum(paths.imported["im_npts"]) + 2 * sum(paths.imported["im_nwraps"]))

    def hosts(self, buf: np.ndarray) -> np.ndarray:
        """Each node's host in a buffer: itself, or (an absent conditional point) the point it sits on."""
        return self.views(buf)[15]

    def _no_conditions(self) -> None:
        if self.plan.n_cond or self.plan.n_move:
            raise ValueError("conditional and moving path points need the joint positions: use state(q, qd)")

    def views(self, buf: np.ndarray) -> list[np.ndarray]:
        """The arrays of an output buffer (evaluate's order), as views."""
        return [buf[a:b].reshape(s) for (a, b), s in zip(self._slices, self._shapes)]

    def state(self, q: np.ndarray, qd: np.ndarray):
        """fk then evaluate in one C call, for a body's step loop: (kin, buf, finite), kin the bones'
        R, p, v, w in one flat array (`kinematics` gives their views), buf the output buffer (whose
        lengths and speeds `length_speed` reads without the other views), finite whether every
        entry of q and qd is."""
        return self.state_at(q, qd)[:3]

    def state_at(self, q: np.ndarray, qd: np.ndarray):
        """`state` and `at`, the data addresses of its R, p, buffer, q and qd, taken as it makes them:
        derived once a pose for the step's calls that take them, instead of again each call (q and qd
        are held, as float64, until the next state)."""
        n = self.n_dofs
        if len(q) != n or len(qd) != n:
            raise ValueError(f"expected q and qd of {n} DOFs")
        self._held = q, qd = _f64(q), _f64(qd)
        kin, buf = np.empty(18 * self.B), np.empty(max(self.size, 1))
        a, a_buf, a_q, a_qd = _addr(kin), _addr(buf), _addr(q), _addr(qd)
        ok = self._state(self.ref, n, a_q, a_qd, a, a_buf)
        return kin, buf, bool(ok), (a, a + 72 * self.B, a_buf, a_q, a_qd)

    def kinematics(self, kin: np.ndarray):
        """The views R (B,3,3), p, v, w (B,3) of a flat kinematics array (fk's and state's layout)."""
        return kinematics_views(kin, self.B)

    def length_speed(self, buf: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The path lengths and lengthening speeds in an output buffer (views)."""
        (a, b), (_, c) = self._slices[3], self._slices[4]
        return buf[a:b], buf[b:c]

    def wrench(self, tension: np.ndarray, buf: np.ndarray):
        if self.plan.n_move:
            raise ValueError(
                "a moving point's pull along its coordinate is no bone's wrench: use generalized_forces"
            )
        t = _f64(tension)
        if t.shape != (self.plan.n_muscles,):
            raise ValueError(f"expected {self.plan.n_muscles} tensions, got shape {t.shape}")
        out = np.empty((2, self.B, 3))
        a = _addr(out)
        self._wrench(self.ref, _addr(t), _addr(buf), a, a + 24 * self.B)
        return out[0], out[1]

    def joint_forces(self, R, p, force, torque) -> np.ndarray:
        """Generalized forces J^T (force, torque) (the inputs are left untouched)."""
        if "parent" not in self._arrays:
            raise ValueError("joint_forces needs the kernel built with the model")
        R, p = _f64(R), _f64(p)
        f, t = np.array(force, dtype=np.float64), np.array(torque, dtype=np.float64)
        tau = np.zeros(max(self.n_dofs, 1))
        self._jf(self.ref, _addr(R), _addr(p), _addr(f), _addr(t), _addr(tau))
        return tau[: self.n_dofs]

    def generalized_forces(
        self, tension: np.ndarray, buf: np.ndarray, R, p, at=None, limits=False
    ) -> np.ndarray:
        """joint_forces(R, p, *wrench(tension, buf)) in one C call (the wrenches stay internal);
        `at`: the data addresses of the state R, p and buf are from (`state_at`); `limits`: plus the
        limit forces at that state's q and qd (needs `at`)."""
        if "parent" not in self._arrays:
            raise ValueError("generalized_forces needs the kernel built with the model")
        t = _f64(tension)
        if t.shape != (self.plan.n_muscles,):
            raise ValueError(f"expected {self.plan.n_muscles} tensions, got shape {t.shape}")
        a_R, a_p, a_buf = at[:3] if at else (_addr(_f64(R)), _addr(_f64(p)), _addr(buf))
        a_q, a_qd = at[3:] if limits and self.plan.n_lim else (None, None)
        tau = np.empty(max(self.n_dofs, 1))
        self._gen(self.ref, _addr(t), a_buf, a_R, a_p, a_q, a_qd, *self._wrenches_at, _addr(tau))
        return tau[: self.n_dofs]

    def add_limit_forces(self, tau: np.ndarray, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """`tau` plus the model's limit forces at joint positions q and velocities qd, in place."""
        n = self.n_dofs
        if len(q) != n or len(qd) != n or tau.shape != (n,) or _f64(tau) is not tau:
            raise ValueError(f"expected q, qd and a float64 tau of {n} DOFs")
        if self.plan.n_lim:
            self._limits(self.ref, _addr(_f64(q)), _addr(_f64(qd)), _addr(tau))
        return tau

    def draw(self, buf: np.ndarray, n_draw: int) -> np.ndarray:
        out = np.empty((max(n_draw, 1), 3))
        self._draw(self.ref, _addr(buf), _addr(out))
        return out[:n_draw]

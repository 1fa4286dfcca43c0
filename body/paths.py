"""Muscle path geometry, vectorised over every point, segment and wrap of every muscle.

A path is a chain of points fixed to bones (origin, via points, insertion) with, between two of
them, optional wrap surfaces (spheres, cylinders) fixed to bones. Each wrap adds two *tangent
nodes* to the chain, recomputed every evaluation; the path is then straight segments between
consecutive nodes plus, per wrap, an arc between its two tangent nodes.

Wrapping (as MuJoCo/OpenSim): if the straight line between the wrap's neighbours A, B would cut
the circle (a cylinder seen along its axis, or the great circle of a sphere in the plane through
A, B and its centre), the cable runs A -> tangent T1, along the surface (a great-circle arc, or a
helix on a cylinder) to T2, then T2 -> B, around the side the straight line passed on (the short
way). Otherwise the wrap is inactive and its tangent nodes sit on A: zero-length, no force.
The length is continuous as a wrap engages (the arc shrinks to nothing at tangency).

The wrapped length is the shortest (geodesic) path, so by the envelope theorem its first-order
change is that of the tangent nodes moved rigidly with the wrap's bone, the arc being rigid.
Hence, exactly: lengthening speed = Σ over straight segments of (v_b − v_a)·û, with tangent
nodes' velocities those of the wrap bone's material point there; and the tension pulls each
straight segment's ends toward each other (+T û on the first node, −T û on the second), which
puts −T û1 at T1 and +T û2 at T2 on the wrap's bone (their resultant is the surface's load).
Per-node forces are summed per bone into one force and one torque about the bone's origin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from body.model import BodyModel

ARC_SAMPLES = 8  # drawing samples per wrap, tangent points included
COMPILED = True  # MusclePaths' default (False: the numpy reference everywhere, e.g. for benchmarks)


@dataclass
class PathState:
    x: np.ndarray  # (N, 3) world positions of the nodes (points and tangent nodes)
    r: np.ndarray  # (N, 3) from each node's bone origin to the node
    u: np.ndarray  # (S, 3) unit vector of each straight segment (zero if of zero length)
    length: np.ndarray  # (M,) path lengths
    speed: np.ndarray  # (M,) lengthening speeds
    active: np.ndarray  # (W,) which wraps are engaged
    arc: tuple  # per-wrap frame for drawing: centre, e1, e2, n, radius, theta1, phi, h1, h2
    buf: np.ndarray | None = None  # the compiled kernel's output buffer these arrays are views of


def _unit(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = np.sqrt(np.einsum("...i,...i->...", v, v))
    return v / np.maximum(n, 1e-15)[..., None], n


#: A surface's quadrant as OpenSim's wrap axis and sign (0: all)
QUADRANTS = {"all": (0, 0), "+x": (0, 1), "-x": (0, -1), "+y": (1, 1), "-y": (1, -1)}
QUADRANTS |= {"+z": (2, 1), "-z": (2, -1)}


def shares_segments(m) -> bool:
    """Whether two of a muscle's OpenSim path wraps may wrap one segment (then it is iterated)."""
    spans = [w.range or (1, len(m.path)) for w in m.wraps if w.active]
    return any(max(a[0], b[0]) < min(a[1], b[1]) for k, a in enumerate(spans) for b in spans[k + 1 :])


def _wrap_entry(w):
    """A path wrap as a layout entry: its tangent nodes on its surface's bone."""
    from body.model import PathPoint, Wrap, rpy_matrix

    s = w.surface
    cylinder = s.type == "cylinder"
    axis = tuple(rpy_matrix(s.rpy)[:, 2]) if cylinder else None
    kind = "cylinder" if cylinder else "sphere"  # the node layout's; the kernel knows better
    return PathPoint(wrap=Wrap(bone=s.bone, type=kind, center=s.center, radius=s.size(), axis=axis))


def _entries(m, iterated: bool):
    """A muscle's path entries, each OpenSim path wrap's candidate (entry, wrap, segment's points)
    before the second point of each segment of its range; an iterated muscle's points alone."""
    for k, p in enumerate(m.path):
        for i, w in enumerate(m.wraps if not iterated else ()):
            lo, hi = w.range or (1, len(m.path))
            if k and lo <= k <= hi - 1 and w.active:
                yield (_wrap_entry(w), i, k - 1, k)
        yield p


class _Imported:
    """The plan arrays of conditional points and OpenSim's wraps (empty for the platform's models)."""

    def __init__(self, model: BodyModel):
        self.model = model
        self.coords = {c.name: c for c in model.implied_coordinates()}
        self.points: list[list[int]] = []  # per muscle, its point nodes
        self.cond: list[tuple] = []
        self.moving: list[tuple] = []  # (node, muscle, Moving)
        self.iter: list[tuple] = []  # (muscle, first node, points, first wrap, wraps): iterated
        self.cand: dict[int, tuple] = {}  # wrap index -> (muscle, PathWrap, its number, point a, point b)
        self.groups: dict[tuple[int, int], int] = {}

    @property
    def any(self) -> bool:
        return bool(self.cond or self.cand or self.moving)

    def point(self, node: int, muscle: int, p) -> None:
        while len(self.points) <= muscle:
            self.points.append([])
        self.points[muscle].append(node)
        if p.when is not None:
            c = self.coords[p.when.coordinate]
            self.cond.append((node, self.model.dof_index(c), c.scale, *p.when.range))
        if p.moving is not None:
            self.moving.append((node, muscle, p.moving))

    def candidate(self, t1: int, w: int, entry, i: int, a: int | None, b: int | None) -> None:
        m = len(self.points) - 1
        group = -1 if a is None else self.groups.setdefault((m, i), len(self.groups))  # -1: iterated
        self.cand[w] = (m, self.model.muscles[m].wraps[i], group, a or 0, b or 0)

    def iterated(self, muscle: int, first: int, n_points: int, first_wrap: int) -> None:
        self.iter.append((muscle, first, n_points, first_wrap, len(self.model.muscles[muscle].wraps)))

    def arrays(self, n_nodes: int, w_t1: list[int], starts: list[int]) -> dict[str, np.ndarray]:
        from body.model import rpy_matrix

        n_wraps = len(w_t1)
        prev, nxt = np.full(n_nodes, -1), np.full(n_nodes, -1)
        for nodes in self.points:
            for j, node in enumerate(nodes):
                prev[node] = nodes[j - 1] if j else -1
                nxt[node] = nodes[j + 1] if j + 1 < len(nodes) else -1
        c = np.array(self.cond, dtype=float).reshape(-1, 5)
        ints = {k: np.zeros(n_wraps, dtype=np.int32) for k in ("w_osim", "w_pa", "w_pb", "w_first", "w_last")}
        ints |= {k: np.zeros(n_wraps, dtype=np.int32) for k in ("w_single", "w_qaxis", "w_qsign")}
        ints["w_group"] = np.full(n_wraps, -1, dtype=np.int32)
        ints["w_off"] = np.zeros(n_wraps, dtype=np.int32)
        rot, length = np.tile(np.eye(3), (n_wraps, 1, 1)), np.zeros(n_wraps)
        dims, ints["w_method"] = np.ones((n_wraps, 3)), np.zeros(n_wraps, dtype=np.int32)
        for w, (m, pw, group, a, b) in self.cand.items():
            nodes, s = self.points[m], pw.surface
            lo, hi = pw.range or (1, len(self.model.muscles[m].path))
            ints["w_osim"][w] = {"cylinder": 1, "sphere": 2, "ellipsoid": 3}[s.type]
            ints["w_method"][w] = ("hybrid", "midpoint", "axial").index(pw.method)
            dims[w] = s.dimensions or (s.size(),) * 3
            ints["w_group"][w] = group
            ints["w_pa"][w], ints["w_pb"][w] = (nodes[a], nodes[b]) if group >= 0 else (0, 0)
            ints["w_first"][w], ints["w_last"][w] = nodes[lo - 1], nodes[hi - 1]
            ints["w_single"][w] = len(self.model.muscles[m].wraps) == 1  # inactive ones count
            ints["w_off"][w] = not pw.active
            ints["w_qaxis"][w], ints["w_qsign"][w] = QUADRANTS[s.quadrant]
            rot[w], length[w] = rpy_matrix(s.rpy), s.length or 0.0
        return dict(
            pt_prev=prev.astype(np.int32),
            pt_next=nxt.astype(np.int32),
            c_node=c[:, 0].astype(np.int32),
            c_dof=c[:, 1].astype(np.int32),
            c_scale=c[:, 2].copy(),
            c_lo=c[:, 3].copy(),
            c_hi=c[:, 4].copy(),
            **ints,
            w_rot=rot.reshape(-1),
            w_length=length,
            w_dims=dims.reshape(-1),
            **self.moving_arrays(n_nodes, w_t1, starts),
            **self.iterated_arrays(),
        )

    def iterated_arrays(self) -> dict[str, np.ndarray]:
        """The plan of the iterated muscles: per muscle its first node, points, first wrap, wraps,
        index and the start of its path in the buffer."""
        cols = list(zip(*self.iter)) if self.iter else [()] * 5
        caps = [n + 2 * w for _, _, n, _, w in self.iter]
        out = {
            k: np.array(v, dtype=np.int32)
            for k, v in zip(("im_muscle", "im_first", "im_npts", "im_wrap0", "im_nwraps"), cols)
        }
        out["im_path0"] = np.array(np.cumsum([0] + caps)[:-1], dtype=np.int32)
        return out

    def moving_arrays(self, n_nodes: int, w_t1: list[int], starts: list[int]) -> dict[str, np.ndarray]:
        """The plan of the moving points and of their curves' cubic pieces (body.curves)."""
        from body.curves import table
        from body.model import rpy_matrix

        node_wrap = np.full(n_nodes, -1, dtype=np.int32)
        for k, t1 in enumerate(w_t1):
            node_wrap[t1] = node_wrap[t1 + 1] = k
        ints = {
            k: [] for k in ("mv_node", "mv_dof", "mv_curve", "mv_first", "mv_last", "mv_muscle", "mv_iter")
        }
        iterated = {muscle: k for k, (muscle, *_) in enumerate(self.iter)}
        reals = {k: [] for k in ("mv_scale", "mv_lo", "mv_hi", "mv_R", "mv_o")}
        curves = {k: [] for k in ("cv_start", "cv_n", "cv_knots", "cv_coef", "cv_before", "cv_after")}
        for node, muscle, mv in self.moving:
            c = self.coords[mv.coordinate]
            lo, hi = mv.range or (-np.inf, np.inf)
            ints["mv_node"].append(node)
            ints["mv_dof"].append(self.model.dof_index(c))
            ints["mv_first"].append(starts[muscle])
            ints["mv_last"].append(starts[muscle + 1] - 1)
            ints["mv_muscle"].append(muscle)
            ints["mv_iter"].append(iterated.get(muscle, -1))
            reals["mv_scale"].append(c.scale)
            reals["mv_lo"].append(lo)
            reals["mv_hi"].append(hi)
            reals["mv_R"].append(rpy_matrix(mv.rpy).reshape(-1))
            reals["mv_o"].append(mv.origin)
            for curve in (mv.x, mv.y, mv.z):
                knots, coefs, before, after = table(curve)
                ints["mv_curve"].append(len(curves["cv_n"]))
                curves["cv_start"].append(sum(curves["cv_n"]))
                curves["cv_n"].append(len(knots))
                curves["cv_knots"].append(knots)
                curves["cv_coef"].append(coefs.reshape(-1))
                curves["cv_before"].append(before)
                curves["cv_after"].append(after)
        out = {k: np.array(v, dtype=np.int32) for k, v in ints.items()}
        out |= {k: np.array(v, dtype=float).reshape(-1) for k, v in reals.items()}
        out |= {k: np.array(curves[k], dtype=np.int32) for k in ("cv_start", "cv_n")}
        out |= {k: np.concatenate(curves[k]) if curves[k] else np.zeros(0) for k in ("cv_knots", "cv_coef")}
        out |= {k: np.array(curves[k], dtype=float) for k in ("cv_before", "cv_after")}
        return out | {"node_wrap": node_wrap}


class MusclePaths:
    """`compiled=True` (default, see COMPILED): evaluate, wrench and draw_points run in C
    (body/src/paths.c, via body.cpaths), which also offers forward kinematics and joint forces along
    the model's joint tree (`self.kernel`); `compiled=False`: the numpy code below, the reference."""

    arc_samples = ARC_SAMPLES

    def __init__(self, model: BodyModel, compiled: bool | None = None):
        bones = [b.name for b in model.bones]
        node_bone, node_local, fixed, starts, seg_a, seg_m = [], [], [], [], [], []
        w_bone, w_center, w_axis, w_radius, w_cyl, w_node, w_muscle = [], [], [], [], [], [], []
        imp = _Imported(model)
        for m_i, m in enumerate(model.muscles):
            starts.append(len(node_bone))
            iterated = shares_segments(m)
            entries = list(_entries(m, iterated))
            if iterated:  # its wraps' tangent nodes after its points, its segments the kernel's to find
                imp.iterated(m_i, len(node_bone), len(m.path), len(w_node))
                entries += [(_wrap_entry(w), i, None, None) for i, w in enumerate(m.wraps)]
            for k, p in enumerate(entries):
                if k and not iterated:  # a straight segment from the previous node (a point, or a
                    # wrap's T2) to this entry's first
                    seg_a.append(len(node_bone) - 1)
                    seg_m.append(m_i)
                if isinstance(p, tuple):  # a candidate of an OpenSim path wrap (imported models)
                    imp.candidate(len(node_bone), len(w_node), *p)
                    p = p[0]
                if p.wrap is None:
                    imp.point(len(node_bone), m_i, p)
                    if p.moving is None:
                        fixed.append(len(node_bone))
                    node_bone.append(bones.index(p.bone))
                    node_local.append(p.at or (0.0, 0.0, 0.0))
                    continue
                w = p.wrap
                w_node.append(len(node_bone))  # T1; T2 follows; A before, B after
                w_bone.append(bones.index(w.bone))
                w_center.append(w.center)
                w_axis.append(w.axis or (0.0, 0.0, 1.0))
                w_radius.append(w.radius)
                w_cyl.append(w.type == "cylinder")
                w_muscle.append(m_i)
                node_bone += [bones.index(w.bone)] * 2
                node_local += [(0.0, 0.0, 0.0)] * 2
        starts.append(len(node_bone))
        self.imported = imp.arrays(len(node_bone), w_node, starts)
        starts.pop()
        self.names = [m.name for m in model.muscles]
        self.n_bones = len(bones)
        self.bone = np.array(node_bone, dtype=np.intp)
        self.fixed = np.array(fixed, dtype=np.intp)
        self.local = np.array(node_local, dtype=float).reshape(-1, 3)[self.fixed]
        self.starts = np.array(starts + [len(node_bone)], dtype=np.intp)
        t1 = np.array(w_node, dtype=np.intp)
        self.w_t1, self.w_t2, self.w_a, self.w_b = t1, t1 + 1, t1 - 1, t1 + 2
        self.w_bone = np.array(w_bone, dtype=np.intp)
        self.w_center = np.array(w_center, dtype=float).reshape(-1, 3)
        self.w_axis = _unit(np.array(w_axis, dtype=float).reshape(-1, 3))[0]
        self.w_radius = np.array(w_radius, dtype=float)
        self.w_cyl = np.array(w_cyl, dtype=bool)
        self.w_muscle = np.array(w_muscle, dtype=np.intp)
        # straight segments: between consecutive nodes; a wrap's (T1, T2) pair is its arc, not one
        self.seg_a = np.array(seg_a, dtype=np.intp)
        self.seg_b = self.seg_a + 1
        self.seg_muscle = np.array(seg_m, dtype=np.intp)
        # drawing layout: each wrap's two tangent nodes become ARC_SAMPLES points
        extra = np.zeros(len(node_bone) + 1, dtype=np.intp)
        extra[self.w_t2 + 1] = ARC_SAMPLES - 2
        self.draw_index = np.arange(len(node_bone)) + np.cumsum(extra)[:-1]  # node -> drawing slot
        self.draw_starts = self.starts + np.cumsum(extra)[self.starts]
        self.n_draw = int(self.draw_starts[-1])
        self.compiled = compiled = COMPILED if compiled is None else compiled
        if not compiled and imp.any:
            raise ValueError(
                "conditional points and OpenSim's wraps are computed by the compiled path kernel alone"
            )
        self.kernel = None
        if compiled:
            from body.cpaths import Kernel

            self.kernel = Kernel(self, model)

    @property
    def n_muscles(self) -> int:
        return len(self.names)

    @property
    def n_wraps(self) -> int:
        return len(self.w_radius)

    def evaluate(
        self, R: np.ndarray, p: np.ndarray, v: np.ndarray, w: np.ndarray, q=None, qd=None
    ) -> PathState:
        """Lengths and speeds from bone rotations R (B,3,3), origins p, origin velocities v, spins w
        (and the joint positions and velocities q, qd, for conditional and moving points)."""
        if self.kernel is not None:
            return self.from_buffer(self.kernel.buffer(R, p, v, w, q, qd))
        b = self.bone
        x = np.empty((len(b), 3))
        x[self.fixed] = np.einsum("pij,pj->pi", R[b[self.fixed]], self.local) + p[b[self.fixed]]
        arc_len, active, arc = self._wrap(R, p, x)
        r = x - p[b]
        xd = v[b] + np.cross(w[b], r)
        off = ~active
        for t in (self.w_t1, self.w_t2):  # inactive wraps: tangent nodes ride on A
            xd[t[off]] = xd[self.w_a[off]]
        d = x[self.seg_b] - x[self.seg_a]
        u, seg_len = _unit(d)
        seg_rate = np.einsum("si,si->s", xd[self.seg_b] - xd[self.seg_a], u)
        m = self.n_muscles
        length = np.bincount(self.seg_muscle, seg_len, m) + np.bincount(self.w_muscle, arc_len, m)
        return PathState(x, r, u, length, np.bincount(self.seg_muscle, seg_rate, m), active, arc)

    def from_buffer(self, buf: np.ndarray) -> PathState:
        """The path state in a compiled kernel's output buffer (its arrays are views of it)."""
        x, r, u, length, speed, active, C, e1, e2, n, th1, phi, h1, h2, *_ = self.kernel.views(buf)
        return PathState(
            x,
            r,
            u,
            length,
            speed,
            active > 0.5,
            (C, e1, e2, n, self.w_radius, th1, phi, h1, h2) if self.n_wraps else (),
            buf,
        )

    def _buffer(self, s: PathState) -> np.ndarray:
        """The kernel's buffer of a state (packed from its arrays if numpy made it)."""
        if s.buf is not None:
            return s.buf
        W, I = self.n_wraps, self.kernel.n_ipath(self)  # noqa: E741
        arc = s.arc if W else (np.zeros((0, 3)),) * 4 + (None,) + (np.zeros(0),) * 4
        C, e1, e2, n, _, th1, phi, h1, h2 = arc
        parts = [
            s.x,
            s.r,
            s.u,
            s.length,
            s.speed,
            s.active.astype(float),
            C,
            e1,
            e2,
            n,
            th1,
            phi,
            h1,
            h2,
            np.zeros(W),
            np.arange(len(s.x), dtype=float),
            np.zeros(3 * len(self.imported["mv_node"])),
            np.full(I, -1.0),
            np.zeros(3 * I),
        ]
        return np.concatenate(
            [np.ravel(a) for a in parts] + [np.zeros(max(self.kernel.size, 1) - self.kernel.size)]
        )

    def _wrap(self, R, p, x):
        """Tangent nodes of every wrap written into x; returns arc lengths, active mask, arc frames."""
        W = self.n_wraps
        if W == 0:
            z = np.zeros(0)
            return z, np.zeros(0, dtype=bool), ()
        Rw = R[self.w_bone]
        C = np.einsum("wij,wj->wi", Rw, self.w_center) + p[self.w_bone]
        A, B = x[self.w_a], x[self.w_b]
        a, b = A - C, B - C
        ax = np.einsum("wij,wj->wi", Rw, self.w_axis)
        # plane normal: the cylinder's axis, or the normal of the plane through A, B and a sphere's centre
        n_sph, s_norm = _unit(np.cross(a, b))
        fallback = _unit(np.cross(a, np.where(np.abs(a[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])))[0]
        n_sph = np.where((s_norm > 1e-12)[:, None], n_sph, fallback)
        n = np.where(self.w_cyl[:, None], ax, n_sph)
        ha, hb = np.einsum("wi,wi->w", a, n), np.einsum("wi,wi->w", b, n)
        a2, b2 = a - ha[:, None] * n, b - hb[:, None] * n
        z = np.einsum("wi,wi->w", np.cross(a2, b2), n)
        n = np.where((z < 0)[:, None], -n, n)  # orient the plane so the path turns counter-clockwise
        ha, hb = np.where(z < 0, -ha, ha), np.where(z < 0, -hb, hb)
        e1, da = _unit(a2)
        e2 = np.cross(n, e1)
        db = np.sqrt(np.einsum("wi,wi->w", b2, b2))
        delta = np.arctan2(np.abs(z), np.einsum("wi,wi->w", a2, b2))  # angle A -> B about n, in [0, pi]
        rad = self.w_radius
        outside = (da > rad) & (db > rad)
        ca, cb = np.clip(rad / np.maximum(da, 1e-15), -1, 1), np.clip(rad / np.maximum(db, 1e-15), -1, 1)
        al, bl = np.arccos(ca), np.arccos(cb)
        phi = delta - al - bl
        active = outside & (phi > 0)
        phi = np.where(active, phi, 0.0)
        la = np.sqrt(np.maximum(da * da - rad * rad, 0))
        lb = np.sqrt(np.maximum(db * db - rad * rad, 0))
        L2 = np.maximum(la + rad * phi + lb, 1e-15)
        dh = hb - ha
        h1, h2 = ha + dh * la / L2, ha + dh * (la + rad * phi) / L2
        th1, th2 = al, al + phi

        def on_surface(th, h):
            return C + rad[:, None] * (np.cos(th)[:, None] * e1 + np.sin(th)[:, None] * e2) + h[:, None] * n

        on = active[:, None]
        x[self.w_t1] = np.where(on, on_surface(th1, h1), A)
        x[self.w_t2] = np.where(on, on_surface(th2, h2), A)
        arc_len = np.where(active, np.hypot(rad * phi, h2 - h1), 0.0)
        return arc_len, active, (C, e1, e2, n, rad, th1, phi, h1, h2)

    def wrench(self, tension: np.ndarray, s: PathState) -> tuple[np.ndarray, np.ndarray]:
        """Per-bone world force (B,3) and torque about the bone origin (B,3) from muscle tensions."""
        if self.kernel is not None:
            return self.kernel.wrench(tension, self._buffer(s))
        f = np.maximum(tension, 0.0)[self.seg_muscle][:, None] * s.u
        fp = np.zeros_like(s.x)
        np.add.at(fp, self.seg_a, f)
        np.add.at(fp, self.seg_b, -f)
        off = ~s.active
        if (
            off.any()
        ):  # an inactive wrap's tangent nodes carry A's force (they sit on A, not on the wrap bone)
            a = self.w_a[off]
            np.add.at(fp, a, fp[self.w_t1[off]] + fp[self.w_t2[off]])
            fp[self.w_t1[off]] = 0.0
            fp[self.w_t2[off]] = 0.0
        force = np.zeros((self.n_bones, 3))
        torque = np.zeros((self.n_bones, 3))
        np.add.at(force, self.bone, fp)
        np.add.at(torque, self.bone, np.cross(s.r, fp))
        return force, torque

    def draw_points(self, s: PathState) -> np.ndarray:
        """(n_draw, 3) polyline points of every muscle, each wrap's arc sampled; split by draw_starts."""
        if self.kernel is not None:
            return self.kernel.draw(self._buffer(s), self.n_draw)
        out = np.empty((self.n_draw, 3))
        out[self.draw_index] = s.x
        if self.n_wraps:
            C, e1, e2, n, rad, th1, phi, h1, h2 = s.arc
            f = np.linspace(0.0, 1.0, ARC_SAMPLES)[None, :]
            th, h = th1[:, None] + phi[:, None] * f, h1[:, None] + (h2 - h1)[:, None] * f
            pts = (
                C[:, None]
                + rad[:, None, None]
                * (np.cos(th)[..., None] * e1[:, None] + np.sin(th)[..., None] * e2[:, None])
                + h[..., None] * n[:, None]
            )
            pts = np.where(s.active[:, None, None], pts, s.x[self.w_a][:, None])
            out[self.draw_index[self.w_t1][:, None] + np.arange(ARC_SAMPLES)] = pts
        return out

    def polylines(self, s: PathState) -> list[np.ndarray]:
        """Each muscle's points in the world, arcs sampled, for drawing."""
        x = self.draw_points(s)
        return [x[a:b] for a, b in zip(self.draw_starts[:-1], self.draw_starts[1:])]

"""Muscle path geometry, vectorised over every point of every muscle.

A path is a chain of points fixed to bones (origin, via points, insertion). Its length is the sum
of its straight segments; its lengthening speed is Σ (v_b − v_a)·û from the points' velocities
(rigid-body kinematics, not a finite difference); the tension T pulls each segment's end points
toward each other, +T û on the first and −T û on the second, summed per bone into one force and
one torque about the bone's origin so a backend applies two vectors per bone, not one per point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from body.model import BodyModel


@dataclass
class PathState:
    x: np.ndarray  # (P, 3) world positions of the points
    r: np.ndarray  # (P, 3) from each point's bone origin to the point
    u: np.ndarray  # (S, 3) unit vector of each segment, first point to second
    length: np.ndarray  # (M,) path lengths
    speed: np.ndarray  # (M,) lengthening speeds


class MusclePaths:
    def __init__(self, model: BodyModel):
        bones = [b.name for b in model.bones]
        bone, local, seg_a, seg_m, starts = [], [], [], [], []
        for m_i, m in enumerate(model.muscles):
            starts.append(len(bone))
            for k, p in enumerate(m.path):
                if k:
                    seg_a.append(len(bone) - 1)
                    seg_m.append(m_i)
                bone.append(bones.index(p.bone))
                local.append(p.at)
        self.names = [m.name for m in model.muscles]
        self.n_bones = len(bones)
        self.bone = np.array(bone, dtype=np.intp)
        self.local = np.array(local, dtype=float).reshape(-1, 3)
        self.seg_a = np.array(seg_a, dtype=np.intp)
        self.seg_b = self.seg_a + 1
        self.seg_muscle = np.array(seg_m, dtype=np.intp)
        self.starts = np.array(starts + [len(bone)], dtype=np.intp)

    @property
    def n_muscles(self) -> int:
        return len(self.names)

    def evaluate(self, R: np.ndarray, p: np.ndarray, v: np.ndarray, w: np.ndarray) -> PathState:
        """Lengths and speeds from bone rotations R (B,3,3), origins p, origin velocities v, spins w."""
        b = self.bone
        r = np.einsum("pij,pj->pi", R[b], self.local)
        x = r + p[b]
        xd = v[b] + np.cross(w[b], r)
        d = x[self.seg_b] - x[self.seg_a]
        seg_len = np.sqrt(np.einsum("si,si->s", d, d))
        u = d / np.maximum(seg_len, 1e-12)[:, None]
        seg_rate = np.einsum("si,si->s", xd[self.seg_b] - xd[self.seg_a], u)
        m = self.n_muscles
        return PathState(x, r, u, np.bincount(self.seg_muscle, seg_len, m), np.bincount(self.seg_muscle, seg_rate, m))

    def wrench(self, tension: np.ndarray, s: PathState) -> tuple[np.ndarray, np.ndarray]:
        """Per-bone world force (B,3) and torque about the bone origin (B,3) from muscle tensions."""
        f = tension[self.seg_muscle][:, None] * s.u
        fp = np.zeros_like(s.x)
        np.add.at(fp, self.seg_a, f)
        np.add.at(fp, self.seg_b, -f)
        force = np.zeros((self.n_bones, 3))
        torque = np.zeros((self.n_bones, 3))
        np.add.at(force, self.bone, fp)
        np.add.at(torque, self.bone, np.cross(s.r, fp))
        return force, torque

    def polylines(self, s: PathState) -> list[np.ndarray]:
        """Each muscle's points in the world, for drawing."""
        return [s.x[a:b] for a, b in zip(self.starts[:-1], self.starts[1:])]

"""The body as a participant: tensions in, path lengths and speeds out, one physics step each."""

from __future__ import annotations

import math

import numpy as np

from body import load_body
from common.errors import RunError
from cosim.participant import LOG_FLAG, Participant


class BodyHost(Participant):
    name = "body"

    def __init__(self, scenario):
        self.sc = scenario
        self.body = load_body(
            scenario.body.model,
            scenario.body.engine,
            target=scenario.body.target,
            seed=scenario.seed,
            friction=scenario.body.joint_friction,
            task=scenario.body.task,
            collide=scenario.body.collide,
            substeps=scenario.body.substeps,
        )
        self.h = scenario.step

    def init(self, info: dict) -> dict:
        self.body.reset()
        L, v = self.body.muscle_state()
        return {
            "engine": self.body.engine,
            "dofs": self.body.dofs,
            "muscles": self.body.muscle_names,
            "bones": self.body.bone_names,
            "L0": L.tolist(),
            "v0": v.tolist(),
            "q0": self.body.positions().tolist(),
            "shapes": [
                None if b.shape is None else b.shape.model_dump(mode="json") | {"color": list(b.color)}
                for b in self.body.model.bones
            ],
            "path_starts": self.body.paths.draw_starts.tolist(),  # muscle polylines, wrap arcs sampled
            "task": self._has_task(),
        }

    def _has_task(self) -> bool:
        """A target and a hand to watch: drawing data then carry the bottle and the nearest hand."""
        return getattr(self.body, "target_position", lambda: None)() is not None and bool(
            self.body.model.task.hands
        )

    def finish(self) -> dict:
        return self.body.metrics()

    def step(self, n: int, inputs: np.ndarray, flags: int = 0) -> np.ndarray:
        """inputs: tensions (M). Returns the reply `StepReply` lays out (drawing data when flagged)."""
        # never let a NaN in: the path kernel's clipping would turn it into slack
        if not math.isfinite(inputs.sum()):
            names = [m for m, b in zip(self.body.muscle_names, ~np.isfinite(inputs)) if b]
            raise RunError(
                f"body ({self.body.engine}): non-finite tension for {', '.join(names)} "
                f"at t={n * self.h:.3f} s"
            )
        self.body.step(inputs, self.h)
        if not self.body.finite():
            raise RunError(f"body ({self.body.engine}): non-finite state at t={(n + 1) * self.h:.3f} s")
        L, v = self.body.muscle_state()
        parts = [L, v, self.body.positions()]
        if flags & LOG_FLAG:
            p, q = self.body.bone_poses()
            parts += [p.ravel(), q.ravel(), self.body.paths.draw_points(self.body.path_state()).ravel()]
            if self._has_task():
                parts += [
                    self.body.target_position(),
                    np.asarray(self.body.task_state()["hand_pos"], dtype=float),
                ]
        return np.concatenate(parts)

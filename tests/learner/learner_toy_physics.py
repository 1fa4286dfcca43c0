"""A made-up analytic "physics" for exercising the learning loop without a body.

The hand velocity is a fixed linear map of the motor voltages, integrated from a fixed start;
contact is declared when the hand comes within 5 cm of the target, and the trial then ends.
"""

from __future__ import annotations

import numpy as np

from learner import Action, LearnerConfig, TrialResult, voltages

N_MOTORS = 6
DT = 0.01
CONTACT_RADIUS = 0.05
CENTER = np.array([-0.05, 0.04, 0.0])
ZONE_RADIUS = 0.15


def toy_config(**kw) -> LearnerConfig:
    return LearnerConfig(target_zone_diameter_m=2 * ZONE_RADIUS, target_zone_center_m=tuple(CENTER), **kw)


class ToyArm:
    def __init__(self, cfg: LearnerConfig, seed: int = 42) -> None:
        self.cfg = cfg
        self.m = np.random.default_rng(seed).normal(0.0, 0.25, (3, N_MOTORS))

    def __call__(self, target: np.ndarray, action: Action) -> TrialResult:
        cfg = self.cfg
        n_steps = int(round(cfg.trial_max_s / DT))
        v = voltages(action, DT, n_steps, cfg)
        h = np.vstack([np.zeros(3), np.cumsum(v @ self.m.T, axis=0) * DT])
        per = int(round(cfg.control_tick_s / DT))
        ticks = h[::per][: int(round(cfg.trial_max_s / cfg.control_tick_s)) + 1]
        d = np.linalg.norm(ticks - target, axis=1)
        hit = np.nonzero(d < CONTACT_RADIUS)[0]
        contact = None
        if hit.size:
            k = int(hit[0])
            ticks, d = ticks[: k + 1], d[: k + 1]
            contact = float(np.linalg.norm(ticks[k] - ticks[max(k - 1, 0)]) / cfg.control_tick_s)
        return TrialResult(distances=d, contact_speed=contact, hand_positions=ticks)


def sample_target(rng: np.random.Generator) -> np.ndarray:
    while True:
        p = rng.uniform(-1.0, 1.0, 3)
        if np.linalg.norm(p) <= 1.0:
            return CENTER + p * ZONE_RADIUS

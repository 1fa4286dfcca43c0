"""Reward (paper eqs 9-11) and the five trial outcome categories of the paper's figure 8.

R = R_s + R_z. The strike reward R_s = kappa (2 - v / v_fast) for v <= v_fast and kappa above is
paid on any contact with the target (a slow touch earns the most). The zonal reward sums
(1 - d_t / r) over the 100 ms ticks at which the hand is within r of the target.

Outcomes, one per trial: ``touch`` (contact at <= 0.1 m/s), ``strike`` (contact faster),
``high_zonal`` / ``low_zonal`` (zonal reward only, at or above / below the running mean zonal
reward of earlier zonal-only trials), ``none`` (no reward at all, which includes failed trials).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .config import LearnerConfig

OUTCOMES: tuple[str, ...] = ("none", "low_zonal", "high_zonal", "strike", "touch")
CONTACT: tuple[str, ...] = ("strike", "touch")  # the outcomes with a contact, counted as strike+touch


def strike_reward(speed: float | None, kappa: float, v_fast: float) -> float:
    """R_s for a contact at hand speed `speed` (m/s); 0 when there was no contact (None)."""
    if speed is None:
        return 0.0
    v = abs(float(speed))
    return kappa * (2.0 - v / v_fast) if v <= v_fast else kappa


def zonal_reward(distances: np.ndarray, radius: float) -> float:
    """R_z = sum over ticks with d_t <= r of (1 - d_t / r)."""
    d = np.asarray(distances, dtype=float)
    d = d[np.isfinite(d)]
    inside = d <= radius
    return float(np.sum(1.0 - d[inside] / radius))


@dataclass(frozen=True)
class Reward:
    strike: float
    zonal: float

    @property
    def total(self) -> float:
        return self.strike + self.zonal

    def to_dict(self) -> dict[str, Any]:
        return {"strike": self.strike, "zonal": self.zonal, "total": self.total}


def trial_reward(distances: np.ndarray, contact_speed: float | None, cfg: LearnerConfig) -> Reward:
    """R_s and R_z of one trial from per-tick hand-target distances and the contact speed."""
    return Reward(
        strike=strike_reward(contact_speed, cfg.kappa, cfg.v_fast),
        zonal=zonal_reward(distances, cfg.zonal_radius_m),
    )


def classify_outcome(
    contact_speed: float | None,
    zonal: float,
    mean_zonal: float | None,
    strike_speed_min: float,
) -> str:
    """One of OUTCOMES. mean_zonal None (no earlier zonal-only trial) makes a zonal trial high."""
    if contact_speed is not None:
        return "strike" if abs(contact_speed) > strike_speed_min else "touch"
    if zonal <= 0.0:
        return "none"
    if mean_zonal is None or zonal >= mean_zonal:
        return "high_zonal"
    return "low_zonal"


def score_trial(result: Any, cfg: LearnerConfig, mean_zonal: float | None) -> tuple[Reward, str]:
    """The reward and outcome of a trial result (anything with `failed`, `distances` and
    `contact_speed`), its zonal reward judged against `mean_zonal`; a failed trial earns nothing
    and counts as "none"."""
    if result.failed:
        return Reward(0.0, 0.0), "none"
    r = trial_reward(result.distances, result.contact_speed, cfg)
    return r, classify_outcome(result.contact_speed, r.zonal, mean_zonal, cfg.strike_speed_min)


@dataclass
class RunningMean:
    """A running mean kept as its sum and count (JSON state), None before the first value."""

    total: float = 0.0
    count: int = 0

    @property
    def mean(self) -> float | None:
        return self.total / self.count if self.count else None

    def push(self, x: float) -> None:
        self.total += float(x)
        self.count += 1

    def to_dict(self) -> dict[str, Any]:
        return {"total": self.total, "count": self.count}

    @classmethod
    def from_dict(cls, d: dict[str, Any]):
        return cls(total=float(d["total"]), count=int(d["count"]))


class ZonalMean(RunningMean):
    """Running mean of the zonal reward of zonal-only (rewarded, no contact) trials."""

    def add(self, outcome: str, zonal: float) -> None:
        """Count a trial already classified against this mean, if it was zonal-only."""
        if outcome in ("low_zonal", "high_zonal"):
            self.push(zonal)

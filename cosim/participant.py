"""What the master talks to: a participant takes one batched input per step and returns one output.

Participants are the FMU host (every muscle's FMU chain) and the body host. The master reaches them
the same way whether they live in its process (`Local`) or in another one over zenoh
(`cosim.bus.Remote`): `init(dict) -> dict`, `step(n, inputs, flags) -> outputs`, `close()`.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod

import numpy as np

LOG_FLAG = 1  # this step's reply should carry drawing data (bone poses, path points)


class Participant(ABC):
    name: str

    @abstractmethod
    def init(self, info: dict) -> dict: ...

    @abstractmethod
    def step(self, n: int, inputs: np.ndarray, flags: int = 0) -> np.ndarray: ...

    def finish(self) -> dict:
        """End-of-run figures for the summary (e.g. the body's task metrics)."""
        return {}

    def request(self, msg: dict) -> dict:
        """A JSON request outside the step loop (a trial for a worker)."""
        raise NotImplementedError(f"{self.name} takes no requests")

    def close(self) -> None:
        pass


class Local:
    """A participant in the master's own process, called directly; keeps its wall time."""

    def __init__(self, participant: Participant):
        self.p = participant
        self.name = participant.name
        self.wall_s = 0.0

    def init(self, info: dict) -> dict:
        return self.p.init(info)

    def step(self, n: int, inputs: np.ndarray, flags: int = 0) -> np.ndarray:
        t0 = time.perf_counter()
        out = self.p.step(n, inputs, flags)
        self.wall_s += time.perf_counter() - t0
        return out

    def finish(self) -> dict:
        return self.p.finish()

    def close(self) -> None:
        self.p.close()

"""One reaching trial, as a worker runs it: reset to the ready pose, play an action, watch the hand.

The action's motor voltages come from the learner's own signal code (learner.signal), sampled at
the physics step; the hand-target distance and the nearest hand's position are read at every
control tick (100 ms: at the first 3 ms step that reaches k · 100 ms, on the integer time base); the trial ends at trial_max_s or at the first tick after a hand touches
the target. A fault (an FMU error status, NaN in the physics) fails the trial with its reason;
the runner is rebuilt so the next trial starts clean.
"""

from __future__ import annotations

import time

import numpy as np

from cosim.body_host import BodyHost
from cosim.errors import RunError
from cosim.fmu_host import FmuHost


class TrialRunner:
    def __init__(self, scenario):
        self.sc = scenario
        self.cfg = scenario.learning.config
        self.h = scenario.step
        self.tick_s = self.cfg.control_tick_s
        self.max_steps = int(round(self.cfg.trial_max_s / self.h))
        self.supply = scenario.drive.supply_V
        self._build()

    def _build(self) -> None:
        self.host = BodyHost(self.sc)
        self.body = self.host.body
        info = self.host.init({})
        self.muscles = info["muscles"]
        self.fmu = FmuHost(self.sc, self.muscles)

    def run(self, target, action) -> dict:
        """Play `action` (learner.action.Action) at `target` (3,); a JSON-friendly result."""
        from learner.signal import voltages

        t0 = time.perf_counter()
        try:
            return self._run(np.asarray(target, dtype=float), voltages(action, self.h, self.max_steps, self.cfg), t0)
        except Exception as e:  # FMUError, RunError, NaN: the trial fails, the worker goes on
            reason = str(e) or type(e).__name__
            self.close()
            self._build()
            return {"failed": True, "reason": reason, "distances": [], "hand_positions": [], "contact": None,
                    "steps": 0, "wall_s": time.perf_counter() - t0}

    def _run(self, target: np.ndarray, volts: np.ndarray, t0: float) -> dict:
        b, M, h = self.body, len(self.muscles), self.h
        b.set_target(target)
        b.reset()
        L, v = b.muscle_state()
        self.fmu.init({"L0": L.tolist(), "v0": v.tolist()})
        volts = np.clip(volts, -1.0, 1.0) * self.supply
        dists, hands, contact, n = [], [], None, 0
        next_tick = 1  # control ticks at k · tick_s, read at the first step that reaches them
        for n in range(self.max_steps):
            T = self.fmu.step(n, np.concatenate([volts[n], L, v]))[:M]
            b.step(T, h)
            if not b.finite():
                raise RunError(f"body ({b.engine}): non-finite state at t={(n + 1) * h:.3f} s")
            L, v = b.muscle_state()
            if (n + 1) * h >= next_tick * self.tick_s - 1e-9:
                next_tick += 1
                ts = b.task_state()
                dists.append(float(ts["distance"]))
                hands.append([float(x) for x in ts["hand_pos"]])
                if ts["contact"] is not None:
                    contact = ts["contact"]
                    break
        return {"failed": False, "reason": None, "distances": dists, "hand_positions": hands, "contact": contact,
                "steps": n + 1, "wall_s": time.perf_counter() - t0}

    def close(self) -> None:
        for part in (getattr(self, "fmu", None), getattr(self, "host", None)):
            if part is not None:
                try:
                    part.close()
                except Exception:
                    pass

"""Scripted drives: each muscle's motor voltage as a piecewise-linear waveform of time."""

from __future__ import annotations

import numpy as np


def voltage_table(scenario, muscles: list[str]) -> np.ndarray:
    """Voltages (n_steps, M) at t = n·step; muscles without a waveform get 0 V."""
    t = np.arange(scenario.n_steps) * scenario.step
    table = np.zeros((len(t), len(muscles)))
    for k, m in enumerate(muscles):
        w = scenario.drive.waveforms.get(m)
        if w is not None:
            table[:, k] = np.interp(t, w.t, w.V)
    return table

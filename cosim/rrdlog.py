"""Rerun logging of a run: bones and cables in 3D (cables coloured by tension), the bottle, the
nearest hand and its path, and time series.

Time series are buffered and sent as columns (`send_columns`), not one call per sample: logging is
a small share of a run. The file is flushed every few seconds of wall time so a run that stops
early still leaves a valid `.rrd`.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from body.model import Shape
from cosim.scenario import SIGNALS


def tension_colors(T: np.ndarray, T_ref: float = 100.0) -> np.ndarray:
    """Slack grey-blue to taut red, saturating at T_ref newtons."""
    a = np.clip(np.asarray(T) / T_ref, 0.0, 1.0)[:, None]
    lo, hi = np.array([90, 120, 200]), np.array([230, 40, 30])
    return (lo + a * (hi - lo)).astype(np.uint8)


def blueprint(signals: list[str]) -> rrb.Blueprint:
    plots = [rrb.TimeSeriesView(origin=f"signals/{s}", name=f"{s} [{SIGNALS[s][2]}]") for s in signals]
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", name="body"), rrb.Vertical(*plots), column_shares=[3, 2]
        ),
        rrb.TimePanel(state="collapsed"),
    )


class RrdLogger:
    def __init__(self, path: Path, scenario, body_info: dict, slots: list[str], flush_every_s: float = 2.0):
        self.path = Path(path)
        self.signals = list(scenario.logging.signals)
        self.rec = rr.RecordingStream("cosim", recording_id=f"{scenario.name}-{scenario.seed}")
        self.rec.save(str(self.path), default_blueprint=blueprint(self.signals))
        self.muscles = body_info["muscles"]
        self.bones = body_info["bones"]
        self.starts = np.array(body_info["path_starts"])
        self.slot_index = {s: k for k, s in enumerate(slots)}
        self.rows = np.array(
            [self.slot_index[f"{SIGNALS[s][0]}.{SIGNALS[s][1]}"] for s in self.signals], dtype=np.intp
        )
        self.buf_t: list[float] = []
        self.buf: list[np.ndarray] = []  # each step's slot table (S, M), kept as is: sliced at flush
        self.pose_t: list[float] = []
        self.pose_p: list[np.ndarray] = []
        self.pose_q: list[np.ndarray] = []
        self.pose_x: list[np.ndarray] = []
        self.pose_T: list[np.ndarray] = []
        self.task_t: list[float] = []
        self.target: list[np.ndarray] = []
        self.hand: list[np.ndarray] = []
        self.hand_path: list[np.ndarray] = []  # the whole run's, drawn once at the end
        self.flush_every, self.last_flush = flush_every_s, time.monotonic()
        self._static(body_info)

    def _static(self, info: dict) -> None:
        rr.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True, recording=self.rec)
        for name, shape in zip(self.bones, info["shapes"]):
            if shape is None:
                continue
            c, color = np.array(shape["center"]), [shape["color"]]
            if shape["type"] in ("capsule", "cylinder"):
                geometry = {k: v for k, v in shape.items() if k != "color"}
                axis = np.array(Shape.model_validate(geometry).direction())
                start = c - axis * shape["length"] / 2
                q = _quat_z_to(axis)
                arch = (
                    rr.Capsules3D(
                        lengths=[shape["length"]],
                        radii=[shape["radius"]],
                        translations=[start],
                        quaternions=[q],
                        colors=color,
                    )
                    if shape["type"] == "capsule"
                    else rr.Cylinders3D(
                        lengths=[shape["length"]],
                        radii=[shape["radius"]],
                        centers=[c],
                        quaternions=[q],
                        colors=color,
                    )
                )
            elif shape["type"] == "sphere":
                arch = rr.Ellipsoids3D(centers=[c], half_sizes=[[shape["radius"]] * 3], colors=color)
            else:
                arch = rr.Boxes3D(centers=[c], sizes=[shape["size"]], colors=color)
            rr.log(f"world/bones/{name}/shape", arch, static=True, recording=self.rec)
        for s in self.signals:
            for m in self.muscles:
                rr.log(f"signals/{s}/{m}", rr.SeriesLines(names=m), static=True, recording=self.rec)
        rr.log(
            "world/target",
            rr.Points3D.from_fields(radii=[0.035], colors=[[250, 250, 250]], labels=["bottle"]),
            static=True,
            recording=self.rec,
        )
        rr.log(
            "world/hand",
            rr.Points3D.from_fields(radii=[0.02], colors=[[40, 200, 90]], labels=["hand"]),
            static=True,
            recording=self.rec,
        )
        # muscle names and widths once; their paths and colours come as columns, per drawn step
        rr.log(
            "world/muscles",
            rr.LineStrips3D.from_fields(labels=self.muscles, radii=[0.004] * len(self.muscles)),
            static=True,
            recording=self.rec,
        )

    def on_step(self, t: float, slots: np.ndarray, drawing: tuple | None, tension: np.ndarray) -> None:
        """Buffer this step's signals; draw the body when drawing data came with the step."""
        self.buf_t.append(t)
        self.buf.append(slots[self.rows])  # a fancy index: a copy of just the logged signals
        if drawing is not None:
            p, q, x = drawing[:3]
            if len(drawing) == 5:
                self.task_t.append(t)
                self.target.append(drawing[3].copy())
                self.hand.append(drawing[4].copy())
                self.hand_path.append(drawing[4].copy())
            self.pose_t.append(t)
            self.pose_p.append(p)
            self.pose_q.append(q)
            self.pose_x.append(x)
            self.pose_T.append(np.array(tension))
        if time.monotonic() - self.last_flush > self.flush_every:
            self.flush()

    def flush(self) -> None:
        if self.buf_t:
            times = rr.TimeColumn("sim_time", duration=np.array(self.buf_t))
            data = np.stack(self.buf)  # (steps, signals, muscles)
            for j, s in enumerate(self.signals):
                for k, m in enumerate(self.muscles):
                    rr.send_columns(
                        f"signals/{s}/{m}",
                        indexes=[times],
                        columns=rr.Scalars.columns(scalars=data[:, j, k]),
                        recording=self.rec,
                    )
            self.buf, self.buf_t = [], []
        if self.pose_t:
            times = rr.TimeColumn("sim_time", duration=np.array(self.pose_t))
            P, Q = np.array(self.pose_p), np.array(self.pose_q)
            strips = [x[a:b] for x in self.pose_x for a, b in zip(self.starts[:-1], self.starts[1:])]
            colors = tension_colors(np.concatenate(self.pose_T))
            rr.send_columns(
                "world/muscles",
                indexes=[times],
                columns=rr.LineStrips3D.columns(strips=strips, colors=colors).partition(
                    [len(self.muscles)] * len(self.pose_t)
                ),
                recording=self.rec,
            )
            self.pose_x, self.pose_T = [], []
            if self.task_t:
                tt = rr.TimeColumn("sim_time", duration=np.array(self.task_t))
                one = [1] * len(self.task_t)
                rr.send_columns(
                    "world/target",
                    indexes=[tt],
                    columns=rr.Points3D.columns(positions=np.array(self.target)).partition(one),
                    recording=self.rec,
                )
                rr.send_columns(
                    "world/hand",
                    indexes=[tt],
                    columns=rr.Points3D.columns(positions=np.array(self.hand)).partition(one),
                    recording=self.rec,
                )
                self.task_t, self.target, self.hand = [], [], []
            for b, name in enumerate(self.bones):
                rr.send_columns(
                    f"world/bones/{name}",
                    indexes=[times],
                    columns=rr.Transform3D.columns(translation=P[:, b], quaternion=Q[:, b]),
                    recording=self.rec,
                )
            self.pose_t, self.pose_p, self.pose_q = [], [], []
        self.rec.flush()
        self.last_flush = time.monotonic()

    def close(self) -> None:
        self.flush()
        if len(self.hand_path) > 1:
            rr.log(
                "world/hand_path",
                rr.LineStrips3D([np.array(self.hand_path)], colors=[[40, 200, 90]], radii=0.003),
                static=True,
                recording=self.rec,
            )
        self.rec.disconnect()


def _quat_z_to(axis: np.ndarray) -> list[float]:
    """Quaternion (xyzw) turning +z onto a unit axis."""
    z = np.array([0.0, 0.0, 1.0])
    c = float(np.dot(z, axis))
    if c > 1 - 1e-12:
        return [0.0, 0.0, 0.0, 1.0]
    if c < -1 + 1e-12:
        return [1.0, 0.0, 0.0, 0.0]
    v = np.cross(z, axis)
    s = np.sqrt(2 * (1 + c))
    return [v[0] / s, v[1] / s, v[2] / s, s / 2]

"""Real-time factor of a torso run at a 3 ms step, in one process and with the FMU host split off,
and where the time of a step goes.

Runs the same scenario side by side in one invocation (so the ratios are meaningful on a shared
machine): all participants in one process; the FMU host in its own process over zenoh tcp
loopback, on the master's CPU (`bus.cpus: shared`, the default) and free (`rtf_split_free`);
then once more in one process with timers around each part of a step (exclusive times: FMUs,
body kinematics, muscle paths, applying the muscle forces, the joint friction solve, DART's
world.step, task trackers, the rerun log, the master's own loop).

The floor: one run in one process records the skeleton's generalized forces before each
`world.step` and the FMU host's inputs; then DART alone replays the forces from the same start (the
same skeleton, contacts and collision set, no muscles: one `setForces` and one `world.step` a step,
checked to end where the run ended), and a fresh FMU host's compiled batch alone replays the inputs.
`floor_us` is the sum of the two; `ratio_to_floor` the in-process step over it. `--mujoco`: the
body's MuJoCo twin (bench/mujoco_twin.py: the same skeleton, contacts and muscle paths as tendons)
replays the run's tensions from its start.

`--unoptimised` repeats all of it with DART's own joint friction LCP (`body.joint_friction:
dart`), the DC motors' RK4 at h_int = 1e-4 s and split processes free. `--reference` repeats it
with the numpy reference paths (`body.paths.COMPILED = False`: DART's per-bone readings, numpy
paths, per-bone external forces). Prints tables; `--json FILE` writes `rtf_in_process`,
`rtf_split`, `rtf_split_free`, `breakdown_us`, `floor_us`, `floor_dart_us`, `floor_fmus_us`,
`floor_replay_exact`, `step_us`, `ratio_to_floor`, `dart_no_self_collision_us` and
`dart_bottle_immobile_us` (the replay without the skeleton's self-collisions, with the bottle
immobile: what those contacts cost); with `--mujoco` `mujoco_step_us`,
`step_over_mujoco`, `mujoco_hand_apart_m` (and the same under `unoptimised` for
`--unoptimised`, under `reference` for `--reference`). Figures: docs/results/2026-12-13-platform-figures.md.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import body.paths  # noqa: E402
from bench.variants import scenario_variant  # noqa: E402
from cosim.master import run  # noqa: E402
from cosim.scenario import load_scenario  # noqa: E402

PARTS = [
    "fmus",
    "kinematics",
    "muscle paths",
    "apply forces",
    "joint friction",
    "DART world.step",
    "task trackers",
    "body host rest",
    "rrd logging",
    "master loop rest",
]
UNOPTIMISED = {  # DART's joint friction, RK4 motors, split processes free
    "body": {"joint_friction": "dart"},
    "muscles": {"parameters": {"motor": {"h_int": 1e-4}}},
    "bus": {"cpus": "free"},
}


class _Timers:
    """Exclusive times per part: a timed call inside another is taken out of the outer one's part."""

    def __init__(self):
        self.s = dict.fromkeys(PARTS, 0.0)
        self._stack: list[float] = []  # time spent in nested timed calls, per open call

    def wrap(self, fn, part):
        s, stack = self.s, self._stack

        def timed(*a, **k):
            stack.append(0.0)
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                dt = time.perf_counter() - t0
                s[part] += dt - stack.pop()
                if stack:
                    stack[-1] += dt

        return timed


class _World:
    """A dartpy World whose step() is timed (everything else passes through)."""

    def __init__(self, world, timers):
        self._w, self.step = world, timers.wrap(world.step, "DART world.step")

    def __getattr__(self, name):
        return getattr(self._w, name)


@contextmanager
def _instrumented(timers: _Timers):
    """Timers around each part of a step, for one run (class attributes patched, then restored)."""
    from body import dart_body, paths
    from cosim import body_host, fmu_host, rrdlog

    patches = [
        (fmu_host.FmuHost, "step", "fmus"),
        (dart_body.DartBody, "kinematics", "kinematics"),
        (paths.MusclePaths, "evaluate", "muscle paths"),
        (paths.MusclePaths, "wrench", "muscle paths"),
        (paths.MusclePaths, "draw_points", "muscle paths"),
        (dart_body.DartBody, "step", "apply forces"),
        (dart_body.DartBody, "_now", "kinematics"),
        (dart_body.DartBody, "_apply_and_advance", "apply forces"),
        (dart_body.DartBody, "_advance", "joint friction"),
        (dart_body.DartBody, "observe", "task trackers"),
        (body_host.BodyHost, "step", "body host rest"),
        (rrdlog.RrdLogger, "on_step", "rrd logging"),
    ]
    saved = [(cls, name, cls.__dict__[name]) for cls, name, _ in patches]
    for cls, name, part in patches:
        setattr(cls, name, timers.wrap(cls.__dict__[name], part))
    init = body_host.BodyHost.__init__

    def host_init(self, *a, **k):
        init(self, *a, **k)
        if hasattr(self.body, "world"):
            self.body.world = _World(self.body.world, timers)

    body_host.BodyHost.__init__ = host_init
    try:
        yield
    finally:
        body_host.BodyHost.__init__ = init
        for cls, name, fn in saved:
            setattr(cls, name, fn)


@contextmanager
def _recorded(rec: dict):
    """One run's FMU host inputs and the skeleton's generalized forces before each world.step, with
    the world's state before the first (class attributes patched, then restored)."""
    from cosim import body_host, fmu_host

    rec.update(inputs=[], forces=[], tensions=[])
    init, fmu_init, fmu_step = body_host.BodyHost.__init__, fmu_host.FmuHost.init, fmu_host.FmuHost.step

    def host_init(self, *a, **k):
        init(self, *a, **k)
        world, skel = self.body.world, self.body.skel
        rec["body"] = self.body

        def step():
            if not rec["forces"]:
                rec["start"] = _world_state(world)
            rec["forces"].append(skel.getForces().copy())
            world.step()

        self.body.world = _Stepping(world, step)

    def init_fmus(self, info):
        rec["info"] = info
        return fmu_init(self, info)

    def step_fmus(self, n, inputs, flags=0):
        rec["inputs"].append((n, np.array(inputs, dtype=float)))
        out = fmu_step(self, n, inputs, flags)
        rec["tensions"].append(out[: len(self.muscles)].copy())
        return out

    body_host.BodyHost.__init__, fmu_host.FmuHost.init = host_init, init_fmus
    fmu_host.FmuHost.step = step_fmus
    try:
        yield
    finally:
        body_host.BodyHost.__init__, fmu_host.FmuHost.init, fmu_host.FmuHost.step = init, fmu_init, fmu_step


class _Stepping(_World):
    """A dartpy World whose step() is another function (everything else passes through)."""

    def __init__(self, world, step):
        self._w, self.step = world, step


def _world_state(world) -> list:
    """Positions and velocities of every skeleton in the world, and its time."""
    skels = [world.getSkeleton(i) for i in range(world.getNumSkeletons())]
    return [(k, k.getPositions().copy(), k.getVelocities().copy()) for k in skels] + [world.getTime()]


def _set_world_state(world, state: list) -> None:
    for k, q, v in state[:-1]:
        k.setPositions(q)
        k.setVelocities(v)
    world.setTime(state[-1])


def floor(sc, mujoco: bool = False) -> dict:
    """DART's world.step and the FMUs' batch alone, each replaying one in-process run (µs a step);
    `mujoco`: also MuJoCo's step of the body's twin, replaying the run's tensions."""
    from cosim.fmu_host import FmuHost

    rec: dict = {}
    with _recorded(rec), tempfile.TemporaryDirectory() as d:
        run(sc, Path(d), processes=[], progress=False, rrd=False)
    body = rec["body"]
    world, skel = body.world._w, body.skel
    end = _world_state(world)
    dart_us = _replay(world, skel, rec)
    exact = all(
        np.array_equal(q, k.getPositions()) and np.array_equal(v, k.getVelocities()) for k, q, v in end[:-1]
    )
    # what DART's step costs without the skeleton's self-collisions, and with the bottle immobile
    # (neither the same physics: the cost of those contacts, not a floor)
    skel.setSelfCollisionCheck(False)
    no_self = _replay(world, skel, rec)
    skel.setSelfCollisionCheck(True)
    immobile = None
    if body.bottle is not None:
        body.bottle.setMobile(False)
        immobile = _replay(world, skel, rec)
        body.bottle.setMobile(True)
    host = FmuHost(sc, body.muscle_names)
    host.init(rec["info"])
    if host._batch is None:
        raise SystemExit(f"the FMU host is not compiled: {host.stepper}")
    vals, rows, M = host.values, host._rows, len(body.muscle_names)
    t0 = time.perf_counter()
    for n, x in rec["inputs"]:  # the host's own rows: voltage (excitation), length, speed
        vals[rows[0]], vals[rows[1]], vals[rows[2]] = x[:M], x[M : 2 * M], x[2 * M :]
        if host._excitation is not None:
            np.clip(x[:M] / sc.drive.supply_V, 0.0, 1.0, out=vals[host._excitation])
        host._batch.step(vals, host.t0 + n * host.h, host.h, host._values_addr)
    fmus_us = (time.perf_counter() - t0) / len(rec["inputs"]) * 1e6
    host.close()
    out = {
        "floor_dart_us": dart_us,
        "floor_fmus_us": fmus_us,
        "floor_us": dart_us + fmus_us,
        "floor_replay_exact": exact,
        "dart_no_self_collision_us": no_self,
        "dart_bottle_immobile_us": immobile,
    }
    if mujoco:
        out.update(mujoco_step(body, rec, sc.step))
    return out


def _replay(world, skel, rec: dict) -> float:
    """µs a DART step takes replaying the run's generalized forces from the run's start."""
    _set_world_state(world, rec["start"])
    t0 = time.perf_counter()
    for tau in rec["forces"]:
        skel.setForces(tau)
        world.step()
    return (time.perf_counter() - t0) / len(rec["forces"]) * 1e6


def mujoco_step(body, rec: dict, step: float) -> dict:
    """µs a MuJoCo step of the body's twin (bench.mujoco_twin) takes from the run's start with the
    run's tensions, and how far its hands end from the run's (m)."""
    from bench.mujoco_twin import MujocoTwin

    ends = {h: body.bone_com(h).copy() for h in body.tracker.hands}
    _set_world_state(body.world._w, rec["start"])
    twin = MujocoTwin(body, step)
    t0 = time.perf_counter()
    for T in rec["tensions"]:
        twin.step(T)
    us = (time.perf_counter() - t0) / len(rec["tensions"]) * 1e6
    apart = max(
        float(np.linalg.norm(twin.data.xipos[twin.model.body(body.bone_names[h]).id] - c))
        for h, c in ends.items()
    )
    return {"mujoco_step_us": us, "mujoco_hand_apart_m": apart}


def _breakdown(timers: _Timers, summary: dict) -> dict:
    s, n = timers.s, summary["steps"]
    inner = sum(v for k, v in s.items() if k != "master loop rest")
    s["master loop rest"] = summary["loop_wall_time_s"] - inner
    out = {k: s[k] / n * 1e6 for k in PARTS}
    out["total"] = summary["loop_wall_time_s"] / n * 1e6
    return out


def measure(sc, repeat: int = 1, mujoco: bool = False) -> dict:
    """Best of `repeat` runs: the highest real-time factors, per part the lowest time per step
    (a shared machine preempts runs now and then: one 100 ms pause is 100 µs a step over 1000)."""
    out: dict = {}
    with scenario_variant(sc.source, {"bus": {"cpus": "free"}}, "free") as path:
        free = load_scenario(path).model_copy(update={"duration": sc.duration})
        for _ in range(repeat):
            for label, s_, procs in (
                ("in_process", sc, []),
                ("split", sc, ["fmu"]),
                ("split_free", free, ["fmu"]),
            ):
                with tempfile.TemporaryDirectory() as d:
                    s = run(s_, Path(d), processes=procs, progress=False, rrd=False)
                if s["real_time_factor"] > out.get(f"rtf_{label}", 0.0):
                    out[f"rtf_{label}"] = s["real_time_factor"]
                    out[f"participants_{label}"] = s["participant_wall_time_s"]
                    out[f"metrics_{label}"] = s.get("metrics", {})
            timers = _Timers()
            with _instrumented(timers), tempfile.TemporaryDirectory() as d:
                s = run(sc, Path(d), processes=[], progress=False, rrd=True)
            b = _breakdown(timers, s)
            out["breakdown_us"] = {k: min(v, out.get("breakdown_us", b)[k]) for k, v in b.items()}
            f = floor(sc, mujoco)
            if f["floor_us"] < out.get("floor_us", float("inf")):
                out.update({k: v for k, v in f.items() if not k.startswith("mujoco")})
            if mujoco and f["mujoco_step_us"] < out.get("mujoco_step_us", float("inf")):
                out.update({k: v for k, v in f.items() if k.startswith("mujoco")})
    out["step_us"] = sc.step / out["rtf_in_process"] * 1e6
    out["ratio_to_floor"] = out["step_us"] / out["floor_us"]
    if mujoco:
        out["step_over_mujoco"] = out["step_us"] / out["mujoco_step_us"]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenario", default=str(ROOT / "scenarios" / "torso_reach_scripted.yaml"))
    ap.add_argument("--duration", type=float, default=3.0, help="simulated seconds per run")
    ap.add_argument(
        "--unoptimised",
        action="store_true",
        help="also run with DART's joint friction LCP, RK4 motors (h_int = 1e-4 s) and split processes free",
    )
    ap.add_argument("--reference", action="store_true", help="also run the numpy reference paths")
    ap.add_argument(
        "--mujoco",
        action="store_true",
        help="also step the body's MuJoCo twin (needs mujoco: the bench extra)",
    )
    ap.add_argument("--repeat", type=int, default=1, help="runs per mode; the best of them is reported")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    if args.mujoco:
        try:
            import mujoco  # noqa: F401
        except ImportError:
            ap.error("--mujoco needs the mujoco package: pip install -e '.[bench]'")
    path = Path(args.scenario)
    if not path.is_file():
        path = ROOT / "scenarios" / "torso_ready_hold.yaml"
    sc = load_scenario(path)
    steps = int(round(args.duration / sc.step))
    sc = sc.model_copy(update={"duration": steps * sc.step})
    out = {"scenario": sc.name, "step_s": sc.step, "sim_time_s": steps * sc.step, "repeat": args.repeat}
    res = {}
    res["default"] = measure(sc, args.repeat, args.mujoco)
    if args.unoptimised:
        with scenario_variant(sc.source, UNOPTIMISED, "unoptimised") as variant:
            res["unoptimised"] = measure(
                load_scenario(variant).model_copy(update={"duration": sc.duration}), args.repeat
            )
    if args.reference:
        body.paths.COMPILED = False
        try:
            res["reference"] = measure(sc, args.repeat)
        finally:
            body.paths.COMPILED = True
    out.update(res["default"])
    for label in ("unoptimised", "reference"):
        if label in res:
            out[label] = res[label]
    print(f"{sc.name}: {steps} steps of {sc.step * 1e3:g} ms ({sc.body.engine})")
    print(f"{'x real time (loop)':<22}" + "".join(f"{m:>14}" for m in res))
    for key in ("rtf_in_process", "rtf_split", "rtf_split_free"):
        print(f"{key:<22}" + "".join(f"{res[m][key]:>14.2f}" for m in res))
    print("µs per step (in process, rrd on; each part and the total: the best of the runs):")
    for part in PARTS + ["total"]:
        print(f"  {part:<20}" + "".join(f"{res[m]['breakdown_us'][part]:>14.1f}" for m in res))
    print("the floor (µs a step; the replays alone, the best of the runs):")
    keys = ["floor_dart_us", "floor_fmus_us", "floor_us", "step_us", "ratio_to_floor"]
    for key in keys + ["dart_no_self_collision_us", "dart_bottle_immobile_us"]:
        cells = [f"{'-':>14}" if res[m][key] is None else f"{res[m][key]:>14.2f}" for m in res]
        print(f"  {key:<26}" + "".join(cells))
    print(f"  {'replay exact':<26}" + "".join(f"{str(res[m]['floor_replay_exact']):>14}" for m in res))
    if args.mujoco:
        d = res["default"]
        print(
            f"MuJoCo's twin: {d['mujoco_step_us']:.1f} µs a step; ours over it {d['step_over_mujoco']:.2f}; "
            f"its hands end {d['mujoco_hand_apart_m']:.3f} m from ours"
        )
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()

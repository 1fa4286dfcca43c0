"""The co-simulation master: integer time base, fixed communication step, Gauss-Seidel coupling.

Per step n (t = n · step): the FMU host takes the drive voltages and the body's path lengths and
speeds at t_n, steps every chain to t_n+1 and returns the tensions; the body takes them and steps
to t_n+1. Each participant gets one batched message per step, in process or over zenoh.
Observers (the rerun log, the summary) see every step; nothing they wrote is lost if a run stops.
"""

from __future__ import annotations

import logging
import sys
import time
import uuid
from contextlib import ExitStack, contextmanager
from pathlib import Path

import numpy as np

from common.errors import RunError
from common.files import write_json
from common.processes import reap, spawn
from cosim.drive import voltage_table
from cosim.endpoints import reserved_endpoint
from cosim.participant import LOG_FLAG, Local, StepReply


def make_participants(
    scenario,
    stack: ExitStack,
    processes: list[str],
    external: list[str],
    endpoint: str,
    run_key: str,
    log=None,
):
    """Body and FMU host, each in this process or in its own (spawned here, or started by hand:
    `log` is told where it should join)."""
    from body import load_model

    muscles = [m.name for m in load_model(scenario.body.model).muscles]
    remote = set(processes) | set(external)
    out = {}
    session = None
    spawned: list[int] = []
    if remote:
        from cosim.affinity import share_one_cpu
        from cosim.bus import Remote, open_session, scenario_id

        identity = scenario_id(scenario)
        session = open_session(listen=endpoint)
        stack.callback(session.close)
    for name in ("body", "fmu"):
        if name not in remote:
            if name == "body":
                from cosim.body_host import BodyHost

                p = BodyHost(scenario)
            else:
                from cosim.fmu_host import FmuHost

                p = FmuHost(scenario, muscles)
            out[name] = Local(p)
            stack.callback(p.close)
            continue
        proc = None
        if name in processes:
            cmd = [
                sys.executable,
                "-m",
                "cosim",
                "host",
                name,
                str(scenario.source),
                "--connect",
                endpoint,
                "--key",
                run_key,
                "--timeout",
                str(scenario.bus.timeout_s),
            ]
            proc = spawn(cmd)
            stack.callback(reap, proc)
        r = Remote(session, run_key, name, scenario.bus.timeout_s, endpoint, process=proc, identity=identity)
        if proc is not None:
            spawned.append(proc.pid)
            if scenario.bus.cpus == "shared":  # now, before it opens its session: its threads inherit the CPU
                restore = share_one_cpu(spawned)
                if restore is not None:
                    stack.callback(restore)
        elif log is not None:
            log(
                f"waiting for {name} on {endpoint}, key {run_key}: cosim host {name} {scenario.source} "
                f"--connect {endpoint} --key {run_key}"
            )
        r.wait(proc)
        stack.callback(r.close)
        out[name] = r
    return out["body"], out["fmu"], muscles


def run(
    scenario,
    out_dir: Path,
    *,
    processes: list[str] | None = None,
    external: list[str] = (),
    progress: bool = True,
    rrd: bool | None = None,
    run_key: str | None = None,
    log=None,
) -> dict:
    """Run a scripted scenario; write out_dir/summary.json (and run.rrd). Returns the summary.
    `log(message)` hears where an external participant should join."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    processes = list(scenario.bus.processes if processes is None else processes)
    run_key = run_key or f"{scenario.name}-{uuid.uuid4().hex[:8]}"
    summary = _new_summary(scenario, processes, external)
    t_start = time.perf_counter()
    parts, tracks, logger = (), None, None
    with ExitStack() as stack:
        stack.enter_context(fmu_log(out_dir / "fmu.log"))
        try:
            endpoint = stack.enter_context(reserved_endpoint(scenario.bus.endpoint))
            body, fmu, muscles = make_participants(
                scenario, stack, processes, list(external), endpoint, run_key, log
            )
            parts = (body, fmu)
            info, slots = _init(scenario, body, fmu, len(muscles), summary, log)
            if scenario.logging.rrd if rrd is None else rrd:
                from cosim.rrdlog import RrdLogger

                logger = RrdLogger(out_dir / "run.rrd", scenario, info, slots)
                stack.callback(logger.close)
            write_json(out_dir / "summary.json", summary)  # a valid summary from the first step on
            tracks = _Tracks(muscles, np.array(info["q0"]))
            bar = _bar(scenario.n_steps, scenario.name, progress)
            stack.callback(bar.close)
            t_loop = time.perf_counter()
            ended = _steps(scenario, body, fmu, info, len(slots), tracks, logger, summary, bar)
            _finish(body, fmu, out_dir, summary, ended)
            summary["loop_wall_time_s"] = time.perf_counter() - t_loop
        except KeyboardInterrupt as e:
            summary["status"] = "terminated" if type(e).__name__ == "Terminated" else "interrupted"
            raise
        except RunError as e:
            summary["status"], summary["error"] = "failed", str(e)
            raise
        except Exception as e:
            from fmus import FMUError

            if isinstance(e, FMUError):
                summary["status"], summary["error"] = "failed", str(e)
                raise RunError(str(e)) from None
            raise
        finally:
            _close_summary(summary, scenario.step, t_start, tracks, parts, logger is not None)
            write_json(out_dir / "summary.json", summary)
    return summary


def _new_summary(scenario, processes: list[str], external) -> dict:
    """The summary before the first step: what runs where, nothing done yet."""
    return {
        "scenario": scenario.name,
        "seed": scenario.seed,
        "status": "running",
        "steps": 0,
        "step_s": scenario.step,
        "sim_time_s": 0.0,
        "wall_time_s": 0.0,
        "real_time_factor": 0.0,
        "processes": {
            "fmu": "fmu" in processes or "fmu" in external,
            "body": "body" in processes or "body" in external,
        },
    }


def _init(scenario, body, fmu, M: int, summary: dict, log) -> tuple[dict, list]:
    """Initialise the body, then the FMU host at the body's path lengths; the body's info and the slots."""
    info = body.init({})
    summary["body"] = {
        "engine": info["engine"],
        "dofs": info["dofs"],
        "muscles": M,
        "model": Path(scenario.body.model).name,
    }
    fmu_info = fmu.init({"L0": info["L0"], "v0": info["v0"]})
    summary["fmu_instances"] = fmu_info["instances"]
    summary["fmu_stepper"] = fmu_info.get("stepper", "compiled")  # or "python: why not"
    if summary["fmu_stepper"] != "compiled" and log is not None:
        log(f"fmu host steps in {summary['fmu_stepper']}")
    return info, fmu_info["slots"]


class _Tracks:
    """What the summary keeps of the steps: joint extremes and last values, peak cable tensions."""

    def __init__(self, muscles: list[str], q0: np.ndarray):
        self.muscles = muscles
        self.q_min = self.q_max = q0
        self.q = None
        self.T_max = np.zeros(len(muscles))

    def update(self, q: np.ndarray, T: np.ndarray) -> None:
        self.q = q
        self.q_min, self.q_max, self.T_max = (
            np.minimum(self.q_min, q),
            np.maximum(self.q_max, q),
            np.maximum(self.T_max, T),
        )

    def into(self, summary: dict) -> None:
        summary["joints"] = {
            "q_min": self.q_min.tolist(),
            "q_max": self.q_max.tolist(),
            "q_final": self.q.tolist(),
        }
        summary["muscle_peak_tension_N"] = dict(zip(self.muscles, self.T_max.tolist()))


def _steps(scenario, body, fmu, info: dict, n_slots: int, tracks: _Tracks, logger, summary: dict, bar):
    """The step loop, Gauss-Seidel: the FMU chains at the body's lengths, then the body at their
    tensions. Returns the FMUTerminated that ended the run early, or None."""
    from fmus import FMUTerminated

    M, N, h = len(tracks.muscles), scenario.n_steps, scenario.step
    layout = StepReply.of(info, M)
    volts = voltage_table(scenario, tracks.muscles)
    L, v = np.array(info["L0"]), np.array(info["v0"])
    dec = scenario.logging.decimation
    for n in range(N):
        try:
            fmu_out = fmu.step(n, np.concatenate([volts[n], L, v]))
        except FMUTerminated as e:  # an FMU ended the simulation: the run ends here, cleanly
            return e
        T = fmu_out[:M]
        draw = logger is not None and (n + 1) % dec == 0
        reply = body.step(n, T, LOG_FLAG if draw else 0)
        L, v, q = layout.state(reply)
        tracks.update(q, T)
        summary["steps"] = n + 1
        if logger is not None:
            drawing = layout.drawing(reply) if draw else None
            logger.on_step(scenario.start_time + (n + 1) * h, fmu_out[M:].reshape(n_slots, M), drawing, T)
        if n % 50 == 0:
            bar.update(min(50, N - n))
    return None


def _finish(body, fmu, out_dir: Path, summary: dict, ended) -> None:
    """The participants' end-of-run figures and forwarded FMU log; how the run ended."""
    summary["metrics"] = body.finish()
    forwarded = fmu.finish().get("log", [])  # an FMU host in its own process sends its FMUs' log
    if forwarded:
        with open(out_dir / "fmu.log", "a", encoding="utf-8") as f:
            f.writelines(line + "\n" for line in forwarded)
    summary["status"] = "completed" if ended is None else "ended_by_fmu"
    if ended is not None:
        summary["ended_by"] = {
            "fmu": ended.instance,
            "model": ended.model,
            "time_s": ended.time,
            "message": str(ended),
        }


def _close_summary(summary: dict, h: float, t_start: float, tracks, parts, rrd: bool) -> None:
    """Times, rates and what was tracked, however the run ended."""
    summary["sim_time_s"] = summary["steps"] * h
    summary["wall_time_s"] = time.perf_counter() - t_start
    loop = summary.get("loop_wall_time_s", summary["wall_time_s"])
    summary["real_time_factor"] = summary["sim_time_s"] / loop if loop > 0 else 0.0
    if tracks is not None and summary["steps"]:
        tracks.into(summary)
    summary["participant_wall_time_s"] = {
        p.name: getattr(p, "wall_s", 0.0) for p in parts if hasattr(p, "name")
    }
    summary["late_replies"] = {p.name: p.late for p in parts if hasattr(p, "late")}  # dropped, over zenoh
    if rrd:
        summary["rrd"] = "run.rrd"


@contextmanager
def fmu_log(path: Path):
    """The FMUs' own log messages of this process (fmus.slave.LOG) into the run's `fmu.log`, one line
    each: the instance's time, instance, category and status; the file appears only if one logs."""
    from fmus.slave import LOG, LOG_FORMAT

    h = logging.FileHandler(path, delay=True, encoding="utf-8")
    h.setFormatter(logging.Formatter(LOG_FORMAT))
    LOG.addHandler(h)
    LOG.setLevel(logging.DEBUG)
    try:
        yield
    finally:
        LOG.removeHandler(h)
        h.close()


def _bar(total: int, name: str, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, desc=name, unit="step", disable=not enabled, leave=False, mininterval=0.5)

"""Learning runs end to end: learner process, worker processes over zenoh, outputs, resume, faults."""

import json
import signal
import subprocess
import sys
import time
import uuid

import numpy as np
import pytest

from cosim.learning.launch import run_learning
from cosim.learning.scenario import load_scenario
from tests.cosim.conftest import ROOT, SCENARIOS, short_learning

PHYSICS = ("dartpy", "pymunk", "fmus", "fmpy")


def test_learner_process_never_imports_the_physics():
    code = (
        "import sys, cosim.learning.learner_process, cosim.learning.pool, cosim.cli\n"
        "from cosim.learning.scenario import load_scenario\n"
        f"load_scenario({str(SCENARIOS / 'reach_learning_2d.yaml')!r}, physics=False)\n"
        f"print(sorted(m for m in sys.modules if m.split('.')[0] in {PHYSICS!r}))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_trial_is_deterministic_and_failures_are_reported(tmp_path):
    from cosim.learning.trial import TrialRunner
    from learner.loop import Learner

    sc = load_scenario(short_learning(tmp_path))
    runner = TrialRunner(sc)
    names = runner.muscles
    lrn = Learner(sc.learning.config, len(names), 0, motor_names=names)
    action, _ = lrn.propose([0.4, 0.0, 1.0])
    from cosim.learning.setup import target_zone

    target = target_zone(sc)[0]
    a, b = runner.run(target, action), runner.run(target, action)
    assert not a["failed"] and a["distances"] == b["distances"] and a["hand_positions"] == b["hand_positions"]
    bad = TrialRunner(
        load_scenario(short_learning(tmp_path, muscles__parameters={"motor": {"h_int": 0.003}}))
    )
    r = bad.run(target, action)
    assert r["failed"] and ".motor" in r["reason"] and "fmi2DoStep" in r["reason"]
    assert runner.run(target, action)["distances"] == a["distances"]


def test_2d_learning_run_learns_and_writes_its_outputs(scenario_file, tmp_path):
    """Blended proposals do better than the seed actions they are blended from, and every output
    is there: the six stages, the store, figure 8, a learning.rrd that verifies, the trials."""
    sc = load_scenario(scenario_file("reach_learning_2d", learning__presentations=30))
    s = run_learning(sc, tmp_path, workers=1, progress=False)
    assert s["presentations"] == 30 and s["status"] == "completed" and s["seed_presentations"] == 30
    assert len(s["outcomes_by_stage"]) == 6
    for st in s["outcomes_by_stage"]:
        shares = [st[k] for k in ("none", "low_zonal", "high_zonal", "strike", "touch")]
        assert abs(sum(shares) - 1) < 1e-12
    assert (tmp_path / s["store"]).is_file() and (tmp_path / "figure8.png").stat().st_size > 1000
    verify = subprocess.run(
        [sys.executable, "-m", "rerun", "rrd", "verify", str(tmp_path / "learning.rrd")],
        capture_output=True,
        text=True,
    )
    assert verify.returncode == 0, verify.stderr
    rows = [json.loads(x) for x in (tmp_path / "trials.jsonl").read_text().splitlines()]
    assert {r["kind"] for r in rows} == {"proposal", "reappraisal"}
    first = {
        ph: [r["reward"] for r in rows if r["kind"] == "proposal" and r["phase"] == ph]
        for ph in ("seeding", "learning")
    }
    assert len(first["seeding"]) == 30 and len(first["learning"]) == 30
    assert np.mean(first["learning"]) > 1.5 * np.mean(first["seeding"])


def _learner(path, out, endpoint, key, resume=False, workers=1):
    cmd = [
        sys.executable,
        "-m",
        "cosim",
        "learner",
        str(path),
        "--out",
        str(out),
        "--listen",
        endpoint,
        "--key",
        key,
        "--workers",
        str(workers),
        "--no-progress",
    ] + (["--resume"] if resume else [])
    return subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def _worker(path, endpoint, key, wid):
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "cosim",
            "worker",
            str(path),
            "--connect",
            endpoint,
            "--key",
            key,
            "--id",
            str(wid),
        ],
        stdin=subprocess.DEVNULL,
    )


def _stop(*procs):
    """Kill what is still running of the processes a test started (None: not started)."""
    for p in procs:
        if p is not None:
            if p.poll() is None:
                p.kill()
            p.wait()


def _wait_checkpoint(out, done, timeout=120, worker=None):
    """Until `done` presentations are checkpointed (and, with `worker`, one of its trials is recorded)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if json.loads((out / "checkpoint.json").read_text())["presentations_done"] >= done and (
                worker is None or f'"worker": "{worker}"' in (out / "trials.jsonl").read_text()
            ):
                return
        except (FileNotFoundError, json.JSONDecodeError, KeyError):
            pass
        time.sleep(0.05)
    raise AssertionError(
        f"no checkpoint of {done} presentations{f' with a trial by {worker}' if worker else ''} "
        f"within {timeout} s"
    )


@pytest.mark.parametrize("window", [1, 3])
def test_sigkilled_learner_resumes_to_the_same_store(tmp_path, window, endpoint):
    """Killed mid-run and resumed, the run reaches the store of an uninterrupted one; with
    learning.batch 3 the checkpoint holds presentations under way, which resume restarts. How
    many are under way when the kill lands depends on how far the run got by then (two until
    the last ones are planned): that is computed, not assumed."""
    # long enough (a few checkpoints of CHECKPOINT_EVERY_S) that the kill lands before the end
    path = short_learning(tmp_path, 48, learning__batch=window)
    full = tmp_path / "full"
    s = run_learning(load_scenario(path), full, workers=1, progress=False)
    goal = s["seed_presentations"] + s["presentations"]
    out = tmp_path / "killed"
    ep, key = endpoint, f"resume-test-{uuid.uuid4().hex[:8]}"
    w, lp = _worker(path, ep, key, 0), None
    try:
        lp = _learner(path, out, ep, key)
        _wait_checkpoint(
            out, s["seed_presentations"] + 4
        )  # in the middle: the seed presentations, then learning
        lp.send_signal(signal.SIGKILL)
        lp.wait()
        killed_at = json.loads((out / "checkpoint.json").read_text())
        verify = subprocess.run(
            [sys.executable, "-m", "rerun", "rrd", "verify", str(out / "learning.rrd")],
            capture_output=True,
            text=True,
        )
        assert verify.returncode == 0, verify.stderr  # the log a SIGKILL leaves is whole (if a bit old)
        lp = _learner(path, out, ep, key, resume=True)
        assert lp.wait(timeout=300) == 0, lp.stderr.read()
    finally:
        _stop(w, lp)
    a = json.loads((full / "store.json").read_text())
    b = json.loads((out / "store.json").read_text())
    assert a == b
    under_way = min(window - 1, goal - killed_at["presentations_done"])
    assert len(killed_at["in_flight"]) == under_way and (
        window == 1 or under_way > 0
    )  # resumed with some under way
    assert (full / "trials.jsonl").read_text().count("\n") == (out / "trials.jsonl").read_text().count("\n")


def test_a_killed_worker_has_its_trial_reissued(tmp_path, endpoint):
    """Two workers, both waited for (so both are in use: four presentations under way); once
    worker 0 has served trials it is SIGKILLed. Its trial in flight (or the next one it is
    given) goes to worker 1, worker 0 is lost once and never asked again, and the run completes
    with every trial answered. 24 presentations after the 12 seed ones (the 36 this test always
    played): with fewer, on an idle machine, the run can end before worker 0 is found lost."""
    path = short_learning(tmp_path, 24)
    key = f"kill-worker-{uuid.uuid4().hex[:8]}"
    workers = [_worker(path, endpoint, key, i) for i in range(2)]
    lp = None
    try:
        lp = _learner(path, tmp_path, endpoint, key, workers=2)
        # killed at its first recorded trial, with most of the run still to play: the checkpoint is
        # rate-limited, so waiting for several presentations could find the run nearly done
        _wait_checkpoint(tmp_path, 0, worker="worker/0")
        workers[0].send_signal(signal.SIGKILL)
        assert lp.wait(timeout=300) == 0, lp.stderr.read()
    finally:
        _stop(*workers, lp)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["status"] == "completed" and s["presentations"] == 24
    assert s["workers_lost"] == [f"cosim/{key}/worker/0"] and s["trials_reissued"] >= 1, s
    rows = [json.loads(x) for x in (tmp_path / "trials.jsonl").read_text().splitlines()]
    assert s["trials"] == len(rows) and s["failed_trials"] == 0
    assert {r["worker"] for r in rows} == {"worker/0", "worker/1"} and rows[-1]["worker"] == "worker/1"

"""The master end to end: physics of the single-muscle scenario, outputs, split vs in-process, faults."""

import json
import subprocess
import sys
import time

import numpy as np
import pytest

from cosim.errors import RunError
from cosim.master import free_endpoint, run
from cosim.scenario import load_scenario
from tests.cosim.conftest import cosim


def test_forearm_rises_holds_and_lowers(scenario_file, tmp_path):
    """Winding lifts the forearm well above its rest on the joint limit; unwinding lowers it again."""
    sc = load_scenario(scenario_file(logging__rrd=False))
    s = run(sc, tmp_path, progress=False)
    q0 = -1.3
    assert s["status"] == "completed" and s["steps"] == sc.n_steps
    assert s["joints"]["q_max"][0] > q0 + 1.0  # rose by more than a radian
    assert s["joints"]["q_final"][0] < s["joints"]["q_max"][0] - 0.5  # and came back down
    # Holding ~40 N at a 3-4 cm moment arm: tensions of tens of newtons, never negative.
    assert 20.0 < s["muscle_peak_tension_N"]["flexor"] < 200.0


def test_summary_and_rrd(scenario_file, tmp_path):
    sc = load_scenario(scenario_file(duration=0.6))
    code, out, err = cosim("run", sc.source, "--out", tmp_path, "--no-progress")
    assert code == 0, err
    s = json.loads((tmp_path / "summary.json").read_text())
    for k in ("steps", "step_s", "sim_time_s", "wall_time_s", "real_time_factor", "participant_wall_time_s"):
        assert k in s
    assert s["body"] == {"engine": "dart", "dofs": 1, "muscles": 1, "model": "forearm.yaml"}
    assert s["steps"] == 200 and s["step_s"] == 0.003 and abs(s["sim_time_s"] - 0.6) < 1e-12
    rerun = subprocess.run([sys.executable, "-m", "rerun", "rrd", "verify", str(tmp_path / "run.rrd")],
                           capture_output=True, text=True)
    assert rerun.returncode == 0, rerun.stderr


def test_pymunk_twin_agrees_with_dart(scenario_file, tmp_path):
    """The same model in 2D: same rise within a few percent (different joint solvers)."""
    a = run(load_scenario(scenario_file(logging__rrd=False, duration=1.5)), tmp_path / "a", progress=False)
    b = run(load_scenario(scenario_file("single_muscle_2d", logging__rrd=False, duration=1.5)), tmp_path / "b",
            progress=False)
    assert b["body"]["engine"] == "pymunk"
    assert abs(a["joints"]["q_max"][0] - b["joints"]["q_max"][0]) < 0.05


def test_split_processes_give_the_same_results(scenario_file, tmp_path):
    """FMU host and body host in their own processes over zenoh tcp: identical to 1e-9."""
    sc = load_scenario(scenario_file(duration=1.5, logging__rrd=False))
    local = run(sc, tmp_path / "local", progress=False)
    split = run(sc, tmp_path / "split", processes=["fmu", "body"], progress=False)
    assert split["processes"] == {"fmu": True, "body": True}
    for k in ("q_min", "q_max", "q_final"):
        np.testing.assert_allclose(split["joints"][k], local["joints"][k], rtol=0, atol=1e-9)
    assert abs(split["muscle_peak_tension_N"]["flexor"] - local["muscle_peak_tension_N"]["flexor"]) < 1e-9


def test_missing_peer_is_a_clear_error(scenario_file, tmp_path):
    sc = load_scenario(scenario_file(bus__timeout_s=1.0, logging__rrd=False))
    t0 = time.monotonic()
    with pytest.raises(RunError, match="participant 'fmu' did not join the bus"):
        run(sc, tmp_path, external=["fmu"], progress=False)
    assert time.monotonic() - t0 < 5.0


def test_peer_vanishing_mid_run_is_a_clear_error(scenario_file, tmp_path):
    endpoint = free_endpoint("tcp/127.0.0.1:0")
    path = scenario_file(duration=60.0, bus__timeout_s=2.0, bus__endpoint=endpoint)
    master = subprocess.Popen([sys.executable, "-m", "cosim", "run", str(path), "--out", str(tmp_path),
                               "--external", "fmu", "--key", "vanish", "--no-progress"],
                              stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    host = subprocess.Popen([sys.executable, "-m", "cosim", "host", "fmu", str(path), "--connect", endpoint,
                             "--key", "vanish"])
    deadline = time.monotonic() + 30
    while not (tmp_path / "summary.json").exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    time.sleep(2.0)
    host.kill()
    host.wait()
    err = master.communicate(timeout=30)[1]
    assert master.returncode == 1
    assert "participant 'fmu' did not answer step" in err and "Traceback" not in err
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["status"] == "failed" and s["steps"] > 0
    verify = subprocess.run([sys.executable, "-m", "rerun", "rrd", "verify", str(tmp_path / "run.rrd")],
                            capture_output=True, text=True)
    assert verify.returncode == 0, verify.stderr  # what was logged before the fault is still readable


def test_fmu_error_mid_run_names_instance_and_time(scenario_file, tmp_path):
    """An unstable internal step blows the motor's state up: doStep fails and the run stops with it."""
    path = scenario_file(muscles__parameters={"motor": {"h_int": 0.003}}, logging__rrd=False)
    code, out, err = cosim("run", path, "--out", tmp_path, "--no-progress")
    assert code == 1, err
    line = err.strip().splitlines()
    assert len(line) == 1 and "flexor.motor" in line[0] and "t=" in line[0], err
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["status"] == "failed" and "flexor.motor" in s["error"]


def test_fmus_build_prints_every_fmu(tmp_path):
    code, out, err = cosim("fmus", "build", "--out", tmp_path)
    assert code == 0, err
    paths = out.split()
    assert len(paths) == 6 and all(p.endswith(".fmu") for p in paths)
    assert {p.split("/")[-1] for p in paths} >= {"DCMotor.fmu", "Gearbox.fmu", "ElasticCable.fmu"}


def test_invalid_parameter_fails_initialisation(scenario_file, tmp_path):
    path = scenario_file(muscles__parameters={"motor": {"R": -1.0}}, logging__rrd=False)
    code, out, err = cosim("run", path, "--out", tmp_path, "--no-progress")
    assert code == 1 and "flexor.motor" in err and "R" in err and len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize("sig,code,status", [(2, 130, "interrupted"), (15, 143, "terminated")])
def test_signals_stop_cleanly(sig, code, status, scenario_file, tmp_path):
    path = scenario_file(duration=120.0)
    p = subprocess.Popen([sys.executable, "-m", "cosim", "run", str(path), "--out", str(tmp_path), "--no-progress"],
                         stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while not (tmp_path / "summary.json").exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)
    p.send_signal(sig)
    err = p.communicate(timeout=30)[1]
    assert p.returncode == code and "Traceback" not in err, err
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["status"] == status and s["steps"] > 0
    verify = subprocess.run([sys.executable, "-m", "rerun", "rrd", "verify", str(tmp_path / "run.rrd")],
                            capture_output=True, text=True)
    assert verify.returncode == 0, verify.stderr


def test_pretension_stretches_the_cable_at_start(scenario_file, tmp_path):
    """rest_length: auto with pretension_N = T0: the cable starts stretched by T0/k, pulling T0."""
    path = scenario_file(duration=0.003, drive__waveforms={}, muscles__pretension_N=10.0, logging__rrd=False)
    s = run(load_scenario(path), tmp_path, progress=False)
    assert abs(s["muscle_peak_tension_N"]["flexor"] - 10.0) < 0.2


def test_nan_in_the_physics_stops_the_step_with_a_clear_error(scenario_file):
    from cosim.body_host import BodyHost

    host = BodyHost(load_scenario(scenario_file()))
    host.init({})
    with pytest.raises(RunError, match=r"body \(dart\): non-finite tension for flexor at t=0.000 s"):
        host.step(0, np.array([np.nan]))
    host.body.skel.setVelocities(np.array([np.inf]))  # a state gone bad inside the engine
    with pytest.raises(RunError, match=r"body \(dart\): non-finite state at t=0.006 s"):
        host.step(1, np.array([10.0]))

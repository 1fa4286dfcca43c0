"""The shipped upper-limb model driven by its six HillMuscle FMUs (scenario upper_limb_hill) against
OpenSim's own forward simulation of the same file: constant excitations for 1 s from a raised pose.
The platform co-simulates (tensions held over each communication step, DART's semi-implicit Euler
at that step); both errors are first order in the step, and the joint angles converge to OpenSim's."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("opensim")

from body import load_body  # noqa: E402
from cosim.fmu_host import FmuHost  # noqa: E402
from cosim.scenario import load_scenario, scenario_path  # noqa: E402
from tests.body.osim_oracle import forward  # noqa: E402

POSE = {
    "elv_angle": math.pi / 2,
    "shoulder_elv": math.radians(40),
    "shoulder_rot": 0.0,
    "elbow_flex": math.pi / 2,
}
EXCITATION = {
    "biceps_long": 0.2,
    "brachialis": 0.2,
    "anterior_deltoid": 0.2,
    "triceps_long": 0.02,
    "posterior_deltoid": 0.02,
    "pectoralis_clavicular": 0.02,
}
ACTIVATION = 0.05
DURATION = 1.0


def platform(step: float, substeps: int = 1) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The master's loop in one process: the FMUs step from t_n with the body's lengths and speeds
    at t_n, then the body steps with their tensions (in `substeps` DART steps)."""
    sc = load_scenario(scenario_path("upper_limb_hill"))
    sc = sc.model_copy(
        update={
            "step": step,
            "muscles": sc.muscles.model_copy(update={"parameters": {"muscle": {"a_start": ACTIVATION}}}),
        }
    )
    body = load_body(sc.body.model, substeps=substeps)
    model = body.model
    body.set_positions(model.positions(POSE))
    host = FmuHost(sc, body.muscle_names)
    L, v = body.muscle_state()
    host.init({"L0": L.tolist(), "v0": v.tolist()})
    drive = np.array([EXCITATION.get(m, 0.0) for m in body.muscle_names]) * sc.drive.supply_V
    n_steps = int(round(DURATION / step))
    q = np.empty((n_steps + 1, len(body.positions())))
    q[0] = body.positions()
    for n in range(n_steps):
        T = host.tensions(n, drive, L, v)
        body.step(T, step)
        L, v = body.muscle_state()
        q[n + 1] = body.positions()
    coords = {c.name: q[:, model.dof_index(c)] / c.scale for c in model.coordinates}
    return np.arange(n_steps + 1) * step, coords


@pytest.fixture(scope="module")
def opensim():
    model = load_scenario(scenario_path("upper_limb_hill")).body.model  # the shipped .osim
    return forward(model, POSE, EXCITATION, ACTIVATION, DURATION)


def _worst(opensim, step: float, substeps: int = 1) -> dict[str, float]:
    times, want = opensim
    t, got = platform(step, substeps)
    return {c: math.degrees(np.max(np.abs(got[c] - np.interp(t, times, want[c])))) for c in want}


def test_joint_angles_agree_with_opensim_and_converge(opensim):
    """Within 2 degrees over 1 s at a 1 ms step (0.9 at most) while the arm's plane of elevation
    swings 120 degrees, it rises to 83 and the elbow flexes into its limit (a CoordinateLimitForce);
    at 3 ms (2.7 degrees) the error is about three times as large: first order, as DART's
    integrator and the held tensions both are."""
    fine, coarse = _worst(opensim, 0.001), _worst(opensim, 0.003)
    _, want = opensim
    assert math.degrees(np.ptp(want["elv_angle"])) > 100 and math.degrees(want["elbow_flex"].max()) > 150
    assert all(e < 2.0 for e in fine.values()), fine
    ratio = max(coarse.values()) / max(fine.values())
    assert 2.0 < ratio < 4.5, (coarse, fine)


def test_dart_substeps_halve_the_error_at_the_communication_step(opensim):
    """body.substeps 3 at the 3 ms step, as the scenario ships: within 2 degrees of OpenSim (1.5 at
    most) where one DART step gives 2.7, the rest being the tensions held over each step."""
    sc = load_scenario(scenario_path("upper_limb_hill"))
    assert (sc.step, sc.body.substeps) == (0.003, 3)
    plain, sub = _worst(opensim, 0.003), _worst(opensim, sc.step, substeps=sc.body.substeps)
    assert all(e < 2.0 for e in sub.values()), sub
    assert max(sub.values()) < 0.7 * max(plain.values()), (sub, plain)


def test_the_robot_chain_drives_an_imported_model(tmp_path, scenario_file):
    """The motor, gearbox and cable chain on the imported upper limb, a cable pretensioned from the
    model's rest lengths (its conditional point placed at the ready pose): the run completes and
    the pretensioned biceps starts at its pretension."""
    from cosim.master import run

    path = scenario_file(
        "upper_limb_hill",
        muscles={
            "parameters": {"gearbox": {"N": 53, "eta": 0.6}, "cable": {"k": 5000, "c": 20}},
            "rest_length": "auto",
        },
        body__pretension_N={"biceps_long": 5.0},
        drive={"supply_V": 12, "waveforms": {"biceps_long": {"t": [0.0, 0.3], "V": [0.0, 6.0]}}},
        duration=0.3,
        logging={"rrd": False},
    )
    s = run(load_scenario(path), tmp_path, progress=False)
    assert s["status"] == "completed" and s["muscle_peak_tension_N"]["biceps_long"] >= 5.0

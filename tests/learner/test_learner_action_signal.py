import numpy as np
import pytest
from pydantic import ValidationError

from learner import Action, LearnerConfig, Stage, driving_signal, low_pass, voltages
from learner.signal import held_commands, tick_commands

CFG = LearnerConfig()


def stage(n=3, T=1.0, g=1.0, v=(0.2, 0.8, 0.8, -0.4), t=(0.1, 0.3, 0.6, 0.9), w=None):
    w = np.linspace(-0.5, 0.9, n) if w is None else w
    return Stage.make(w, T, g, v, t, CFG)


def test_config_forbids_extra_and_checks_ranges():
    with pytest.raises(ValidationError):
        LearnerConfig(bogus=1)
    with pytest.raises(ValidationError):
        LearnerConfig(mutation_k=-0.1)
    with pytest.raises(ValidationError):
        LearnerConfig(gain_min=3.0, gain_max=2.0)
    assert CFG.n_stages == 2 and CFG.store_max == 100 and CFG.v_fast == 0.5


def test_stage_clips_and_sorts_pairs():
    s = Stage.make([2.0, -3.0, 0.5], 99.0, 0.0001, [0.1, 5.0, -0.2, 0.3], [0.9, 0.2, 1.5, -0.1], CFG)
    eps = CFG.open_interval_eps
    assert s.weights.tolist() == [1 - eps, -1 + eps, 0.5]
    assert s.duration == CFG.duration_max_s and s.gain == CFG.gain_min
    # pairs (t, v) move together when sorted by t
    assert s.times.tolist() == [eps, 0.2, 0.9, 1 - eps]
    assert s.levels.tolist() == [0.3, 1 - eps, 0.1, -0.2]


def test_vector_and_dict_round_trip_exact():
    a = Action((stage(), stage(T=0.7, g=1.3)))
    v = a.to_vector()
    assert v.shape == (2 * (3 + 2 + 8),)
    b = Action.from_vector(v, 3, 2, 4, CFG)
    assert b == a and np.array_equal(b.to_vector(), v)
    import json

    c = Action.from_dict(json.loads(json.dumps(a.to_dict())))
    assert c == a


def test_waveform_through_waypoints_and_linear_between():
    s = stage(T=2.0)
    tk = s.times * s.duration
    np.testing.assert_allclose(driving_signal(s, tk), s.levels)
    assert driving_signal(s, np.array([0.0]))[0] == 0.0
    assert driving_signal(s, np.array([2.0]))[0] == pytest.approx(0.0)
    mid = 0.5 * (tk[1] + tk[2])
    assert driving_signal(s, np.array([mid]))[0] == pytest.approx(0.5 * (s.levels[1] + s.levels[2]))
    # between (0,0) and the first waypoint: linear ramp
    assert driving_signal(s, np.array([tk[0] / 2]))[0] == pytest.approx(s.levels[0] / 2)
    assert driving_signal(s, np.array([-0.1, 2.5])).tolist() == [0.0, 0.0]


def test_commands_zero_order_hold_and_stage_sequence():
    s1, s2 = stage(T=1.0, g=0.5), stage(T=0.5, g=1.5)
    a = Action((s1, s2))
    cmd = tick_commands(a, 31, CFG)
    t = np.arange(31) * 0.1
    # tick 3 (t=0.3) is in stage 1, tick 12 (t=1.2) is stage 2 at local time 0.2
    np.testing.assert_allclose(cmd[3], 0.5 * s1.weights * driving_signal(s1, np.array([0.3]))[0])
    np.testing.assert_allclose(cmd[12], 1.5 * s2.weights * driving_signal(s2, np.array([0.2]))[0], atol=1e-12)
    assert np.all(cmd[t >= 1.5 - 1e-9] == 0.0)  # after the last stage
    held = held_commands(a, 0.003, 1000, CFG)
    # physics step 100 is t = 0.3 exactly: it must use tick 3, not tick 2 (float rounding)
    np.testing.assert_array_equal(held[100], cmd[3])
    np.testing.assert_array_equal(held[99], cmd[2])


def test_filter_step_response_is_exact():
    alpha = CFG.filter_alpha(0.003)
    tau = 1 / (2 * np.pi * CFG.filter_cutoff_hz)
    assert alpha == pytest.approx(0.003 / (tau + 0.003))
    x = np.ones((50, 2))
    y = low_pass(x, alpha)
    j = np.arange(1, 51)
    np.testing.assert_allclose(y[:, 0], 1 - (1 - alpha) ** j, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(y[:, 0], y[:, 1])


def test_voltages_shape_range_and_filtered_command():
    a = Action((stage(g=2.0, w=[0.99, -0.99, 0.5]), stage(T=0.5)))
    v = voltages(a, 0.003, 1000, CFG)
    assert v.shape == (1000, 3)
    assert v.max() <= 1.0 and v.min() >= -1.0
    assert v.max() == 1.0  # gain 2 saturates the clip
    raw = low_pass(held_commands(a, 0.003, 1000, CFG), CFG.filter_alpha(0.003))
    np.testing.assert_array_equal(v, np.clip(raw, -1, 1))
    assert voltages(a, 0.003, 0, CFG).shape == (0, 3)

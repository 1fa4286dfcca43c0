"""Gearbox and ElasticCable (feed-through, stateless) against their equations."""

from __future__ import annotations

import math

import numpy as np
import pytest

VERSIONS = [2, 3]


@pytest.mark.parametrize("version", VERSIONS)
def test_gearbox_speed_ratio(slave, version):
    g = slave("Gearbox", version)
    vin, vout = g.vrs(["omega_m", "theta_m", "tau_s"]), g.vrs(["omega_s", "theta_s"])
    for om, th in [(530.0, 10.6), (-12.3, 4.56), (0.0, -1e3)]:
        g.set_real(vin, [om, th, 0.1])
        assert list(g.get_real(vout)) == [om / 53.0, th / 53.0]  # right after set
        g.do_step(g.time, 0.003)
        assert list(g.get_real(vout)) == [om / 53.0, th / 53.0]  # and after the step


@pytest.mark.parametrize("version", VERSIONS)
def test_gearbox_torque_ratio(slave, version):
    N, eta = 53.0, 0.6
    g = slave("Gearbox", version)
    vin, tau_m = g.vrs(["omega_m", "theta_m", "tau_s"]), g.vrs(["tau_m"])
    # motor drives the load: power to the load tau_s omega_s = 2 * 100/53 W >> P_eps
    g.set_real(vin, [100.0, 0.0, 2.0])
    assert g.get_real(tau_m)[0] == pytest.approx(2.0 / (N * eta), rel=1e-12)
    # load back-drives the motor: only tau_s eta / N reaches the motor
    g.set_real(vin, [-100.0, 0.0, 2.0])
    assert g.get_real(tau_m)[0] == pytest.approx(2.0 * eta / N, rel=1e-12)
    # standing still: the blend is the midpoint
    g.set_real(vin, [0.0, 0.0, 2.0])
    mid = 0.5 * (2.0 / (N * eta) + 2.0 * eta / N)
    assert g.get_real(tau_m)[0] == pytest.approx(mid, rel=1e-14)
    # a custom ratio and efficiency
    g2 = slave("Gearbox", version, {"N": 128.0, "eta": 0.9}, instance="g2")
    g2.set_real(vin, [-1000.0, 0.0, -3.0])  # negative torque, negative speed: driving
    assert g2.get_real(tau_m)[0] == pytest.approx(-3.0 / (128 * 0.9), rel=1e-12)


@pytest.mark.parametrize("version", VERSIONS)
def test_gearbox_blend_is_smooth(slave, version):
    g = slave("Gearbox", version)
    vin, tau_m = g.vrs(["omega_m", "theta_m", "tau_s"]), g.vrs(["tau_m"])
    out = []
    for om in np.linspace(-1e-3, 1e-3, 41):
        g.set_real(vin, [om, 0.0, 1.0])
        out.append(g.get_real(tau_m)[0])
    assert np.all(np.diff(out) > 0)  # monotone from eta/N to 1/(N eta)


def cable_T(theta, omega, L_path, v, r_s=0.0045, L_rest=0.30, k=1000.0, c=5.0):
    delta = L_path - (L_rest - r_s * theta)
    if delta <= 0:
        return 0.0
    return max(0.0, k * delta + c * (v + r_s * omega))


@pytest.mark.parametrize("version", VERSIONS)
def test_cable_hooke_and_torque(slave, version):
    cbl = slave("ElasticCable", version)
    vin, vout = cbl.vrs(["theta_s", "omega_s", "L_path", "v_path"]), cbl.vrs(["T", "tau_s", "delta"])
    cbl.set_real(vin, [0.0, 0.0, 0.31, 0.0])
    T, tau, delta = cbl.get_real(vout)
    assert delta == pytest.approx(0.01, rel=1e-12)
    assert T == pytest.approx(10.0, rel=1e-12)
    assert tau == pytest.approx(10.0 * 0.0045, rel=1e-12)
    cbl.do_step(0.0, 0.003)
    assert cbl.get_real(vout)[0] == pytest.approx(10.0, rel=1e-12)


@pytest.mark.parametrize("version", VERSIONS)
def test_cable_damping_sign(slave, version):
    cbl = slave("ElasticCable", version)
    vin, vT = cbl.vrs(["theta_s", "omega_s", "L_path", "v_path"]), cbl.vrs(["T"])
    tensions = []
    for v in (-0.5, 0.0, 0.5):
        cbl.set_real(vin, [0.0, 0.0, 0.32, v])
        tensions.append(cbl.get_real(vT)[0])
    assert tensions[0] < tensions[1] < tensions[2]  # lengthening -> more tension
    assert tensions[2] - tensions[1] == pytest.approx(5.0 * 0.5, rel=1e-9)
    cbl.set_real(vin, [0.0, 100.0, 0.32, 0.0])  # winding in also lengthens the cord
    assert cbl.get_real(vT)[0] == pytest.approx(1000 * 0.02 + 5.0 * 0.0045 * 100, rel=1e-12)


@pytest.mark.parametrize("version", VERSIONS)
def test_cable_slack_is_exactly_zero(slave, version):
    cbl = slave("ElasticCable", version)
    vin, vout = cbl.vrs(["theta_s", "omega_s", "L_path", "v_path"]), cbl.vrs(["T", "tau_s", "delta"])
    cbl.set_real(vin, [0.0, 0.0, 0.25, 3.0])  # slack, even while lengthening fast
    T, tau, delta = cbl.get_real(vout)
    assert T == 0.0 and tau == 0.0 and not math.copysign(1.0, T) < 0
    assert delta == pytest.approx(-0.05)
    cbl.set_real(vin, [0.0, 0.0, 0.301, -10.0])  # taut but shortening fast: never pushes
    T, tau, _ = cbl.get_real(vout)
    assert T == 0.0 and tau == 0.0


@pytest.mark.parametrize("version", VERSIONS)
def test_cable_random_sweep(slave, version):
    rng = np.random.default_rng(12345)
    cbl = slave("ElasticCable", version)
    vin, vout = cbl.vrs(["theta_s", "omega_s", "L_path", "v_path"]), cbl.vrs(["T", "tau_s"])
    for k in range(2000):
        x = [rng.uniform(-20, 20), rng.uniform(-50, 50), rng.uniform(0.1, 0.5), rng.uniform(-2, 2)]
        cbl.set_real(vin, x)
        T, tau = cbl.get_real(vout)
        assert T >= 0.0 and tau >= 0.0
        assert T == pytest.approx(cable_T(*x), rel=1e-12, abs=1e-12)
        if k % 10 == 0:
            cbl.do_step(cbl.time, 0.003)
            assert cbl.get_real(vout)[0] == T


@pytest.mark.parametrize("version", VERSIONS)
def test_cable_winding_shortens_free_length(slave, version):
    r_s = 0.005
    cbl = slave("ElasticCable", version, {"r_s": r_s})
    vin, vd = cbl.vrs(["theta_s", "omega_s", "L_path", "v_path"]), cbl.vrs(["delta", "T"])
    cbl.set_real(vin, [0.0, 0.0, 0.30, 0.0])
    assert list(cbl.get_real(vd)) == [0.0, 0.0]
    cbl.set_real(vin, [4.0, 0.0, 0.30, 0.0])  # 4 rad wound in: free length 0.30 - 0.02
    delta, T = cbl.get_real(vd)
    assert delta == pytest.approx(4.0 * r_s, rel=1e-12)
    assert T == pytest.approx(1000.0 * 4.0 * r_s, rel=1e-12)

# Gearbox: ideal ratio N with a direction-dependent efficiency, no state.
#   omega_s = omega_m / N,  theta_s = theta_m / N
#   tau_m = (tau_s / N) (s / eta + (1 - s) eta),  s = (1 + tanh(tau_s omega_s / P_eps)) / 2
name: Gearbox
description: >-
  Reduction gearbox with ratio N and an efficiency eta that costs torque when the
  motor drives the load and saves it when the load back-drives the motor (smooth blend).
default_step: 0.003
variables:
  - {name: omega_m, vr: 1, causality: input, unit: rad/s, start: 0.0, description: Motor shaft speed}
  - {name: theta_m, vr: 2, causality: input, unit: rad,   start: 0.0, description: Motor shaft angle}
  - {name: tau_s,   vr: 3, causality: input, unit: N.m,   start: 0.0, description: Load torque at the spindle (from the cable)}
  - {name: omega_s, vr: 4, causality: output, unit: rad/s, depends_on: [omega_m], description: Spindle speed omega_m / N}
  - {name: theta_s, vr: 5, causality: output, unit: rad,   depends_on: [theta_m], description: Spindle angle theta_m / N}
  - {name: tau_m,   vr: 6, causality: output, unit: N.m,   depends_on: [omega_m, tau_s], description: Load torque reflected to the motor shaft}
  - {name: N,     vr: 7, causality: parameter, unit: "1", start: 53.0,   description: Gear ratio (motor turns per spindle turn)}
  - {name: eta,   vr: 8, causality: parameter, unit: "1", start: 0.6,    description: "Efficiency, in (0, 1]"}
  - {name: P_eps, vr: 9, causality: parameter, unit: W,   start: 1.0e-3, description: Power scale of the smooth blend between driving and back-driven}

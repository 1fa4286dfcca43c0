# DCMotor: armature circuit and rotor of a permanent-magnet DC motor.
#   L di/dt = V - R i - k_e omega
#   J domega/dt = k_t i - b omega - tau_load
#   dtheta/dt = omega
# Value references are 1..n in the order below (0 is time in FMI 3.0).
name: DCMotor
description: >-
  Permanent-magnet DC motor (armature R-L circuit and rotor inertia), inputs held
  over a communication step: stepped exactly (the model is linear), or by RK4
  sub-steps when h_int > 0.
default_step: 0.003
variables:
  - {name: V,        vr: 1,  causality: input,  unit: V,   start: 0.0, description: Armature voltage}
  - {name: tau_load, vr: 2,  causality: input,  unit: N.m, start: 0.0, description: Load torque at the motor shaft (opposes positive rotation)}
  - {name: i,        vr: 3,  causality: output, unit: A,     depends_on: [], description: Armature current (state)}
  - {name: omega,    vr: 4,  causality: output, unit: rad/s, depends_on: [], description: Shaft angular speed (state)}
  - {name: theta,    vr: 5,  causality: output, unit: rad,   depends_on: [], description: Shaft angle (state)}
  - {name: tau_em,   vr: 6,  causality: output, unit: N.m,   depends_on: [], description: Electromagnetic torque k_t i}
  - {name: P_elec,   vr: 7,  causality: output, unit: W,     depends_on: [V], description: Electrical input power V i}
  - {name: R,        vr: 8,  causality: parameter, unit: Ohm,       start: 0.8,     description: Armature resistance}
  - {name: L,        vr: 9,  causality: parameter, unit: H,         start: 1.2e-4,  description: Armature inductance}
  - {name: k_t,      vr: 10, causality: parameter, unit: N.m/A,     start: 0.014,   description: Torque constant}
  - {name: k_e,      vr: 11, causality: parameter, unit: V.s/rad,   start: 0.014,   description: Back-EMF constant}
  - {name: J,        vr: 12, causality: parameter, unit: kg.m2,     start: 4.0e-7,  description: Rotor inertia}
  - {name: b,        vr: 13, causality: parameter, unit: N.m.s/rad, start: 1.0e-6,  description: Viscous friction coefficient}
  - {name: h_int,    vr: 14, causality: parameter, unit: s,         start: 0.0,     description: "0: exact step (matrix exponential of the linear model); > 0: RK4 with a communication step h split into ceil(h/h_int) equal sub-steps"}
  - {name: i_start,     vr: 15, causality: parameter, unit: A,     start: 0.0, description: Initial armature current}
  - {name: omega_start, vr: 16, causality: parameter, unit: rad/s, start: 0.0, description: Initial shaft speed}
  - {name: theta_start, vr: 17, causality: parameter, unit: rad,   start: 0.0, description: Initial shaft angle}
internal:
  - {name: key, size: 7, description: "h, R, L, k_t, k_e, J, b the exact step below was computed for"}
  - {name: Phi, size: 9, description: "exp(A h), row-major (states i, omega, theta)"}
  - {name: Gam, size: 6, description: "integral of exp(A s) B over the step (inputs V, tau_load)"}

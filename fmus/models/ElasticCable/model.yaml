# ElasticCable: inelastic kiteline wound on a spindle, in series with an
# elastic shockcord (spring k, damper c in parallel).  No state.
#   delta = L_path - (L_rest - r_s theta_s),  delta_dot = v_path + r_s omega_s
#   T = max(0, k delta + c delta_dot) if delta > 0 else 0
name: ElasticCable
description: >-
  Kiteline wound on a spindle in series with an elastic shockcord; the cable
  pulls, never pushes: slack gives exactly zero tension.
default_step: 0.003
variables:
  - {name: theta_s, vr: 1, causality: input, unit: rad,   start: 0.0, description: Spindle angle (positive winds the line in)}
  - {name: omega_s, vr: 2, causality: input, unit: rad/s, start: 0.0, description: Spindle speed}
  - {name: L_path,  vr: 3, causality: input, unit: m,     start: 0.3, description: Path length from the body (origin to insertion)}
  - {name: v_path,  vr: 4, causality: input, unit: m/s,   start: 0.0, description: Lengthening speed of the path}
  - {name: T,       vr: 5, causality: output, unit: N,    depends_on: [theta_s, omega_s, L_path, v_path], description: Cable tension (never negative)}
  - {name: tau_s,   vr: 6, causality: output, unit: N.m,  depends_on: [theta_s, omega_s, L_path, v_path], description: Load torque on the spindle T r_s}
  - {name: delta,   vr: 7, causality: output, unit: m,    depends_on: [theta_s, L_path], description: Stretch of the shockcord (negative when slack)}
  - {name: r_s,    vr: 8,  causality: parameter, unit: m,     start: 0.0045, description: Spindle radius}
  - {name: L_rest, vr: 9,  causality: parameter, unit: m,     start: 0.30,   description: Free length of line plus cord at theta_s = 0}
  - {name: k,      vr: 10, causality: parameter, unit: N/m,   start: 1000.0, description: Shockcord stiffness}
  - {name: c,      vr: 11, causality: parameter, unit: N.s/m, start: 5.0,    description: Shockcord damping}

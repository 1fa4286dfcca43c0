# The torso in its ready pose, 10 s with no drive: upright, arms at the sides, held by the
# pretensioned back (erector) and neck (splenius) muscles. Holding is by gearbox back-drive
# resistance at 0 V (no holding voltage): a back-driven N = 200 gearbox lets a 130 N cable
# creep at only ~0.16 mm/s through the shorted motor (creep falls as 1/N²; with N = 128 the
# head drifted 0.029 m, with N = 200 0.016 m). The pretensions balance gravity in the
# ready pose (least squares over the spine's 24 DOF of (dL/dq)^T T = -g(q0)); the spine's disc
# springs take the small remainder. Expect head_drift_m <= 0.02.
name: torso_ready_hold
step: 0.003
duration: 10.002       # 3334 steps of 3 ms (10 s is not a whole number of them)
seed: 0
body:
  engine: dart
  model: torso
  pretension_N: {erector_l: 129.3, erector_r: 129.3, splenius_l: 12.4, splenius_r: 12.4}
muscles:
  parameters:
    gearbox: {N: 200, eta: 0.6}
    cable: {k: 5000, c: 20}
  rest_length: auto      # every other cable just taut in the ready pose
drive:
  supply_V: 12
logging:
  decimation: 10
  signals: [T, L]

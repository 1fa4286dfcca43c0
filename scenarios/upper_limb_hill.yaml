# The OpenSim upper-limb model (body/models/upper_limb.osim) with its six Hill muscles as FMUs
# (HillMuscle, their properties read from the file): the biceps and brachialis flex the elbow from
# its ready pose while the anterior deltoid raises the arm, then they relax and the arm falls back.
name: upper_limb_hill
step: 0.003
duration: 3.0
seed: 0
body:
  engine: dart
  model: upper_limb     # body/models/upper_limb.osim
muscles:
  chain:
    muscle: HillMuscle
  connections:
    - drive.excitation -> muscle.u
    - body.length -> muscle.L_path
    - body.speed -> muscle.v_path
    - muscle.T -> body.tension
  parameters:
    muscle: {a_start: 0.01}
drive:
  supply_V: 1           # the drive's values are excitations, 0..1
  waveforms:
    biceps_long:
      t: [0.0, 0.2, 1.2, 1.4, 3.0]
      V: [0.02, 0.6, 0.6, 0.02, 0.02]
    brachialis:
      t: [0.0, 0.2, 1.2, 1.4, 3.0]
      V: [0.02, 0.5, 0.5, 0.02, 0.02]
    anterior_deltoid:
      t: [0.0, 0.3, 1.5, 1.7, 3.0]
      V: [0.02, 0.8, 0.8, 0.02, 0.02]
logging:
  decimation: 5
  signals: [u, a, F, L]
bus:
  timeout_s: 10

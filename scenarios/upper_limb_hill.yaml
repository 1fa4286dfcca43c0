# The OpenSim upper-limb model (body/models/upper_limb.osim) with its six Hill muscles as FMUs
# (HillMuscle, their properties read from the file): from the ready pose the anterior deltoid raises
# the arm while the biceps and brachialis flex the elbow into its limit; then the triceps extends it.
name: upper_limb_hill
step: 0.003
duration: 3.0
seed: 0
body:
  engine: dart
  model: upper_limb     # body/models/upper_limb.osim
  substeps: 3           # three DART steps a communication step: within 2° of OpenSim's forward run
muscles:
  chain:
    muscle: HillMuscle
  connections:
    - drive.excitation -> muscle.u
    - body.length -> muscle.L_path
    - body.speed -> muscle.v_path
    - muscle.T -> body.tension
  parameters:
    muscle: {a_start: 0.05}
drive:
  supply_V: 1           # the drive's values are excitations, 0..1
  waveforms:
    anterior_deltoid:
      t: [0.0, 0.2, 3.0]
      V: [0.05, 0.25, 0.25]
    posterior_deltoid:
      t: [0.0, 3.0]
      V: [0.1, 0.1]
    pectoralis_clavicular:
      t: [0.0, 3.0]
      V: [0.05, 0.05]
    biceps_long:
      t: [0.0, 0.2, 1.4, 1.6, 3.0]
      V: [0.05, 0.2, 0.2, 0.02, 0.02]
    brachialis:
      t: [0.0, 0.2, 1.4, 1.6, 3.0]
      V: [0.05, 0.2, 0.2, 0.02, 0.02]
    triceps_long:
      t: [0.0, 1.4, 1.6, 3.0]
      V: [0.02, 0.02, 0.2, 0.2]
logging:
  decimation: 5
  signals: [u, a, F, L]
bus:
  timeout_s: 10

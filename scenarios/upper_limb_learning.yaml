# The paper's learner reaches bottles with the OpenSim upper limb (body/models/upper_limb.osim) and
# its six Hill muscles (HillMuscle FMUs, their properties read from the file): from random seed
# co-activations, a bottle placed at random in a ball in front of the hand, the drive's commands as
# excitations (negative ones relax the muscle).
#   cosim run upper_limb_learning --out runs/upper_limb_learning
#   cosim experiment upper_limb_learning --runs 4 --out runs/upper_limb_experiment
name: upper_limb_learning
step: 0.003
duration: 3.0          # one trial at most (learning.config.trial_max_s)
seed: 0
body:
  engine: dart
  model: upper_limb     # body/models/upper_limb.osim
  task: {hands: [hand]}
  collide: [hand, forearm]
  target:
    zone_center: [0.45, -0.07, 1.18]
    zone_radius: 0.08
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
  supply_V: 1           # the learner's commands are excitations, 0..1
logging:
  rrd: false
learning:
  presentations: 600
  workers: 1
  batch: 1
  seeds: random
  preset: babbling
  trial_timeout_s: 120
  replays: 4
  synergy_criterion: vaf
bus:
  timeout_s: 60

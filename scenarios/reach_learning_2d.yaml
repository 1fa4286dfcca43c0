# The paper's reaching learner on the planar arm (pymunk): short enough for tests, with the
# same algorithm, constants and outputs as the torso run. 30 seed presentations (10 designed
# co-activations from planar_arm.seeds.yaml, 20 variations), then the learning presentations,
# two trials each (the proposal and its reappraisal), on a pool of trial workers over zenoh.
name: reach_learning_2d
step: 0.003
duration: 3.0          # one trial at most (learning.config.trial_max_s)
seed: 0
body:
  engine: pymunk
  model: planar_arm
muscles:
  parameters:
    gearbox: {N: 53, eta: 0.6}
    cable: {k: 5000, c: 20}
  rest_length: auto
  pretension_N: 2.0
drive:
  supply_V: 12
logging:
  rrd: false           # the learner writes learning.rrd; trials are not logged one by one
learning:
  presentations: 120
  workers: 1
  seeds: planar_arm.seeds.yaml
  trial_timeout_s: 60
  config:
    # the 4 nearest SARs blend (the torso's default is 2): on this arm, 300 presentations, 4 seeds,
    # stage-6 strike+touch 68 % at k = 4 against 62 % at k = 2 (bench/learning_study.py)
    proximity_neighbours: 4
  replays: 6
bus:
  timeout_s: 20

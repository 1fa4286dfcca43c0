# The paper's reaching learner on the planar arm (pymunk), with the same algorithm, constants and
# outputs as the torso run (tests shorten it). 30 seed presentations (10 designed co-activations
# from planar_arm.seeds.yaml, 20 variations), then 600 learning presentations, two trials each
# (the proposal and its reappraisal), on 2 trial workers over zenoh (4 presentations under way).
# 600, because the arm rises slowly: over seeds 0-3 strike+touch goes 51.2 +- 9.6 -> 77.2 +- 6.2 %
# from stage 1 to stage 6 (touch 9 %), stage 6 the best stage; a run of 120 presentations was
# flat (53.8 -> 51.2 %, stage 6 3.8 below the best). `cosim run` takes about 80 s (bench/README.md).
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
  presentations: 600
  workers: 2
  seeds: planar_arm.seeds.yaml
  trial_timeout_s: 60
  config:
    # the 4 nearest SARs blend (the torso's default is 2): on this arm, 300 presentations, 4 seeds,
    # stage-6 strike+touch 68 % at k = 4 against 62 % at k = 2 (bench/learning_study.py)
    proximity_neighbours: 4
  replays: 6
bus:
  timeout_s: 20

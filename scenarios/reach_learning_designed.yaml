# The paper's experiment on the DART torso from the hand-designed seeds (torso.seeds.yaml) under the
# learning rule's defaults: reach_learning.yaml up to the twentieth session (bench/README.md's figures
# for reach_learning.yaml before then are this file's). 1000 learning presentations after 30 seed
# presentations (10 designed co-activations and 20 variations), two trials each, a bottle placed at
# random in a sphere in front of the robot, the nearest hand used and muscles of both sides free to
# take part. Back and neck pretensioned as in torso_ready_hold (N = 200 gearboxes hold the ready pose
# by back-drive resistance); the arms' gearboxes are N = 53. Over the paper's protocol (seeds 0-3)
# phase 1 ends at 88.6 +- 2.5 % strike+touch but touches 20.2 +- 11.1 % and its stores need 2 NMF
# synergies for 90 % VAF; phase 2 over Kaiser's basis ends at 89.8 +- 2.6 %:
#   cosim experiment scenarios/reach_learning_designed.yaml --runs 4 --out DIR --workers 2
name: reach_learning_designed
step: 0.003
duration: 3.0          # one trial at most (learning.config.trial_max_s)
seed: 0
body:
  engine: dart
  model: torso
  pretension_N: {erector_l: 129.3, erector_r: 129.3, splenius_l: 12.4, splenius_r: 12.4}
  target:
    zone_center: [0.35, 0.0, 1.0]
    zone_radius: 0.15
muscles:
  parameters:
    gearbox: {N: 53, eta: 0.6}
    cable: {k: 5000, c: 20}
  overrides:
    erector_l: {gearbox: {N: 200}}
    erector_r: {gearbox: {N: 200}}
    splenius_l: {gearbox: {N: 200}}
    splenius_r: {gearbox: {N: 200}}
    rectus_l: {gearbox: {N: 200}}
    rectus_r: {gearbox: {N: 200}}
  rest_length: auto
drive:
  supply_V: 12
logging:
  rrd: false
learning:
  presentations: 1000
  workers: 2
  seeds: torso.seeds.yaml
  trial_timeout_s: 120
  replays: 6
bus:
  timeout_s: 60

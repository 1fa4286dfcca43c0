# The paper's experiment on the DART torso: 1000 learning presentations after 30 seed presentations
# (10 designed co-activations and 20 variations), two trials each, a bottle placed at random in a
# sphere in front of the robot, the nearest hand used and muscles of both sides free to take part.
# Back and neck pretensioned as in torso_ready_hold (N = 200 gearboxes hold the ready pose by
# back-drive resistance); the arms' gearboxes are N = 53. The designed seeds are tuned by trials
# (torso.tuned.seeds.yaml: `cosim design-seeds` from the hand-designed torso.seeds.yaml, sigma0 0.2);
# phase 1 stores the better of blend and mutant (`reappraisal_keeps: better`), phase 2 stores the
# mutant, as the paper does, over the VAF criterion's synergies. reach_learning_designed.yaml is the
# same body and task from the hand-designed seeds under the paper's storing rule.
#   cosim run scenarios/reach_learning.yaml --out runs/reach_learning --workers 2
#   cosim experiment scenarios/reach_learning.yaml --runs 4 --out runs/experiment --workers 2
# Over that protocol (seeds 0-3; and 4-7 with --seed 4): phase 1 ends at 89.0 and 88.7 %
# strike+touch, touching 29.5 and 25.8 % in stage 6, and its stores need 5.0 and 5.5 NMF synergies
# for 90 % VAF; phase 2 ends at 89.2 and 87.3 %, level with phase 1, and reaches phase 1's final
# within 60 % of the presentations in 7 runs of 8 (bench/README.md).
name: reach_learning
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
  seeds: torso.tuned.seeds.yaml
  trial_timeout_s: 120
  replays: 6
  config:
    # touch 29.5 +- 5.5 % against 24.1 +- 8.4 without it (the whole experiment, seeds 0-3); in
    # process over 8 seeds +2.6 points (s.e. 2.3) at the cost of a late erosion there (bench/README.md)
    reappraisal_keeps: better
  # phase 2 (over the synergies) stores the mutant, as the paper does: over 8 seeds its stage 6 is
  # 2.2 points (s.e. 1.8) above phase 2 with `better` and 0.6 below phase 1 (bench/README.md)
  synergy_config: {reappraisal_keeps: mutant}
  # phase 2 over the synergies the NMF VAF criterion counts (k 8-11 here), not Kaiser's count
  # (k 7-8): over Kaiser's basis phase 2 ended 3-6 points lower, 82.2 against 88.3 % storing the
  # mutant in both phases and 82.1 against 85.4 storing the better (bench/README.md)
  synergy_criterion: vaf
bus:
  timeout_s: 60

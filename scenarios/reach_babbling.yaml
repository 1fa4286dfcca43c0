# The main scenario's body and task learned from random seed co-activations
# (learner.seeds.random_templates, drawn from the run's seed) instead of the designed ones: the
# issue's test that the learner learns, not only blends. The babbling preset stores every trial as a
# reach to wherever the hand went and lets the creep switch muscles on, so the store walks towards
# the zone one stepping stone at a time; the mutant is stored, as the paper does. The walk needs the
# paper's sequential loop (`batch: 1`): each presentation is planned from the store its predecessor
# left. Over seeds 0-3 and 1000 presentations strike+touch rises 17.1 +- 8.4 -> 45.0 +- 26.1 %
# from stage 1 to stage 6 (+28; per run 24->16, 8->30, 11->67, 25->67) against +8.5 points with 4
# presentations under way; seeds 4-7: 3.4 +- 4.0 -> 30.3 +- 26.9 % (+27; 7->62, 0->3, 0->14, 7->42;
# bench/README.md). One run keeps one worker busy, so give it one worker;
# `cosim experiment` plays two runs at once and keeps two busy.
#   cosim run scenarios/reach_babbling.yaml --out runs/reach_babbling
#   cosim experiment scenarios/reach_babbling.yaml --runs 4 --out runs/babbling --workers 2
name: reach_babbling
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
  workers: 1
  # the paper's sequential loop: from random seeds 4 under way rise a third as far (above)
  batch: 1
  seeds: random
  preset: babbling
  trial_timeout_s: 120
  replays: 6
  config:
    reappraisal_keeps: mutant  # as the paper stores; what the figures above measured
  # phase 2 over the synergies the NMF VAF criterion counts, as in reach_learning.yaml
  synergy_criterion: vaf
bus:
  timeout_s: 60

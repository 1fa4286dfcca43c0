# reach_learning.yaml with designed seeds tuned by trials (torso.tuned.seeds.yaml: `cosim design-seeds`
# from torso.seeds.yaml, sigma0 0.2) in place of the hand-designed ones, and the better of blend and
# mutant stored in phase 1 (`reappraisal_keeps: better`); phase 2 stores the mutant, as the paper
# does (`synergy_config`); everything else the same. Over the paper's protocol, on seeds 0-3 and on
# seeds 4-7: phase 1 ends at 89.0 and 88.7 % strike+touch, touching 29.5 and 25.8 % in stage 6, its
# stores need 5.0 and 5.5 NMF synergies for 90 % VAF; phase 2 over the VAF criterion's basis ends at
# 89.2 and 87.3 %, level with phase 1 but not better, and reaches phase 1's final within 60 % of the
# presentations in 7 runs of 8:
#   cosim experiment scenarios/reach_learning_tuned.yaml --runs 4 --out DIR --workers 2 --criterion vaf
# (bench/README.md, eighteenth and nineteenth sessions; the earlier tables there were measured without
# `better`).
name: reach_learning_tuned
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
bus:
  timeout_s: 60

# reach_learning.yaml with designed seeds tuned by trials (torso.tuned.seeds.yaml: `cosim design-seeds`
# from torso.seeds.yaml, sigma0 0.2) in place of the hand-designed ones; everything else the same.
# Its stores keep 5-7 NMF synergies for 90 % VAF (the hand-designed seeds' keep 2), touch 24 %,
# and phase 2 plays best over the VAF criterion's basis (bench/README.md, twelfth session):
#   cosim experiment scenarios/reach_learning_tuned.yaml --runs 4 --out DIR --workers 2 --criterion vaf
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
bus:
  timeout_s: 60

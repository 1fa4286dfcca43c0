# Ten designed seed actions of the planar arm (learner.seeds.SeedTemplate, two stages each) that
# span its target zone (centre (0.40, 0, 1.15), radius 0.13, the x-z disc) and together use every
# muscle. Stage 1 bends the elbow up in front of the body (clear of the target's base) while the
# antagonists unwind; stage 2 swings the shoulder forward so the hand meets the bottle's side.
# Measured through learner.signal (100 ms ticks, 2 Hz filter) with the planar_reach_scripted muscle
# settings (N = 53, k = 5000 N/m), 3 s trials, the trial ending at contact:
#   reach_center strikes a bottle at (0.40, 1.15) at 0.55 m/s; reach_up at (0.40, 1.26), 0.50 m/s;
#   reach_down at (0.40, 1.04), 0.74 m/s; reach_far at (0.51, 1.15), 0.90 m/s; reach_near passes
#   0.115 m from (0.29, 1.15) without contact, but biarticular_lift strikes there at 0.31 m/s;
#   high_arc strikes at the centre (1.01 m/s) and low (0.56 m/s). The other three are untuned.
- name: reach_center
  stages:
  - weights: {elbow_flexor: 0.88, elbow_extensor: -0.95, shoulder_flexor: 0.22, shoulder_extensor: -0.95, biarticular_extensor: -0.95}
    duration_s: 1.06
    gain: 1.0
    waypoints: &id001
    - [0.05, 0.95]
    - [0.3, 0.95]
    - [0.7, 0.95]
    - [0.95, 0.95]
  - weights: {shoulder_flexor: 0.83, elbow_flexor: -0.95, elbow_extensor: 0.02, shoulder_extensor: -0.95, biarticular_extensor: -0.95}
    duration_s: 1.55
    gain: 1.0
    waypoints: *id001
- name: reach_up
  stages:
  - weights: {elbow_flexor: 0.94, elbow_extensor: -0.95, shoulder_flexor: 0.01, shoulder_extensor: -0.95, biarticular_extensor: -0.95}
    duration_s: 1.26
    gain: 1.0
    waypoints: *id001
  - weights: {shoulder_flexor: 0.94, elbow_flexor: -0.95, elbow_extensor: 0.02, shoulder_extensor: -0.95, biarticular_extensor: 0.25}
    duration_s: 1.49
    gain: 1.0
    waypoints: *id001
- name: reach_down
  stages:
  - weights: {elbow_flexor: 0.9, elbow_extensor: -0.95, shoulder_flexor: 0.27, shoulder_extensor: -0.95, biarticular_extensor: -0.95}
    duration_s: 1.23
    gain: 1.0
    waypoints: *id001
  - weights: {shoulder_flexor: 0.9, elbow_flexor: -0.95, elbow_extensor: 0.02, shoulder_extensor: -0.95, biarticular_extensor: -0.01}
    duration_s: 1.57
    gain: 1.0
    waypoints: *id001
- name: reach_far
  stages:
  - weights: {elbow_flexor: 0.95, elbow_extensor: -0.95, shoulder_flexor: 0.37, shoulder_extensor: -0.95, biarticular_extensor: -0.95}
    duration_s: 0.94
    gain: 1.0
    waypoints: *id001
  - weights: {shoulder_flexor: 0.68, elbow_flexor: -0.95, elbow_extensor: 0.02, shoulder_extensor: -0.95, biarticular_extensor: -0.08}
    duration_s: 0.92
    gain: 1.0
    waypoints: *id001
- name: reach_near
  stages:
  - weights: {elbow_flexor: 0.93, elbow_extensor: -0.95, shoulder_flexor: 0.03, shoulder_extensor: -0.95, biarticular_extensor: -0.95}
    duration_s: 1.09
    gain: 1.0
    waypoints: *id001
  - weights: {shoulder_flexor: 0.55, elbow_flexor: -0.95, elbow_extensor: 0.02, shoulder_extensor: -0.95, biarticular_extensor: -0.54}
    duration_s: 1.47
    gain: 1.0
    waypoints: *id001
- name: biarticular_lift
  stages:
  - weights: {biarticular_flexor: 0.9, biarticular_extensor: -0.9, shoulder_extensor: -0.8, elbow_extensor: -0.8}
    duration_s: 1.2
    gain: 1.0
    waypoints: *id001
  - weights: {shoulder_flexor: 0.6, biarticular_flexor: -0.6, elbow_extensor: 0.5, shoulder_extensor: -0.8}
    duration_s: 1.2
    gain: 1.0
    waypoints: *id001
- name: shoulder_then_elbow
  stages:
  - weights: {shoulder_flexor: 0.85, shoulder_extensor: -0.9, biarticular_extensor: -0.7}
    duration_s: 1.2
    gain: 1.0
  - weights: {elbow_flexor: 0.6, elbow_extensor: -0.8, shoulder_flexor: 0.3}
    duration_s: 1.0
    gain: 1.0
- name: straight_arm_swing
  stages:
  - weights: {shoulder_flexor: 0.9, biarticular_flexor: 0.3, shoulder_extensor: -0.9, biarticular_extensor: -0.9}
    duration_s: 1.4
    gain: 1.0
  - weights: {shoulder_flexor: 0.4, elbow_extensor: 0.3, shoulder_extensor: -0.5}
- name: high_arc
  stages:
  - weights: {elbow_flexor: 0.8, biarticular_flexor: 0.7, elbow_extensor: -0.9, biarticular_extensor: -0.9, shoulder_extensor: -0.6}
    duration_s: 1.1
    gain: 1.0
    waypoints: *id001
  - weights: {shoulder_flexor: 0.7, elbow_extensor: 0.4, elbow_flexor: -0.7, biarticular_flexor: -0.5, shoulder_extensor: -0.9}
    duration_s: 1.3
    gain: 1.0
- name: cocontract_slow
  stages:
  - weights: {shoulder_flexor: 0.5, shoulder_extensor: -0.5, elbow_flexor: 0.4, elbow_extensor: -0.4, biarticular_flexor: 0.3,
      biarticular_extensor: -0.4}
    duration_s: 1.6
    gain: 1.0
  - weights: {shoulder_flexor: 0.3, shoulder_extensor: 0.1, elbow_flexor: -0.3, elbow_extensor: 0.3, biarticular_flexor: 0.1,
      biarticular_extensor: 0.1}
    duration_s: 1.2
    gain: 0.5

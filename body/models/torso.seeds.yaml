# Ten designed seed actions of the torso (learner.seeds.SeedTemplate, two stages each) spanning its
# target zone in front (both sides, high, low, far with a lean, near across the body) and
# together using all 36 muscles. right_reach_mid is scenarios/torso_reach_scripted.yaml's drive as
# weights (w = V / 12, near-constant signals): played through learner.signal with that scenario's
# muscle settings it touches a bottle at (0.356, -0.156, 1.029) at 0.11 m/s, within 0.106 m. The left ones mirror the
# right; the rest add shoulder-girdle, trunk, neck and wrist muscles to it (not tuned by trials).
- name: right_reach_mid
  side: right
  stages:
  - weights: {deltoid_ant_r: 0.592, deltoid_mid_r: -0.067, pectoralis_r: -0.767, biceps_r: 0.892, brachialis_r: 0.283, triceps_r: 0.392,
      deltoid_post_r: -0.992, latissimus_r: -0.992}
    duration_s: 1.5
    gain: 1.0
    waypoints: &id001
    - [0.02, 0.98]
    - [0.3, 0.98]
    - [0.7, 0.98]
    - [0.98, 0.98]
  - weights: {deltoid_ant_r: 0.483, deltoid_mid_r: 0.633, pectoralis_r: 0.933, biceps_r: -0.508, brachialis_r: -0.283, triceps_r: -0.825,
      deltoid_post_r: -0.992, latissimus_r: -0.992}
    duration_s: 1.4
    gain: 1.0
    waypoints: *id001
- name: left_reach_mid
  side: left
  stages:
  - weights: {deltoid_ant_l: 0.592, deltoid_mid_l: -0.067, pectoralis_l: -0.767, biceps_l: 0.892, brachialis_l: 0.283, triceps_l: 0.392,
      deltoid_post_l: -0.992, latissimus_l: -0.992}
    duration_s: 1.5
    gain: 1.0
    waypoints: *id001
  - weights: {deltoid_ant_l: 0.483, deltoid_mid_l: 0.633, pectoralis_l: 0.933, biceps_l: -0.508, brachialis_l: -0.283, triceps_l: -0.825,
      deltoid_post_l: -0.992, latissimus_l: -0.992}
    duration_s: 1.4
    gain: 1.0
    waypoints: *id001
- name: right_reach_high
  side: right
  stages:
  - weights: {deltoid_ant_r: 0.592, deltoid_mid_r: 0.5, pectoralis_r: -0.767, biceps_r: 0.892, brachialis_r: 0.283, triceps_r: 0.392,
      deltoid_post_r: -0.992, latissimus_r: -0.992, trapezius_r: 0.4, serratus_r: 0.5}
    duration_s: 1.5
    gain: 1.0
    waypoints: *id001
  - weights: {deltoid_ant_r: 0.483, deltoid_mid_r: 0.633, pectoralis_r: 0.933, biceps_r: -0.508, brachialis_r: -0.283, triceps_r: -0.825,
      deltoid_post_r: -0.992, latissimus_r: -0.992, trapezius_r: 0.3}
    duration_s: 1.4
    gain: 1.0
    waypoints: *id001
- name: left_reach_high
  side: left
  stages:
  - weights: {deltoid_ant_l: 0.592, deltoid_mid_l: 0.5, pectoralis_l: -0.767, biceps_l: 0.892, brachialis_l: 0.283, triceps_l: 0.392,
      deltoid_post_l: -0.992, latissimus_l: -0.992, trapezius_l: 0.4, serratus_l: 0.5}
    duration_s: 1.5
    gain: 1.0
    waypoints: *id001
  - weights: {deltoid_ant_l: 0.483, deltoid_mid_l: 0.633, pectoralis_l: 0.933, biceps_l: -0.508, brachialis_l: -0.283, triceps_l: -0.825,
      deltoid_post_l: -0.992, latissimus_l: -0.992, trapezius_l: 0.3}
    duration_s: 1.4
    gain: 1.0
    waypoints: *id001
- name: right_reach_low
  side: right
  stages:
  - weights: {deltoid_ant_r: 0.414, deltoid_mid_r: -0.047, pectoralis_r: -0.537, biceps_r: 0.624, brachialis_r: 0.198, triceps_r: 0.274,
      deltoid_post_r: -0.694, latissimus_r: -0.694, rhomboid_r: 0.3}
    duration_s: 1.5
    gain: 1.0
    waypoints: *id001
  - weights: {deltoid_ant_r: 0.338, deltoid_mid_r: 0.443, pectoralis_r: 0.653, biceps_r: -0.356, brachialis_r: -0.198, triceps_r: -0.578,
      deltoid_post_r: -0.694, latissimus_r: -0.694, wrist_flexor_r: 0.3, pronator_r: 0.3}
    duration_s: 1.4
    gain: 1.0
    waypoints: *id001
- name: left_reach_low
  side: left
  stages:
  - weights: {deltoid_ant_l: 0.414, deltoid_mid_l: -0.047, pectoralis_l: -0.537, biceps_l: 0.624, brachialis_l: 0.198, triceps_l: 0.274,
      deltoid_post_l: -0.694, latissimus_l: -0.694, rhomboid_l: 0.3}
    duration_s: 1.5
    gain: 1.0
    waypoints: *id001
  - weights: {deltoid_ant_l: 0.338, deltoid_mid_l: 0.443, pectoralis_l: 0.653, biceps_l: -0.356, brachialis_l: -0.198, triceps_l: -0.578,
      deltoid_post_l: -0.694, latissimus_l: -0.694, wrist_flexor_l: 0.3, pronator_l: 0.3}
    duration_s: 1.4
    gain: 1.0
    waypoints: *id001
- name: right_reach_far_lean
  side: right
  stages:
  - weights: {deltoid_ant_r: 0.592, deltoid_mid_r: -0.067, pectoralis_r: -0.767, biceps_r: 0.892, brachialis_r: 0.283, triceps_r: 0.392,
      deltoid_post_r: -0.992, latissimus_r: -0.992, rectus_l: 0.3, rectus_r: 0.3, erector_l: -0.2, erector_r: -0.2}
    duration_s: 1.5
    gain: 1.0
    waypoints: *id001
  - weights: {deltoid_ant_r: 0.483, deltoid_mid_r: 0.633, pectoralis_r: 0.933, biceps_r: -0.508, brachialis_r: -0.283, triceps_r: -0.825,
      deltoid_post_r: -0.992, latissimus_r: -0.992, wrist_extensor_r: 0.4, supinator_r: 0.3}
    duration_s: 1.4
    gain: 1.0
    waypoints: *id001
- name: left_reach_far_lean
  side: left
  stages:
  - weights: {deltoid_ant_l: 0.592, deltoid_mid_l: -0.067, pectoralis_l: -0.767, biceps_l: 0.892, brachialis_l: 0.283, triceps_l: 0.392,
      deltoid_post_l: -0.992, latissimus_l: -0.992, rectus_l: 0.3, rectus_r: 0.3, erector_l: -0.2, erector_r: -0.2}
    duration_s: 1.5
    gain: 1.0
    waypoints: *id001
  - weights: {deltoid_ant_l: 0.483, deltoid_mid_l: 0.633, pectoralis_l: 0.933, biceps_l: -0.508, brachialis_l: -0.283, triceps_l: -0.825,
      deltoid_post_l: -0.992, latissimus_l: -0.992, wrist_extensor_l: 0.4, supinator_l: 0.3}
    duration_s: 1.4
    gain: 1.0
    waypoints: *id001
- name: both_reach_centre
  side: both
  stages:
  - weights: {deltoid_ant_r: 0.473, deltoid_mid_r: -0.053, pectoralis_r: -0.613, biceps_r: 0.713, brachialis_r: 0.227, triceps_r: 0.313,
      deltoid_post_r: -0.793, latissimus_r: -0.793, deltoid_ant_l: 0.473, deltoid_mid_l: -0.053, pectoralis_l: -0.613, biceps_l: 0.713,
      brachialis_l: 0.227, triceps_l: 0.313, deltoid_post_l: -0.793, latissimus_l: -0.793, splenius_l: 0.2, splenius_r: 0.2}
    duration_s: 1.5
    gain: 1.0
    waypoints: *id001
  - weights: {deltoid_ant_r: 0.387, deltoid_mid_r: 0.507, pectoralis_r: 0.747, biceps_r: -0.407, brachialis_r: -0.227, triceps_r: -0.66,
      deltoid_post_r: -0.793, latissimus_r: -0.793, deltoid_ant_l: 0.387, deltoid_mid_l: 0.507, pectoralis_l: 0.747, biceps_l: -0.407,
      brachialis_l: -0.227, triceps_l: -0.66, deltoid_post_l: -0.793, latissimus_l: -0.793}
    duration_s: 1.4
    gain: 1.0
    waypoints: *id001
- name: right_across_near
  side: right
  stages:
  - weights: {deltoid_ant_r: 0.473, deltoid_mid_r: -0.053, pectoralis_r: 0.6, biceps_r: 0.9, brachialis_r: 0.227, triceps_r: 0.313,
      deltoid_post_r: -0.793, latissimus_r: -0.793, serratus_r: 0.3}
    duration_s: 1.3
    gain: 1.0
    waypoints: *id001
  - weights: {deltoid_ant_r: 0.29, deltoid_mid_r: 0.38, pectoralis_r: 0.7, biceps_r: -0.305, brachialis_r: -0.17, triceps_r: 0.4,
      deltoid_post_r: -0.595, latissimus_r: -0.595, splenius_l: 0.1, splenius_r: 0.1}
    duration_s: 1.2
    gain: 1.0
    waypoints: *id001

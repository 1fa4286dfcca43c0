# 10 designed seed actions of scenario 'reach_learning_designed' (then named reach_learning), tuned by trials:
#   cosim design-seeds reach_learning_designed.yaml --targets 10 --budget 200 --seed 100 --sigma0 0.2
# CMA-ES (200 trials per target, sigma0 0.2, from the best seed of torso.seeds.yaml) under the learner's reward at
# targets drawn on seed 100; the idle arm's weights held. Per seed: target, outcome, reward.
#   tuned_0_left: +0.314, +0.010, +0.989  touch  62.0
#   tuned_1_left: +0.372, +0.083, +0.928  touch  62.5
#   tuned_2_right: +0.379, -0.027, +1.073  touch  65.9
#   tuned_3_right: +0.299, -0.072, +0.993  touch  62.4
#   tuned_4_right: +0.310, -0.018, +1.008  touch  61.9
#   tuned_5_left: +0.292, +0.057, +1.117  strike  56.4
#   tuned_6_right: +0.339, -0.078, +1.080  touch  62.6
#   tuned_7_right: +0.392, -0.089, +0.958  touch  62.1
#   tuned_8_left: +0.224, +0.046, +1.033  touch  65.3
#   tuned_9_right: +0.484, -0.043, +0.998  strike  54.0
- name: tuned_0_left
  side: left
  stages:
  - weights: {trapezius_l: -0.224004, serratus_l: -0.08798, rhomboid_l: 0.641854, deltoid_ant_l: 0.995022, deltoid_mid_l: -0.71447,
      deltoid_post_l: 0.108467, pectoralis_l: -0.923444, latissimus_l: -0.419635, biceps_l: 0.937257, triceps_l: 0.237301,
      brachialis_l: 0.999695, wrist_flexor_l: -0.238493, wrist_extensor_l: -0.011764, pronator_l: 0.116149, supinator_l: -0.856523,
      erector_l: -0.760767, rectus_l: -0.396446, splenius_l: 0.648875}
    duration_s: 2.024742
    gain: 1.976332
    waypoints:
    - [0.217443, 0.911961]
    - [0.37592, -0.142102]
    - [0.627143, 0.382705]
    - [0.633126, 0.737995]
  - weights: {trapezius_l: 0.55008, serratus_l: 0.75567, rhomboid_l: -0.950002, deltoid_ant_l: 0.33912, deltoid_mid_l: 0.062547,
      deltoid_post_l: -0.390354, pectoralis_l: -0.662909, latissimus_l: -0.551399, biceps_l: 0.813319, triceps_l: -0.811381,
      brachialis_l: -0.513774, wrist_flexor_l: 0.920407, wrist_extensor_l: 0.320729, pronator_l: 0.812881, supinator_l: 0.367713,
      erector_l: 0.994655, rectus_l: -0.261441, splenius_l: 0.06523}
    duration_s: 2.54956
    gain: 0.659652
    waypoints:
    - [0.01091, 0.910801]
    - [0.050107, 0.99882]
    - [0.059263, 0.996873]
    - [0.939612, 0.590218]
- name: tuned_1_left
  side: left
  stages:
  - weights: {trapezius_l: -0.237702, serratus_l: 0.261633, rhomboid_l: 0.721146, deltoid_ant_l: 0.7612, deltoid_mid_l: -0.057467,
      deltoid_post_l: -0.776179, pectoralis_l: -0.315668, latissimus_l: -0.385335, biceps_l: 0.773822, triceps_l: 0.021258,
      brachialis_l: 2.0e-05, wrist_flexor_l: -0.364935, wrist_extensor_l: -0.240581, pronator_l: -0.032915, supinator_l: -0.403295,
      erector_l: -0.033601, rectus_l: -0.024868, splenius_l: -0.995957}
    duration_s: 2.295973
    gain: 1.530383
    waypoints:
    - [0.014603, 0.736506]
    - [0.406097, 0.392487]
    - [0.518196, 0.86515]
    - [0.733767, 0.198631]
  - weights: {trapezius_l: 0.215215, serratus_l: 0.576183, rhomboid_l: -0.858042, deltoid_ant_l: 0.601485, deltoid_mid_l: 0.409428,
      deltoid_post_l: -0.996063, pectoralis_l: 0.992036, latissimus_l: -0.63514, biceps_l: -0.327563, triceps_l: -0.547116,
      brachialis_l: -0.132063, wrist_flexor_l: -0.120149, wrist_extensor_l: 0.689099, pronator_l: 0.068792, supinator_l: -0.210119,
      erector_l: -0.642584, rectus_l: -0.415394, splenius_l: 0.137147}
    duration_s: 2.261456
    gain: 0.1305
    waypoints:
    - [0.016169, 0.626138]
    - [0.369033, 0.893411]
    - [0.884569, 0.777038]
    - [0.927801, 0.980172]
- name: tuned_2_right
  side: right
  stages:
  - weights: {trapezius_r: 0.006524, serratus_r: 0.63849, rhomboid_r: -0.201833, deltoid_ant_r: 0.991479, deltoid_mid_r: 0.27,
      deltoid_post_r: -0.365056, pectoralis_r: -0.190836, latissimus_r: -0.448969, biceps_r: 0.929893, triceps_r: 0.730283,
      brachialis_r: 0.747101, wrist_flexor_r: -0.077388, wrist_extensor_r: 0.742089, pronator_r: -0.239897, supinator_r: 0.692284,
      erector_r: 0.555017, rectus_r: 0.071823, splenius_r: 0.297832}
    duration_s: 1.143172
    gain: 1.514391
    waypoints:
    - [0.003118, 0.998226]
    - [0.146, 0.730084]
    - [0.551705, 0.915623]
    - [0.8945, 0.708281]
  - weights: {trapezius_r: 0.217491, serratus_r: 0.386093, rhomboid_r: 0.966629, deltoid_ant_r: 0.68656, deltoid_mid_r: 0.233005,
      deltoid_post_r: -0.947374, pectoralis_r: 0.9284, latissimus_r: -0.632256, biceps_r: 0.574634, triceps_r: -0.75546, brachialis_r: -0.560016,
      wrist_flexor_r: 0.03275, wrist_extensor_r: -0.38387, pronator_r: 0.758408, supinator_r: -0.405199, erector_r: 0.93382,
      rectus_r: -0.679679, splenius_r: 0.145825}
    duration_s: 2.460256
    gain: 1.063821
    waypoints:
    - [0.026652, 0.551937]
    - [0.357286, 0.11624]
    - [0.608082, 0.365177]
    - [0.950698, 0.16345]
- name: tuned_3_right
  side: right
  stages:
  - weights: {deltoid_ant_l: 0.473, deltoid_mid_l: -0.053, deltoid_post_l: -0.793, pectoralis_l: -0.613, latissimus_l: -0.793,
      biceps_l: 0.713, triceps_l: 0.313, brachialis_l: 0.227, trapezius_r: -0.303158, serratus_r: 0.890717, rhomboid_r: 0.75002,
      deltoid_ant_r: 0.55056, deltoid_mid_r: 0.357523, deltoid_post_r: -0.836469, pectoralis_r: -0.931542, latissimus_r: 0.262972,
      biceps_r: 0.851044, triceps_r: -0.153558, brachialis_r: -0.188645, wrist_flexor_r: 0.529697, wrist_extensor_r: -0.010606,
      pronator_r: -0.003595, supinator_r: -0.535759, splenius_l: 0.2, erector_r: 0.000931, rectus_r: -0.175723, splenius_r: 0.030239}
    duration_s: 2.10271
    gain: 1.244396
    waypoints:
    - [0.27746, 0.986929]
    - [0.71429, 0.804899]
    - [0.846611, 0.781937]
    - [0.960234, 0.876271]
  - weights: {deltoid_ant_l: 0.387, deltoid_mid_l: 0.507, deltoid_post_l: -0.793, pectoralis_l: 0.747, latissimus_l: -0.793,
      biceps_l: -0.407, triceps_l: -0.66, brachialis_l: -0.227, trapezius_r: 0.319902, serratus_r: 0.015296, rhomboid_r: 0.26204,
      deltoid_ant_r: 0.501741, deltoid_mid_r: 0.459823, deltoid_post_r: -0.984488, pectoralis_r: 0.634888, latissimus_r: -0.798869,
      biceps_r: -0.593141, triceps_r: -0.097348, brachialis_r: -0.466963, wrist_flexor_r: 0.492524, wrist_extensor_r: 0.527161,
      pronator_r: -0.215234, supinator_r: 0.783117, erector_r: 0.244358, rectus_r: -0.206849, splenius_r: 0.31605}
    duration_s: 1.616233
    gain: 1.308385
    waypoints:
    - [0.035498, 0.558779]
    - [0.418662, 0.062169]
    - [0.786411, 0.986128]
    - [0.828026, 0.998554]
- name: tuned_4_right
  side: right
  stages:
  - weights: {trapezius_r: -0.389042, serratus_r: -0.210636, rhomboid_r: -0.531712, deltoid_ant_r: 0.498403, deltoid_mid_r: 0.148565,
      deltoid_post_r: -0.649672, pectoralis_r: -0.999732, latissimus_r: -0.851356, biceps_r: 0.726445, triceps_r: 0.282864,
      brachialis_r: 0.434147, wrist_flexor_r: 0.133879, wrist_extensor_r: -0.58136, pronator_r: -0.52124, supinator_r: -0.07344,
      erector_l: -0.2, rectus_l: 0.3, erector_r: -0.175475, rectus_r: -0.307226, splenius_r: 0.135202}
    duration_s: 1.326261
    gain: 1.462677
    waypoints:
    - [0.041998, 0.953816]
    - [0.242256, 0.955418]
    - [0.742464, 0.757652]
    - [0.921088, 0.617091]
  - weights: {trapezius_r: 0.306514, serratus_r: -0.21973, rhomboid_r: 0.082543, deltoid_ant_r: 0.32108, deltoid_mid_r: 0.539043,
      deltoid_post_r: -0.998507, pectoralis_r: 0.836192, latissimus_r: -0.511527, biceps_r: -0.593618, triceps_r: -0.838865,
      brachialis_r: -0.277684, wrist_flexor_r: -0.181085, wrist_extensor_r: 0.995628, pronator_r: 0.178283, supinator_r: 0.396755,
      erector_r: -0.40788, rectus_r: -0.172722, splenius_r: 0.106426}
    duration_s: 1.461655
    gain: 1.680849
    waypoints:
    - [0.00932, 0.686419]
    - [0.601125, 0.998185]
    - [0.669729, 0.689101]
    - [0.944904, 0.90409]
- name: tuned_5_left
  side: left
  stages:
  - weights: {trapezius_l: 0.568503, serratus_l: -0.444164, rhomboid_l: -0.957578, deltoid_ant_l: 0.773045, deltoid_mid_l: 0.608301,
      deltoid_post_l: -0.274872, pectoralis_l: -0.738273, latissimus_l: -0.994337, biceps_l: 0.999853, triceps_l: -0.826164,
      brachialis_l: 0.703442, wrist_flexor_l: 0.552835, wrist_extensor_l: -0.981172, pronator_l: 0.632173, supinator_l: -0.669111,
      erector_l: -0.215422, rectus_l: -0.615109, splenius_l: 0.092476}
    duration_s: 2.356525
    gain: 1.544388
    waypoints:
    - [0.523649, 0.934409]
    - [0.52428, 0.423932]
    - [0.561657, 0.420069]
    - [0.602942, 0.605621]
  - weights: {trapezius_l: 0.638499, serratus_l: -0.166478, rhomboid_l: 0.572885, deltoid_ant_l: 0.645639, deltoid_mid_l: 0.658639,
      deltoid_post_l: -0.584655, pectoralis_l: 0.706366, latissimus_l: -0.918738, biceps_l: -0.236426, triceps_l: -0.378802,
      brachialis_l: 0.930406, wrist_flexor_l: -0.586211, wrist_extensor_l: 0.028293, pronator_l: 0.578292, supinator_l: -0.11071,
      erector_l: -0.188413, rectus_l: 0.063131, splenius_l: -0.946278}
    duration_s: 2.220175
    gain: 1.027914
    waypoints:
    - [0.104913, 0.959103]
    - [0.558529, 0.619479]
    - [0.746007, -0.403295]
    - [0.931399, 0.722341]
- name: tuned_6_right
  side: right
  stages:
  - weights: {trapezius_r: -0.410782, serratus_r: 0.470757, rhomboid_r: -0.764424, deltoid_ant_r: 0.339444, deltoid_mid_r: 0.150711,
      deltoid_post_r: -0.206863, pectoralis_r: -0.998307, latissimus_r: -0.235608, biceps_r: 0.930778, triceps_r: 0.253634,
      brachialis_r: 0.98642, wrist_flexor_r: 0.314504, wrist_extensor_r: -0.454664, pronator_r: -0.418045, supinator_r: -0.256703,
      erector_r: 0.469346, rectus_r: 0.696112, splenius_r: -0.264665}
    duration_s: 2.178177
    gain: 1.791531
    waypoints:
    - [0.132482, 0.991408]
    - [0.192832, 0.968243]
    - [0.539321, 0.694554]
    - [0.897936, 0.314006]
  - weights: {trapezius_r: -0.337209, serratus_r: 0.720901, rhomboid_r: 0.185404, deltoid_ant_r: 0.119577, deltoid_mid_r: 0.842927,
      deltoid_post_r: -0.974685, pectoralis_r: 0.464737, latissimus_r: -0.653913, biceps_r: -0.715182, triceps_r: -0.707139,
      brachialis_r: 0.037752, wrist_flexor_r: 0.20127, wrist_extensor_r: -0.295039, pronator_r: 0.032188, supinator_r: -0.895219,
      erector_r: -0.008796, rectus_r: 0.235617, splenius_r: 0.298227}
    duration_s: 2.679891
    gain: 1.820333
    waypoints:
    - [0.150814, 0.248401]
    - [0.293551, 0.686341]
    - [0.425361, 0.896064]
    - [0.991547, 0.43576]
- name: tuned_7_right
  side: right
  stages:
  - weights: {deltoid_ant_l: 0.473, deltoid_mid_l: -0.053, deltoid_post_l: -0.793, pectoralis_l: -0.613, latissimus_l: -0.793,
      biceps_l: 0.713, triceps_l: 0.313, brachialis_l: 0.227, trapezius_r: -0.371069, serratus_r: 0.333506, rhomboid_r: -0.542029,
      deltoid_ant_r: 0.761738, deltoid_mid_r: 0.996469, deltoid_post_r: -0.674424, pectoralis_r: -0.985256, latissimus_r: -0.501473,
      biceps_r: 0.94066, triceps_r: 0.508285, brachialis_r: 0.079052, wrist_flexor_r: -0.613454, wrist_extensor_r: -0.474652,
      pronator_r: -0.493798, supinator_r: -0.446679, splenius_l: 0.2, erector_r: 0.883854, rectus_r: -0.200046, splenius_r: 0.577862}
    duration_s: 2.200848
    gain: 1.826837
    waypoints:
    - [0.003849, 0.934773]
    - [0.161311, 0.569837]
    - [0.569172, 0.511618]
    - [0.781806, 0.821888]
  - weights: {deltoid_ant_l: 0.387, deltoid_mid_l: 0.507, deltoid_post_l: -0.793, pectoralis_l: 0.747, latissimus_l: -0.793,
      biceps_l: -0.407, triceps_l: -0.66, brachialis_l: -0.227, trapezius_r: -0.45502, serratus_r: -0.003007, rhomboid_r: -0.486242,
      deltoid_ant_r: -0.788739, deltoid_mid_r: 0.452185, deltoid_post_r: -0.751117, pectoralis_r: 0.870747, latissimus_r: -0.588941,
      biceps_r: -0.329047, triceps_r: -0.558685, brachialis_r: -0.942914, wrist_flexor_r: 0.160972, wrist_extensor_r: 0.486803,
      pronator_r: 0.338508, supinator_r: 0.897546, erector_r: -0.178229, rectus_r: -0.510235, splenius_r: 0.325815}
    duration_s: 2.751139
    gain: 1.670959
    waypoints:
    - [0.058708, 0.703486]
    - [0.411482, 0.773484]
    - [0.651707, 0.395033]
    - [0.95617, 0.995887]
- name: tuned_8_left
  side: left
  stages:
  - weights: {trapezius_l: 0.939474, serratus_l: 0.964439, rhomboid_l: 0.42534, deltoid_ant_l: 0.866416, deltoid_mid_l: -0.810109,
      deltoid_post_l: -0.967974, pectoralis_l: -0.353977, latissimus_l: 0.552439, biceps_l: 0.682702, triceps_l: -0.780491,
      brachialis_l: 0.814867, wrist_flexor_l: 0.753233, wrist_extensor_l: 0.459286, pronator_l: 0.147225, supinator_l: -0.162194,
      erector_l: -0.903301, rectus_l: -0.721005, splenius_l: -0.117813, erector_r: -0.2, rectus_r: 0.3}
    duration_s: 2.046623
    gain: 1.17392
    waypoints:
    - [0.076199, 0.209397]
    - [0.192644, -0.016996]
    - [0.387999, 0.833415]
    - [0.798335, 0.841764]
  - weights: {trapezius_l: -0.906732, serratus_l: -0.533609, rhomboid_l: 0.782647, deltoid_ant_l: 0.936577, deltoid_mid_l: 0.658276,
      deltoid_post_l: 0.010413, pectoralis_l: 0.619722, latissimus_l: -0.041449, biceps_l: -0.642076, triceps_l: -0.080042,
      brachialis_l: 0.915975, wrist_flexor_l: -0.388055, wrist_extensor_l: 0.993463, pronator_l: -0.204095, supinator_l: -0.189337,
      erector_l: -0.065775, rectus_l: -0.900809, splenius_l: -0.393018}
    duration_s: 0.543964
    gain: 1.373584
    waypoints:
    - [0.001561, -0.574027]
    - [0.48493, 0.364679]
    - [0.810514, -0.376326]
    - [0.938306, 0.75063]
- name: tuned_9_right
  side: right
  stages:
  - weights: {trapezius_r: 0.4, serratus_r: 0.5, deltoid_ant_r: 0.592, deltoid_mid_r: 0.5, deltoid_post_r: -0.992, pectoralis_r: -0.767,
      latissimus_r: -0.992, biceps_r: 0.892, triceps_r: 0.392, brachialis_r: 0.283}
    duration_s: 1.381601
    gain: 0.919197
    waypoints:
    - [0.02, 0.98]
    - [0.3, 0.98]
    - [0.7, 0.98]
    - [0.98, 0.98]
  - weights: {trapezius_r: 0.3, deltoid_ant_r: 0.483, deltoid_mid_r: 0.633, deltoid_post_r: -0.992, pectoralis_r: 0.933, latissimus_r: -0.992,
      biceps_r: -0.508, triceps_r: -0.825, brachialis_r: -0.283}
    duration_s: 1.289495
    gain: 0.919197
    waypoints:
    - [0.02, 0.98]
    - [0.3, 0.98]
    - [0.7, 0.98]
    - [0.98, 0.98]

# A planar arm for fast learning tests (pymunk; it loads in DART too). x forward, z up; every
# revolute axis is along -y (a positive angle swings a hanging bone forward, +x toward +z) and
# every point lies in the x-z plane. A fixed torso (its frame at the shoulder, 1.4 m up), a shoulder
# hinge, upper arm (0.30 m), elbow hinge, forearm (0.26 m) and a hand welded to it. Ready pose:
# the arm hanging straight down (shoulder 0, elbow on its 0 stop), an equilibrium without tension.
# Six muscles, moment arms constant over the whole joint range: each cable wraps a cylinder (axis y)
# centred on the joint it crosses, reaching it through a via point and an insertion just outside
# the cylinder (8 % beyond its radius), so it stays wrapped and its moment arm is the radius:
# shoulder 3 cm, elbow 2.5 cm; the two biarticular ones (a biceps-like flexor, a triceps-like
# extensor) 3.6 cm at the shoulder, 2 cm at the elbow. Flexors wrap the front of the joint (the
# arc shrinks as it flexes), extensors the back; the points sit at 80/-85 deg (flexors) and
# 150/205 deg (extensors) about the joint, so the wrap never exceeds the 180 deg the short-way
# wrapping allows within the joint limits. The target zone (a sphere; its x-z disc in 2D) is in
# front of the shoulder, within the hand's 0.61 m reach.
name: planar_arm
gravity: [0.0, 0.0, -9.81]
task: {hands: [hand]}
target:
  zone_center: [0.40, 0.0, 1.15]
  zone_radius: 0.13
  mass: 0.2
  radius: 0.02
  height: 0.14
  base_size: [0.08, 0.08, 0.02]
bones:
  - name: torso
    parent: world
    joint: {type: weld, origin: [0.0, 0.0, 1.4]}
    mass: 10.0
    com: [-0.08, 0.0, -0.2]
    shape: {type: box, size: [0.16, 0.3, 0.5], center: [-0.08, 0.0, -0.2]}
    color: [150, 150, 160]
  - name: upper_arm
    parent: torso
    joint: {type: revolute, origin: [0.0, 0.0, 0.0], axis: [0.0, -1.0, 0.0], q0: 0.0, lower: -0.2, upper: 2.1,
            damping: 0.1, friction: 0.03}
    mass: 1.2
    com: [0.0, 0.0, -0.14]
    shape: {type: capsule, radius: 0.03, length: 0.22, axis: z, center: [0.0, 0.0, -0.15]}
  - name: forearm
    parent: upper_arm
    joint: {type: revolute, origin: [0.0, 0.0, -0.30], axis: [0.0, -1.0, 0.0], q0: 0.0, lower: 0.0, upper: 2.1,
            damping: 0.05, friction: 0.02}
    mass: 0.7
    com: [0.0, 0.0, -0.12]
    shape: {type: capsule, radius: 0.025, length: 0.2, axis: z, center: [0.0, 0.0, -0.13]}
  - name: hand
    parent: forearm
    joint: {type: weld, origin: [0.0, 0.0, -0.26]}
    mass: 0.3
    com: [0.0, 0.0, -0.05]
    shape: {type: box, size: [0.04, 0.03, 0.10], center: [0.0, 0.0, -0.05]}
    collide: true
    color: [230, 200, 180]
muscles:
  - name: shoulder_flexor
    path:
      - {bone: torso, at: [0.04, 0.0, 0.16]}
      - {bone: torso, at: [0.0056, 0.0, 0.0319]}
      - {wrap: {bone: upper_arm, type: cylinder, center: [0, 0.0, 0], radius: 0.03, axis: [0.0, 1.0, 0.0]}}
      - {bone: upper_arm, at: [0.0028, 0.0, -0.0323]}
  - name: shoulder_extensor
    path:
      - {bone: torso, at: [-0.1, 0.0, 0.1]}
      - {bone: torso, at: [-0.0281, 0.0, 0.0162]}
      - {wrap: {bone: upper_arm, type: cylinder, center: [0, 0.0, 0], radius: 0.03, axis: [0.0, 1.0, 0.0]}}
      - {bone: upper_arm, at: [-0.0294, 0.0, -0.0137]}
  - name: elbow_flexor
    path:
      - {bone: upper_arm, at: [0.03, 0.0, -0.12]}
      - {bone: upper_arm, at: [0.0047, 0.0, -0.2734]}
      - {wrap: {bone: forearm, type: cylinder, center: [0, 0.0, 0], radius: 0.025, axis: [0.0, 1.0, 0.0]}}
      - {bone: forearm, at: [0.0024, 0.0, -0.0269]}
  - name: elbow_extensor
    path:
      - {bone: upper_arm, at: [-0.03, 0.0, -0.12]}
      - {bone: upper_arm, at: [-0.0234, 0.0, -0.2865]}
      - {wrap: {bone: forearm, type: cylinder, center: [0, 0.0, 0], radius: 0.025, axis: [0.0, 1.0, 0.0]}}
      - {bone: forearm, at: [-0.0245, 0.0, -0.0114]}
  - name: biarticular_flexor
    path:
      - {bone: torso, at: [0.05, 0.0, 0.14]}
      - {bone: torso, at: [0.0068, 0.0, 0.0383]}
      - {wrap: {bone: upper_arm, type: cylinder, center: [0, 0.0, 0], radius: 0.036, axis: [0.0, 1.0, 0.0]}}
      - {bone: upper_arm, at: [0.0034, 0.0, -0.0387]}
      - {bone: upper_arm, at: [0.0038, 0.0, -0.2787]}
      - {wrap: {bone: forearm, type: cylinder, center: [0, 0.0, 0], radius: 0.02, axis: [0.0, 1.0, 0.0]}}
      - {bone: forearm, at: [0.0019, 0.0, -0.0215]}
  - name: biarticular_extensor
    path:
      - {bone: torso, at: [-0.12, 0.0, 0.06]}
      - {bone: torso, at: [-0.0337, 0.0, 0.0194]}
      - {wrap: {bone: upper_arm, type: cylinder, center: [0, 0.0, 0], radius: 0.036, axis: [0.0, 1.0, 0.0]}}
      - {bone: upper_arm, at: [-0.0352, 0.0, -0.0164]}
      - {bone: upper_arm, at: [-0.0187, 0.0, -0.2892]}
      - {wrap: {bone: forearm, type: cylinder, center: [0, 0.0, 0], radius: 0.02, axis: [0.0, 1.0, 0.0]}}
      - {bone: forearm, at: [-0.0196, 0.0, -0.0091]}


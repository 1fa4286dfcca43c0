# The anthropomimetic torso after the ECCERobot (Diamond & Holland 2014): 50 DOF, 36 muscles.
# x forward, y left, z up; a seated robot: the pelvis is welded 0.9 m above the floor.
# Spine: five vertebrae and the ribcage on ball joints whose springs (600 N m/rad, 8 N m s/rad,
# 0.2 N m Coulomb) stand in for foam discs: stiff enough to stay stable, too weak to carry the
# upper body's forward-lying centre of mass (it sags unless the back muscles are tensed).
# Shoulder girdle: clavicles on the ribcage, scapulae hung from the clavicles (sprung joints),
# held by trapezius, serratus and rhomboid; ball shoulders, hinge elbows, ball wrists, rigid hands.
# Left and right are mirror images (y -> -y). Collisions: pelvis, ribcage, arms and hands (and
# the target); parents/children never collide, nor pelvis and ribcage. Each humerus's capsule starts
# inside the ribcage and collides with it: the contact props the shoulders, and the posture's
# pretensions and the scripted reach rely on it (without it the head drifts twice as far,
# docs/decisions/torso-shoulder-contact.md).
# Ball joints' positions are rotation vectors (DART), their limits apply to each component.
name: torso
gravity: [0.0, 0.0, -9.81]
task: {head: head, hands: [hand_l, hand_r]}
no_collide:
- [pelvis, ribcage]
bones:
- name: pelvis
  parent: world
  joint: {type: weld, origin: [0.0, 0.0, 0.9]}
  mass: 10.0
  com: [0.0, 0.0, 0.0]
  shape: {type: box, size: [0.2, 0.3, 0.12]}
  collide: true
  color: [150, 150, 160]
- name: vert1
  parent: pelvis
  joint: {type: ball, origin: [-0.03, 0.0, 0.06], stiffness: 600.0, damping: 8.0, friction: 0.2, lower: -0.1, upper: 0.1}
  mass: 0.4
  com: [0.0, 0.0, 0.03]
  shape: {type: capsule, radius: 0.022, length: 0.03, center: [0.0, 0.0, 0.03]}
  color: [220, 210, 120]
- name: vert2
  parent: vert1
  joint: {type: ball, origin: [0.0, 0.0, 0.06], stiffness: 600.0, damping: 8.0, friction: 0.2, lower: -0.1, upper: 0.1}
  mass: 0.4
  com: [0.0, 0.0, 0.03]
  shape: {type: capsule, radius: 0.022, length: 0.03, center: [0.0, 0.0, 0.03]}
  color: [220, 210, 120]
- name: vert3
  parent: vert2
  joint: {type: ball, origin: [0.0, 0.0, 0.06], stiffness: 600.0, damping: 8.0, friction: 0.2, lower: -0.1, upper: 0.1}
  mass: 0.4
  com: [0.0, 0.0, 0.03]
  shape: {type: capsule, radius: 0.022, length: 0.03, center: [0.0, 0.0, 0.03]}
  color: [220, 210, 120]
- name: vert4
  parent: vert3
  joint: {type: ball, origin: [0.0, 0.0, 0.06], stiffness: 600.0, damping: 8.0, friction: 0.2, lower: -0.1, upper: 0.1}
  mass: 0.4
  com: [0.0, 0.0, 0.03]
  shape: {type: capsule, radius: 0.022, length: 0.03, center: [0.0, 0.0, 0.03]}
  color: [220, 210, 120]
- name: vert5
  parent: vert4
  joint: {type: ball, origin: [0.0, 0.0, 0.06], stiffness: 600.0, damping: 8.0, friction: 0.2, lower: -0.1, upper: 0.1}
  mass: 0.4
  com: [0.0, 0.0, 0.03]
  shape: {type: capsule, radius: 0.022, length: 0.03, center: [0.0, 0.0, 0.03]}
  color: [220, 210, 120]
- name: ribcage
  parent: vert5
  joint: {type: ball, origin: [0.0, 0.0, 0.06], stiffness: 600.0, damping: 8.0, friction: 0.2, lower: -0.1, upper: 0.1}
  mass: 12.0
  com: [0.06, 0.0, 0.14]
  shape: {type: box, size: [0.2, 0.3, 0.28], center: [0.07, 0.0, 0.14]}
  collide: true
  color: [200, 190, 170]
- name: neck
  parent: ribcage
  joint: {type: ball, origin: [0.0, 0.0, 0.3], stiffness: 40.0, damping: 1.0, friction: 0.05, lower: -0.3, upper: 0.3}
  mass: 0.8
  com: [0.0, 0.0, 0.05]
  shape: {type: capsule, radius: 0.03, length: 0.05, center: [0.0, 0.0, 0.05]}
  color: [220, 210, 120]
- name: head
  parent: neck
  joint: {type: ball, origin: [0.0, 0.0, 0.1], stiffness: 30.0, damping: 0.8, friction: 0.05, lower: -0.3, upper: 0.3}
  mass: 4.5
  com: [0.03, 0.0, 0.1]
  shape: {type: sphere, radius: 0.1, center: [0.03, 0.0, 0.1]}
  color: [230, 200, 180]
- name: clavicle_l
  parent: ribcage
  joint: {type: ball, origin: [0.12, 0.03, 0.26], stiffness: 25.0, damping: 0.5, friction: 0.05, lower: -0.3, upper: 0.3}
  mass: 0.2
  com: [-0.04, 0.075, 0.0]
  shape: {type: capsule, radius: 0.012, length: 0.12, axis: y, center: [-0.04, 0.075, 0.0]}
  color: [220, 210, 120]
- name: scapula_l
  parent: clavicle_l
  joint: {type: ball, origin: [-0.08, 0.15, 0.0], stiffness: 25.0, damping: 0.5, friction: 0.05, lower: -0.3, upper: 0.3}
  mass: 0.4
  com: [-0.06, -0.03, -0.07]
  shape: {type: box, size: [0.02, 0.1, 0.14], center: [-0.06, -0.03, -0.07]}
  color: [220, 210, 120]
- name: humerus_l
  parent: scapula_l
  joint: {type: ball, origin: [0.0, 0.02, -0.03], damping: 0.3, friction: 0.05, lower: -1.6, upper: 1.6}
  mass: 2.0
  com: [0.0, 0.0, -0.14]
  shape: {type: capsule, radius: 0.035, length: 0.2, center: [0.0, 0.0, -0.15]}
  collide: true
- name: forearm_l
  parent: humerus_l
  joint: {type: revolute, origin: [0.0, 0.0, -0.3], axis: [0.0, -1.0, 0.0], q0: 0.1, lower: 0.0, upper: 2.4, damping: 0.1, friction: 0.03}
  mass: 1.0
  com: [0.0, 0.0, -0.12]
  shape: {type: capsule, radius: 0.03, length: 0.18, center: [0.0, 0.0, -0.13]}
  collide: true
- name: hand_l
  parent: forearm_l
  joint: {type: ball, origin: [0.0, 0.0, -0.26], stiffness: 0.5, damping: 0.05, friction: 0.01, lower: -0.8, upper: 0.8}
  mass: 0.4
  com: [0.0, 0.0, -0.08]
  shape: {type: box, size: [0.08, 0.03, 0.16], center: [0.0, 0.0, -0.08]}
  collide: true
  color: [230, 200, 180]
- name: clavicle_r
  parent: ribcage
  joint: {type: ball, origin: [0.12, -0.03, 0.26], stiffness: 25.0, damping: 0.5, friction: 0.05, lower: -0.3, upper: 0.3}
  mass: 0.2
  com: [-0.04, -0.075, 0.0]
  shape: {type: capsule, radius: 0.012, length: 0.12, axis: y, center: [-0.04, -0.075, 0.0]}
  color: [220, 210, 120]
- name: scapula_r
  parent: clavicle_r
  joint: {type: ball, origin: [-0.08, -0.15, 0.0], stiffness: 25.0, damping: 0.5, friction: 0.05, lower: -0.3, upper: 0.3}
  mass: 0.4
  com: [-0.06, 0.03, -0.07]
  shape: {type: box, size: [0.02, 0.1, 0.14], center: [-0.06, 0.03, -0.07]}
  color: [220, 210, 120]
- name: humerus_r
  parent: scapula_r
  joint: {type: ball, origin: [0.0, -0.02, -0.03], damping: 0.3, friction: 0.05, lower: -1.6, upper: 1.6}
  mass: 2.0
  com: [0.0, 0.0, -0.14]
  shape: {type: capsule, radius: 0.035, length: 0.2, center: [0.0, 0.0, -0.15]}
  collide: true
- name: forearm_r
  parent: humerus_r
  joint: {type: revolute, origin: [0.0, 0.0, -0.3], axis: [0.0, -1.0, 0.0], q0: 0.1, lower: 0.0, upper: 2.4, damping: 0.1, friction: 0.03}
  mass: 1.0
  com: [0.0, 0.0, -0.12]
  shape: {type: capsule, radius: 0.03, length: 0.18, center: [0.0, 0.0, -0.13]}
  collide: true
- name: hand_r
  parent: forearm_r
  joint: {type: ball, origin: [0.0, 0.0, -0.26], stiffness: 0.5, damping: 0.05, friction: 0.01, lower: -0.8, upper: 0.8}
  mass: 0.4
  com: [0.0, 0.0, -0.08]
  shape: {type: box, size: [0.08, 0.03, 0.16], center: [0.0, 0.0, -0.08]}
  collide: true
  color: [230, 200, 180]
muscles:
- name: trapezius_l
  path:
  - {bone: neck, at: [-0.03, 0.01, 0.04]}
  - {bone: scapula_l, at: [-0.03, 0.0, 0.0]}
- name: serratus_l
  path:
  - {bone: ribcage, at: [0.1, 0.15, 0.1]}
  - {bone: ribcage, at: [-0.02, 0.155, 0.1]}
  - {bone: scapula_l, at: [-0.07, -0.07, -0.11]}
- name: rhomboid_l
  path:
  - {bone: ribcage, at: [-0.09, 0.01, 0.22]}
  - {bone: scapula_l, at: [-0.07, -0.07, -0.05]}
- name: deltoid_ant_l
  path:
  - {bone: clavicle_l, at: [0.0, 0.1, 0.01]}
  - {bone: humerus_l, at: [0.03, 0.01, -0.12]}
- name: deltoid_mid_l
  path:
  - {bone: scapula_l, at: [0.0, 0.05, 0.02]}
  - {wrap: {bone: scapula_l, type: sphere, center: [0.0, 0.02, -0.03], radius: 0.045}}
  - {bone: humerus_l, at: [0.0, 0.035, -0.13]}
- name: deltoid_post_l
  path:
  - {bone: scapula_l, at: [-0.06, 0.0, 0.0]}
  - {bone: humerus_l, at: [-0.03, 0.01, -0.12]}
- name: pectoralis_l
  path:
  - {bone: ribcage, at: [0.17, 0.04, 0.18]}
  - {bone: humerus_l, at: [0.02, -0.01, -0.07]}
- name: latissimus_l
  path:
  - {bone: pelvis, at: [-0.09, 0.08, 0.06]}
  - {bone: ribcage, at: [-0.1, 0.14, 0.06]}
  - {bone: humerus_l, at: [-0.01, -0.02, -0.07]}
- name: biceps_l
  path:
  - {bone: scapula_l, at: [0.03, 0.0, -0.02]}
  - {bone: humerus_l, at: [0.04, 0.0, -0.15]}
  - {wrap: {bone: humerus_l, type: cylinder, center: [0.0, 0.0, -0.3], radius: 0.02, axis: [0.0, 1.0, 0.0]}}
  - {bone: forearm_l, at: [0.02, 0.0, -0.05]}
- name: triceps_l
  path:
  - {bone: scapula_l, at: [-0.03, 0.0, -0.05]}
  - {bone: humerus_l, at: [-0.04, 0.0, -0.15]}
  - {wrap: {bone: humerus_l, type: cylinder, center: [0.0, 0.0, -0.3], radius: 0.025, axis: [0.0, 1.0, 0.0]}}
  - {bone: forearm_l, at: [-0.025, 0.0, 0.02]}
- name: brachialis_l
  path:
  - {bone: humerus_l, at: [0.03, 0.0, -0.18]}
  - {bone: forearm_l, at: [0.025, 0.0, -0.05]}
- name: wrist_flexor_l
  path:
  - {bone: forearm_l, at: [0.0, -0.025, -0.05]}
  - {wrap: {bone: forearm_l, type: cylinder, center: [0.0, 0.0, -0.26], radius: 0.02, axis: [1.0, 0.0, 0.0]}}
  - {bone: hand_l, at: [0.0, -0.02, -0.05]}
- name: wrist_extensor_l
  path:
  - {bone: forearm_l, at: [0.0, 0.025, -0.05]}
  - {wrap: {bone: forearm_l, type: cylinder, center: [0.0, 0.0, -0.26], radius: 0.02, axis: [1.0, 0.0, 0.0]}}
  - {bone: hand_l, at: [0.0, 0.02, -0.05]}
- name: pronator_l
  path:
  - {bone: forearm_l, at: [0.025, -0.02, -0.1]}
  - {bone: hand_l, at: [-0.03, -0.015, -0.01]}
- name: supinator_l
  path:
  - {bone: forearm_l, at: [0.025, 0.02, -0.1]}
  - {bone: hand_l, at: [-0.03, 0.015, -0.01]}
- name: trapezius_r
  path:
  - {bone: neck, at: [-0.03, -0.01, 0.04]}
  - {bone: scapula_r, at: [-0.03, -0.0, 0.0]}
- name: serratus_r
  path:
  - {bone: ribcage, at: [0.1, -0.15, 0.1]}
  - {bone: ribcage, at: [-0.02, -0.155, 0.1]}
  - {bone: scapula_r, at: [-0.07, 0.07, -0.11]}
- name: rhomboid_r
  path:
  - {bone: ribcage, at: [-0.09, -0.01, 0.22]}
  - {bone: scapula_r, at: [-0.07, 0.07, -0.05]}
- name: deltoid_ant_r
  path:
  - {bone: clavicle_r, at: [0.0, -0.1, 0.01]}
  - {bone: humerus_r, at: [0.03, -0.01, -0.12]}
- name: deltoid_mid_r
  path:
  - {bone: scapula_r, at: [0.0, -0.05, 0.02]}
  - {wrap: {bone: scapula_r, type: sphere, center: [0.0, -0.02, -0.03], radius: 0.045}}
  - {bone: humerus_r, at: [0.0, -0.035, -0.13]}
- name: deltoid_post_r
  path:
  - {bone: scapula_r, at: [-0.06, -0.0, 0.0]}
  - {bone: humerus_r, at: [-0.03, -0.01, -0.12]}
- name: pectoralis_r
  path:
  - {bone: ribcage, at: [0.17, -0.04, 0.18]}
  - {bone: humerus_r, at: [0.02, 0.01, -0.07]}
- name: latissimus_r
  path:
  - {bone: pelvis, at: [-0.09, -0.08, 0.06]}
  - {bone: ribcage, at: [-0.1, -0.14, 0.06]}
  - {bone: humerus_r, at: [-0.01, 0.02, -0.07]}
- name: biceps_r
  path:
  - {bone: scapula_r, at: [0.03, -0.0, -0.02]}
  - {bone: humerus_r, at: [0.04, -0.0, -0.15]}
  - {wrap: {bone: humerus_r, type: cylinder, center: [0.0, 0.0, -0.3], radius: 0.02, axis: [0.0, 1.0, 0.0]}}
  - {bone: forearm_r, at: [0.02, -0.0, -0.05]}
- name: triceps_r
  path:
  - {bone: scapula_r, at: [-0.03, -0.0, -0.05]}
  - {bone: humerus_r, at: [-0.04, -0.0, -0.15]}
  - {wrap: {bone: humerus_r, type: cylinder, center: [0.0, 0.0, -0.3], radius: 0.025, axis: [0.0, 1.0, 0.0]}}
  - {bone: forearm_r, at: [-0.025, -0.0, 0.02]}
- name: brachialis_r
  path:
  - {bone: humerus_r, at: [0.03, -0.0, -0.18]}
  - {bone: forearm_r, at: [0.025, -0.0, -0.05]}
- name: wrist_flexor_r
  path:
  - {bone: forearm_r, at: [0.0, 0.025, -0.05]}
  - {wrap: {bone: forearm_r, type: cylinder, center: [0.0, 0.0, -0.26], radius: 0.02, axis: [1.0, 0.0, 0.0]}}
  - {bone: hand_r, at: [0.0, 0.02, -0.05]}
- name: wrist_extensor_r
  path:
  - {bone: forearm_r, at: [0.0, -0.025, -0.05]}
  - {wrap: {bone: forearm_r, type: cylinder, center: [0.0, 0.0, -0.26], radius: 0.02, axis: [1.0, 0.0, 0.0]}}
  - {bone: hand_r, at: [0.0, -0.02, -0.05]}
- name: pronator_r
  path:
  - {bone: forearm_r, at: [0.025, 0.02, -0.1]}
  - {bone: hand_r, at: [-0.03, 0.015, -0.01]}
- name: supinator_r
  path:
  - {bone: forearm_r, at: [0.025, -0.02, -0.1]}
  - {bone: hand_r, at: [-0.03, -0.015, -0.01]}
- name: erector_l
  path:
  - {bone: pelvis, at: [-0.08, 0.04, 0.06]}
  - {bone: vert2, at: [-0.04, 0.04, 0.03]}
  - {bone: vert4, at: [-0.04, 0.04, 0.03]}
  - {bone: ribcage, at: [-0.07, 0.04, 0.12]}
- name: rectus_l
  path:
  - {bone: pelvis, at: [0.1, 0.05, 0.05]}
  - {bone: ribcage, at: [0.17, 0.05, 0.04]}
- name: splenius_l
  path:
  - {bone: ribcage, at: [-0.05, 0.03, 0.28]}
  - {bone: head, at: [-0.06, 0.03, 0.08]}
- name: erector_r
  path:
  - {bone: pelvis, at: [-0.08, -0.04, 0.06]}
  - {bone: vert2, at: [-0.04, -0.04, 0.03]}
  - {bone: vert4, at: [-0.04, -0.04, 0.03]}
  - {bone: ribcage, at: [-0.07, -0.04, 0.12]}
- name: rectus_r
  path:
  - {bone: pelvis, at: [0.1, -0.05, 0.05]}
  - {bone: ribcage, at: [0.17, -0.05, 0.04]}
- name: splenius_r
  path:
  - {bone: ribcage, at: [-0.05, -0.03, 0.28]}
  - {bone: head, at: [-0.06, -0.03, 0.08]}

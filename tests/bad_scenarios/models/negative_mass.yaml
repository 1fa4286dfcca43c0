# One elbow and one muscle: an upper arm fixed to the world (its frame at the shoulder), a forearm
# (with the hand's mass lumped in) on a hinge whose positive angle lifts it, and one flexor.
# Every revolute axis is along ±y and every point in the x-z plane, so the pymunk backend
# simulates the very same file in 2D.
name: forearm
gravity: [0.0, 0.0, -9.81]
bones:
  - name: upper_arm
    parent: world
    joint: {type: weld, origin: [0.0, 0.0, 1.0]}
    mass: 2.0
    com: [0.0, 0.0, -0.15]
    shape: {type: capsule, radius: 0.04, length: 0.22, axis: z, center: [0.0, 0.0, -0.15]}
  - name: forearm
    parent: upper_arm
    joint:
      type: revolute
      origin: [0.0, 0.0, -0.30]
      axis: [0.0, -1.0, 0.0]   # positive angle turns the forearm from +x toward +z: flexion
      q0: -1.3
      lower: -1.3
      upper: 2.3
      damping: 0.05            # N m s/rad
      friction: 0.02           # N m, Coulomb
    mass: -1.0
    com: [0.13, 0.0, 0.0]
    shape: {type: capsule, radius: 0.03, length: 0.24, axis: x, center: [0.14, 0.0, 0.0]}
muscles:
  - name: flexor
    path:
      - {bone: upper_arm, at: [0.035, 0.0, -0.06]}   # origin, in front of the humerus
      - {bone: upper_arm, at: [0.045, 0.0, -0.24]}   # via point: a pulley above the elbow
      - {bone: forearm, at: [0.04, 0.0, 0.02]}       # insertion, 4 cm down the forearm

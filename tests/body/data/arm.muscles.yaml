# The arm of arm.urdf with two muscles on its links (body/urdf.py documents the format), for
# tests/body/test_urdf.py: a biceps over the shoulder and the elbow through a via point, and a
# triceps over the elbow wrapping a sphere about it once the elbow bends.
urdf: arm.urdf
collide: [upper_arm, hand]
no_collide: [[base, hand]]
task: {hands: [hand]}
muscles:
  - name: biceps
    path:
      - {bone: base, at: [0.06, -0.03, 0.05]}
      - {bone: upper_arm, at: [-0.03, 0.0, -0.12]}
      - {bone: forearm, at: [-0.025, 0.0, -0.06]}
  - name: triceps
    path:
      - {bone: upper_arm, at: [0.05, 0.0, -0.22]}
      - {wrap: {bone: upper_arm, type: sphere, center: [0.0, 0.0, -0.3], radius: 0.04}}
      - {bone: forearm, at: [0.05, 0.0, -0.08]}

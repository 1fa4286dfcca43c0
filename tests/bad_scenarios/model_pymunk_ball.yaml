# expect: bones[1].joint.type: the pymunk engine is planar
# file: ball_joint.yaml
name: bad
step: 0.003
duration: 0.3
body:
  engine: pymunk
  model: models/ball_joint.yaml

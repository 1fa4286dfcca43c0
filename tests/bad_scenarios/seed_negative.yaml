# expect: seed: expected greater than or equal to 0
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
seed: -4

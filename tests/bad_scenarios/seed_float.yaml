# expect: seed: expected a valid integer
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
seed: 1.5

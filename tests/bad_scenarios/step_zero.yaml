# expect: step: expected greater than 0
name: bad
step: 0
duration: 0.3
body:
  engine: dart
  model: forearm

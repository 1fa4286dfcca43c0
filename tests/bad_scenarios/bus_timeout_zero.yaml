# expect: bus.timeout_s: expected greater than 0
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
bus:
  timeout_s: 0

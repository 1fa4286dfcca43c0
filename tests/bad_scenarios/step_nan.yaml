# expect: step: expected
name: bad
step: .nan
duration: 0.3
body:
  engine: dart
  model: forearm

# expect: duration: expected
name: bad
step: 0.003
duration: .inf
body:
  engine: dart
  model: forearm

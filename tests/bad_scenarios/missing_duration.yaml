# expect: duration: required field is missing
name: bad
step: 0.003
body:
  engine: dart
  model: forearm

# expect: step: expected a valid number
name: bad
step: [1, 2]
duration: 0.3
body:
  engine: dart
  model: forearm

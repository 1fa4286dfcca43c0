# expect: name: expected
name: has spaces
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm

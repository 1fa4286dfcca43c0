# expect: colour: unknown key
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
colour: red

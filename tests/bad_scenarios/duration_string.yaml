# expect: duration: expected a valid number
name: bad
step: 0.003
duration: 'soon'
body:
  engine: dart
  model: forearm

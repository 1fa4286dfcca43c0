# expect: bus.endpoint: expected a zenoh endpoint
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
bus:
  endpoint: 'localhost'

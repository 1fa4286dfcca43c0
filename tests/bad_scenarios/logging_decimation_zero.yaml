# expect: logging.decimation: expected greater than or equal to 1
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
logging:
  decimation: 0

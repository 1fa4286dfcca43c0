# expect: drive.supply_V: expected greater than 0
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
drive:
  supply_V: -12

# expect: muscles.connections[0]: expected 'element.variable -> element.variable'
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
muscles:
  connections: ['motor.omega to gearbox.omega_m']

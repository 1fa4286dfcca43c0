# expect: muscles.connections[0]: expected an output of DCMotor
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
muscles:
  connections: ['motor.speed -> gearbox.omega_m']

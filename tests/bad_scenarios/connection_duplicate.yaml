# expect: muscles.connections[
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
muscles:
  connections: ['drive.voltage -> motor.V', 'drive.voltage -> motor.V']

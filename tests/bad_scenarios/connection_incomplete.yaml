# expect: muscles.connections: expected a connection into
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
muscles:
  connections: ['cable.T -> body.tension']

# expect: body.engine: expected 'dart' or 'pymunk'
name: bad
step: 0.003
duration: 0.3
body:
  engine: bullet
  model: forearm

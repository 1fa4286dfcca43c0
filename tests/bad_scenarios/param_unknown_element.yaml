# expect: muscles.parameters.spring: expected an element of the chain
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
muscles:
  parameters:
    spring: {k: 900}

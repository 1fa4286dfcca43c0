# expect: muscles.parameters.cable.stiffness: expected a parameter of ElasticCable
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
muscles:
  parameters:
    cable: {stiffness: 900}

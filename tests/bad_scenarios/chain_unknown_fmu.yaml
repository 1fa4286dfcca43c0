# expect: muscles.chain.motor: expected one of the FMU models
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
muscles:
  chain: {motor: Servo, gearbox: Gearbox, cable: ElasticCable}

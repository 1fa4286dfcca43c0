# expect: muscles.chain.motor: expected a usable co-simulation FMU: FMU file
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
muscles:
  chain: {motor: models/not_an_fmu.fmu, gearbox: Gearbox, cable: ElasticCable}

# expect: muscles.chain.motor: expected an FMU file, got 'vendor/NoSuchMotor.fmu' (not found)
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
muscles:
  chain: {motor: vendor/NoSuchMotor.fmu, gearbox: Gearbox, cable: ElasticCable}

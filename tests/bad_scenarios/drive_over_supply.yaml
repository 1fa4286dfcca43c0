# expect: drive.waveforms.flexor.V[1]: expected |V| <= supply_V
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
drive:
  supply_V: 12
  waveforms:
    flexor: {t: [0, 1], V: [0, 24]}

# expect: drive.waveforms.flexor: expected strictly increasing times
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
drive:
  waveforms:
    flexor: {t: [0, 2, 1], V: [0, 1, 2]}

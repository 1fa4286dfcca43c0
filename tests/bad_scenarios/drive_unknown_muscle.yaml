# expect: drive.waveforms.biceps: expected a muscle
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
drive:
  waveforms:
    biceps: {t: [0], V: [1]}

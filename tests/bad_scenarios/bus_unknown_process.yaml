# expect: bus.processes[0]: expected
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
bus:
  processes: [learner]

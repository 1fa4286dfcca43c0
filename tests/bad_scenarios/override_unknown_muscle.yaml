# expect: muscles.overrides.deltoid: expected a muscle
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: forearm
muscles:
  overrides:
    deltoid: {cable: {k: 900}}

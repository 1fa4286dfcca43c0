# expect: bones[1].mass: expected greater than or equal to 0
# file: negative_mass.yaml
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: models/negative_mass.yaml

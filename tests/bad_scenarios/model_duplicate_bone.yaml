# expect: bones[1].name: duplicate bone name
# file: duplicate_bone.yaml
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: models/duplicate_bone.yaml

# expect: muscles[0].path[1].bone: expected one of the bones
# file: muscle_on_missing_bone.yaml
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: models/muscle_on_missing_bone.yaml

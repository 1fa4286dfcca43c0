# expect: body.model: expected an existing model file
name: bad
step: 0.003
duration: 0.3
body:
  engine: dart
  model: no_such_model.yaml

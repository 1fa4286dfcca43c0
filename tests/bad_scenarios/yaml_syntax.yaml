# expect: expected valid YAML
name: [unclosed
step: 0.003

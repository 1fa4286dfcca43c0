# expect: expected a YAML mapping at the top level, got list
- name: bad
- step: 0.003

# expect: expected valid YAML
name: bad
	step: 0.003

# expect: expected a YAML mapping at the top level, got str
just a sentence

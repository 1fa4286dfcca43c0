# expect: body: required field is missing
name: bad
duration: 1.0

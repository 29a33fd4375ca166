base: base.yaml
parameters:
  - {values: [1]}

base: base.yaml
parameters:
  - {key: gnss.noise_scale, draw: {distribution: uniform, min: 1, count: 2}}

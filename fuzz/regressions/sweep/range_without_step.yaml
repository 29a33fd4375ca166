base: base.yaml
parameters:
  - {key: gnss.noise_scale, range: {start: 0, stop: 1}}

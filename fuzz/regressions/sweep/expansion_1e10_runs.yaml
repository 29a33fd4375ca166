base: base.yaml
repetitions: 100000
parameters:
  - {key: route.start_x_m, range: {start: 0, stop: 99999, step: 1}}

name: smoke
base: base.yaml
seed: 100
repetitions: 2
set:
  duration_sec: 20
  output: {plots: false, write_gnss: false, write_truth: false}
parameters:
  - key: gnss.clas.shared_fraction
    values: [0.0, 0.9]
  - key: route.speed_mps
    range: {start: 2.0, stop: 4.0, step: 2.0}
metrics:
  - truth.proposed.heading_deg.rms

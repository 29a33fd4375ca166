# A small sweep used by CI: 2 shared fractions x 2 speeds x 2 seeds = 8 short runs.
name: smoke
base: ../figure8.yaml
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
  - truth.clas_only.heading_deg.rms
  - truth.proposed.heading_deg.rms
  - truth.proposed.articulation_deg.rms
  - truth.proposed.east_m.rms
  - truth.proposed.north_m.rms

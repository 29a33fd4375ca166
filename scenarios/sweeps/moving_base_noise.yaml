# How good must the moving-base baselines be? Proposed heading/articulation against truth as the
# fixed-baseline noise goes from 1 mm to the 5 mm default, static and figure-8, 4 seeds each.
name: moving_base_noise
base: ../figure8.yaml
seed: 2024
repetitions: 4
set:
  duration_sec: 300
  output: {plots: false, write_gnss: false, write_truth: false, write_estimates: false}
parameters:
  - key: route.kind
    values: [static, figure8]
  - key: gnss.moving_base.fixed_sigma_h_m
    values: [0.001, 0.002, 0.0035, 0.005]
metrics:
  - truth.clas_only.heading_deg.std
  - truth.proposed.heading_deg.std
  - truth.clas_only.heading_deg.rms
  - truth.proposed.heading_deg.rms
  - truth.clas_only.articulation_deg.rms
  - truth.proposed.articulation_deg.rms
  - ref.proposed.heading_deg.rms

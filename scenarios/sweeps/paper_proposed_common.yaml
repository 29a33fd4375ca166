# Which assumption moves the kinematic *Proposed* positions (Table 2: E/N/U 1.77 / 1.25 / 2.94 cm
# against Only CLAS 2.89 / 3.63 / 2.86)? Proposed averages the four antennas' independent CLAS
# errors (the baselines fix the shape) but keeps the common part, so its E/N are set by the
# common sigma while moving; Only CLAS E/N also carry the heading error x lever arm. 8 seeds each.
name: paper_proposed_common
base: ../figure8.yaml
seed: 15
repetitions: 8
set:
  output: {plots: false, write_gnss: false, write_truth: false, write_estimates: false}
parameters:
  - key: gnss.clas.moving_common_factor_h
    values: [0.25, 0.5, 0.75, 1.0]
metrics:
  - truth.clas_only.east_m.rms
  - truth.clas_only.north_m.rms
  - truth.proposed.east_m.rms
  - truth.proposed.north_m.rms
  - truth.clas_only.heading_deg.rms

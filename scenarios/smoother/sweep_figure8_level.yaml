# sweep_figure8.yaml with the smoothers told that the site is level (the figure-8 is driven on
# flat ground): estimator.smoother.level_ground_sigma_mps 0.002 holds the mean antenna height.
# Run: nice -n 10 adtbench sweep scenarios/smoother/sweep_figure8_level.yaml --out results/smoother_sweep_figure8_level --jobs 2
name: smoother_sweep_figure8_level
base: figure8.yaml
seed: 1800
repetitions: 20
set:
  duration_sec: 600   # the paper's 10-minute test
  output: {plots: false, write_gnss: false, write_truth: false, write_estimates: false}
  estimator: {smoother: {level_ground_sigma_mps: 0.002}}
metrics:
  - truth.clas_only.heading_deg.rms
  - truth.clas_only.articulation_deg.rms
  - truth.clas_only.east_m.rms
  - truth.clas_only.north_m.rms
  - truth.clas_only.up_m.rms
  - truth.clas_only.heading_nees.mean
  - truth.clas_only.heading_nees.inside_95_pct
  - truth.clas_only.articulation_nees.mean
  - truth.clas_only.articulation_nees.inside_95_pct
  - truth.clas_only.control_point_nees.mean
  - truth.clas_only.control_point_nees.inside_95_pct
  - truth.proposed.heading_deg.rms
  - truth.proposed.articulation_deg.rms
  - truth.proposed.east_m.rms
  - truth.proposed.north_m.rms
  - truth.proposed.up_m.rms
  - truth.proposed.heading_nees.mean
  - truth.proposed.heading_nees.inside_95_pct
  - truth.proposed.articulation_nees.mean
  - truth.proposed.articulation_nees.inside_95_pct
  - truth.proposed.control_point_nees.mean
  - truth.proposed.control_point_nees.inside_95_pct
  - truth.smoother_fixed_lag.heading_deg.rms
  - truth.smoother_fixed_lag.articulation_deg.rms
  - truth.smoother_fixed_lag.east_m.rms
  - truth.smoother_fixed_lag.north_m.rms
  - truth.smoother_fixed_lag.up_m.rms
  - truth.smoother_fixed_lag.heading_nees.mean
  - truth.smoother_fixed_lag.heading_nees.inside_95_pct
  - truth.smoother_fixed_lag.articulation_nees.mean
  - truth.smoother_fixed_lag.articulation_nees.inside_95_pct
  - truth.smoother_fixed_lag.control_point_nees.mean
  - truth.smoother_fixed_lag.control_point_nees.inside_95_pct
  - truth.smoother_batch.heading_deg.rms
  - truth.smoother_batch.articulation_deg.rms
  - truth.smoother_batch.east_m.rms
  - truth.smoother_batch.north_m.rms
  - truth.smoother_batch.up_m.rms
  - truth.smoother_batch.heading_nees.mean
  - truth.smoother_batch.heading_nees.inside_95_pct
  - truth.smoother_batch.articulation_nees.mean
  - truth.smoother_batch.articulation_nees.inside_95_pct
  - truth.smoother_batch.control_point_nees.mean
  - truth.smoother_batch.control_point_nees.inside_95_pct

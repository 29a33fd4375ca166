# The smoothers on the paper's static test (copy of ../static.yaml plus the methods).
name: smoother_static
description: "static with smoother_fixed_lag and smoother_batch beside clas_only and proposed"
seed: 1
route:
  kind: static
  heading_deg: 30
gnss:
  # Same calibration to the paper's Only CLAS column as scenarios/figure8.yaml.
  clas:
    correlated_sigma_v_m: 0.038
    environment: custom
    status:
      float_episode_rate_per_hour: 0
      acquire_single_sec: 0
      ttff_min_sec: 0
      ttff_mean_extra_sec: 0
  moving_base:
    status: {ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  rtk:
    status: {acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
duration_sec: 300
output:
  table: static
estimator:
  methods:
    - {name: clas_only, use_clas: true}
    - {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}
    - {name: smoother_fixed_lag, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber}
    - {name: smoother_batch, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber}

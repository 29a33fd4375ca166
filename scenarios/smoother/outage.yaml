# A 30 s outage of every GNSS output (CLAS of all four antennas and the six baselines) while
# driving the figure-8, 120-150 s: the per-epoch methods have no position; the smoothers bridge
# it with the motion prior (the batch also with the measurements after it).
name: smoother_outage
description: "30 s dropout of all GNSS outputs while driving, 120-150 s"
seed: 1
route:
  kind: figure8
  speed_mps: 2.78
  figure8_lobe_radius_m: 20
gnss:
  # Calibration to the paper's *Only CLAS* column (allowed: that column measures raw CLAS errors;
  # the Proposed column is a prediction). See "Calibration" in scenarios/README.md.
  clas:
    correlated_sigma_v_m: 0.038   # paper's CLAS Up (2.9 cm std static) is ~2x better than the spec
    environment: custom           # open sky without random float episodes: the paper's Only CLAS
    status:                       # heading RMS (0.936 deg) leaves no room for them
      float_episode_rate_per_hour: 0
      acquire_single_sec: 0       # receivers converged before the test started
      ttff_min_sec: 0
      ttff_mean_extra_sec: 0
  moving_base:
    status: {ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  rtk:
    status: {acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  faults:
    scheduled:
      - {kind: dropout, target: all, start_sec: 120, duration_sec: 30}
duration_sec: 240
output:
  table: kinematic
  plots: false
estimator:
  methods:
    - {name: clas_only, use_clas: true}
    - {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}
    - {name: smoother_fixed_lag, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber}
    - {name: smoother_batch, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber}

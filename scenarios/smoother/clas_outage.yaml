# A 30 s outage of the CLAS output of all four antennas while driving the figure-8 (120-150 s),
# the moving-base baselines still fixed. No fault kind drops CLAS alone, so clas_outage.py runs
# this scenario, blanks the CLAS columns of gnss.csv and runs `adtbench estimate` on the result
# against the run's truth. The per-epoch methods have no position then; the smoothers bridge
# it with the articulated kinematics (non-holonomic axles, the baselines holding the geometry).
name: smoother_clas_outage
description: "figure8, 240 s; the CLAS outage is cut into gnss.csv by clas_outage.py (baselines kept)"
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

# A 3 cm wrong fix on pair 1-2 held for 5 minutes (60-360 s) on the figure-8: the smoothers'
# Huber kernel on the moving-base blocks down-weights it (verdict down_weighted; detection in
# faults.json) and the angles should stay at the clean noise floor.
name: smoother_wrong_fix_held
description: "3 cm wrong fix on pair 1-2 held 5 minutes, 60-360 s"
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
      - {kind: pair_wrong_fix, target: "1-2", start_sec: 60, duration_sec: 300, offset_W_m: [0, 0.03, 0]}
duration_sec: 420
output:
  table: kinematic
  plots: false
estimator:
  methods:
    - {name: clas_only, use_clas: true}
    - {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}
    - {name: smoother_fixed_lag, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber}
    - {name: smoother_batch, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber}

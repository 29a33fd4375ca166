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
    correlated_sigma_h_m: 0.0240     # common + independent, RMS of E and N (static)
    north_east_ratio: 1.24         # paper N / E: static 2.28 / 1.78, kinematic 3.63 / 2.89 cm
    shared_fraction: 0.977           # per-antenna part -> static Only CLAS heading std 0.112 deg
    common_tau_h_sec: 30        # a 5-minute std of ~0.87 sigma: static E/N give the spec sigma
    correlated_sigma_v_m: 0.033     # paper's CLAS Up (2.9 cm std static) is ~2x better than the spec
    common_tau_v_sec: 30
    multipath_scale: [1, 1, 2.15, 2.15]  # rear antennas near the dump body: static articulation 0.183 deg
    moving_common_factor_h: 1.0   # kinematic E/N RMS 2.89 / 3.63 cm: no growth of the common part
    moving_common_factor_v: 0.83   # kinematic Up RMS 2.86 cm is below the sigma the static Up std implies
    moving_independent_factor_h: 8.6  # kinematic Only CLAS heading RMS 0.936 deg
    moving_independent_factor_v: 1.0 # no vertical growth of the per-antenna part either (assumption)
    environment: custom           # open sky without random float episodes: the paper's Only CLAS
    status:                       # heading RMS (0.936 deg) leaves no room for them
      float_episode_rate_per_hour: 0
      acquire_single_sec: 0       # receivers converged before the test started
      ttff_min_sec: 0
      ttff_mean_extra_sec: 0
  moving_base:
    status: {ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  rtk:
    sigma_h_m: 0.00425               # mm level: static RTK-GNSS E/N/U std 1.45 / 3.08 / 5.66 mm
    north_east_ratio: 2.17
    sigma_v_m: 0.0110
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
    - {name: proposed_robust, use_clas: true, use_moving_base: true, use_baseline_length: true, fault_search: true, use_hinge: true}
    - {name: smoother_fixed_lag_robust, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber, fault_search: true}
    - {name: smoother_batch_robust, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber, fault_search: true}

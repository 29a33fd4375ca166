# A wrong moving-base fix (one L1 cycle) on the front pair 1-2, 40-70 s
# Closed loop: the route follower steers on `proposed`'s estimate (scenarios/README.md, "Closed
# loop"). Receivers converged at t = 0 (as ../figure8.yaml), so open and closed loop start alike.
# `adtbench study ambiguity --closed-loop --scenarios scenarios/closed_loop` drives every defence.
name: wrong_fix_pair_12
description: "Wrong fix (1 cycle) on pair 1-2, 40-70 s, closed loop on proposed"
seed: 701
duration_sec: 120
route:
  kind: figure8
  speed_mps: 2.78
  figure8_lobe_radius_m: 20
control:
  feedback: proposed
output:
  table: kinematic
  plots: true
estimator:
  methods:
    - {name: clas_only, use_clas: true}
    - {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}
    - {name: rtk_reference, use_rtk: true, use_moving_base: true, use_baseline_length: true}
    - {name: proposed_robust, use_clas: true, use_moving_base: true, use_baseline_length: true, fault_search: true, use_hinge: true}
gnss:
  clas:
    correlated_sigma_v_m: 0.038
    environment: custom
    status: {float_episode_rate_per_hour: 0, acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  moving_base:
    status: {ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  rtk:
    status: {acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  faults:
    scheduled:
      - {kind: pair_wrong_fix, target: "1-2", start_sec: 40, duration_sec: 30, cycles: 1}

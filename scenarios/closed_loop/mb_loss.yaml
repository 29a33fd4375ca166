# Every moving-base pair lost for 20 s, 40-60 s: the robust method falls back to CLAS only
# Closed loop: the route follower steers on `proposed_robust`'s estimate (scenarios/README.md, "Closed
# loop"). Receivers converged at t = 0 (as ../figure8.yaml), so open and closed loop start alike.
# `adtbench study ambiguity --closed-loop --scenarios scenarios/closed_loop` drives every defence.
name: mb_loss
description: "All moving-base pairs lost 40-60 s, closed loop on proposed_robust"
seed: 710
duration_sec: 120
route:
  kind: figure8
  speed_mps: 2.78
  figure8_lobe_radius_m: 20
control:
  feedback: proposed_robust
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
      - {kind: dropout, target: "1-2", start_sec: 40, duration_sec: 20}
      - {kind: dropout, target: "1-3", start_sec: 40, duration_sec: 20}
      - {kind: dropout, target: "1-4", start_sec: 40, duration_sec: 20}
      - {kind: dropout, target: "2-3", start_sec: 40, duration_sec: 20}
      - {kind: dropout, target: "2-4", start_sec: 40, duration_sec: 20}
      - {kind: dropout, target: "3-4", start_sec: 40, duration_sec: 20}

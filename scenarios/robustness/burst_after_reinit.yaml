# Loss of sky at 40 s and 80 s (4 s each); fix events in the 10 s after re-initialisation are wrong with probability 0.5
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/burst_after_reinit.yaml`; `adtbench study ambiguity` runs them all with
# every defence configuration. Faults start at 60 s, after CLAS first fix (TTFF p95 51 s).
name: burst_after_reinit
description: "Loss of sky at 40 s and 80 s (4 s each); fix events in the 10 s after re-initialisation are wrong with probability 0.5"
seed: 708
duration_sec: 120
route:
  kind: figure8
  speed_mps: 2.78
  figure8_lobe_radius_m: 20
output:
  table: kinematic
  plots: false
estimator:
  methods:
    - {name: clas_only, use_clas: true}
    - {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}
    - {name: rtk_reference, use_rtk: true, use_moving_base: true, use_baseline_length: true}
    - {name: proposed_robust, use_clas: true, use_moving_base: true, use_baseline_length: true, fault_search: true, use_hinge: true}
gnss:
  faults:
    burst_window_sec: 10
    burst_wrong_fix_probability: 0.5
    wrong_fix_mean_duration_sec: 15
    outages:
      - {start_sec: 40, duration_sec: 4}
      - {start_sec: 80, duration_sec: 4}

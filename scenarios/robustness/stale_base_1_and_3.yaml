# Stale base while turning: antenna 1 as base (pairs 1-2, 1-3, 1-4) 0.2 s old at 60-70 s, antenna 3 (pair 3-4) 0.4 s old at 90-100 s; fix with age reported
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/stale_base_1_and_3.yaml`; `adtbench study ambiguity` runs every file here with
# every defence configuration. Faults start after CLAS first fix (TTFF p95 51 s).
name: stale_base_1_and_3
description: "Stale base while turning: antenna 1 as base (pairs 1-2, 1-3, 1-4) 0.2 s old at 60-70 s, antenna 3 (pair 3-4) 0.4 s old at 90-100 s; fix with age reported"
seed: 712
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
    scheduled:
      - {kind: stale_base, target: "1", start_sec: 60, duration_sec: 10, age_sec: 0.2}
      - {kind: stale_base, target: "3", start_sec: 90, duration_sec: 10, age_sec: 0.4}

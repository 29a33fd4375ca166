# Stale base as in stale_base_1_and_3, but the receiver does not report the base age (age_sec NaN)
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/stale_base_unreported.yaml`; `adtbench study ambiguity` runs every file here with
# every defence configuration. Faults start after CLAS first fix (TTFF p95 51 s).
name: stale_base_unreported
description: "Stale base as in stale_base_1_and_3, but the receiver does not report the base age (age_sec NaN)"
seed: 713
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
    mb_reports_age: false
    scheduled:
      - {kind: stale_base, target: "1", start_sec: 60, duration_sec: 10, age_sec: 0.2}
      - {kind: stale_base, target: "3", start_sec: 90, duration_sec: 10, age_sec: 0.4}

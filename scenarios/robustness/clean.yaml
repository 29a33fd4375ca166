# No injected fault: false rejections and the accuracy cost of each defence
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/clean.yaml`; `adtbench study ambiguity` runs them all with
# every defence configuration. Faults start at 60 s, after CLAS first fix (TTFF p95 51 s).
name: clean
description: "No injected fault: false rejections and the accuracy cost of each defence"
seed: 700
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

# A single wrong moving-base fix (one L1 cycle) on the cross pair 1-3, 60-90 s
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/wrong_fix_pair_13.yaml`; `adtbench study ambiguity` runs them all with
# every defence configuration. Faults start at 60 s, after CLAS first fix (TTFF p95 51 s).
name: wrong_fix_pair_13
description: "A single wrong moving-base fix (one L1 cycle) on the cross pair 1-3, 60-90 s"
seed: 703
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
      - {kind: wrong_fix_baseline, target: "1-3", start_sec: 60, duration_sec: 30, cycles: 1}

# A wrong CLAS fix of one L1 wavelength on antenna 3, 60-90 s (horizontal, east)
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/wrong_fix_clas_3.yaml`; `adtbench study ambiguity` runs them all with
# every defence configuration. Faults start at 60 s, after CLAS first fix (TTFF p95 51 s).
name: wrong_fix_clas_3
description: "A wrong CLAS fix of one L1 wavelength on antenna 3, 60-90 s (horizontal, east)"
seed: 704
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
      - {kind: wrong_fix_clas, target: "3", start_sec: 60, duration_sec: 30, cycles: 1, direction_W: [1, 0, 0]}

# A small vertical wrong fix: 3 cm up on pair 1-2, held as fix for 5 minutes (fix-and-hold), 60-360 s
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/small_vertical_wrong_fix_held.yaml`; `adtbench study ambiguity` runs every file here with
# every defence configuration. Faults start after CLAS first fix (TTFF p95 51 s).
name: small_vertical_wrong_fix_held
description: "A small vertical wrong fix: 3 cm up on pair 1-2, held as fix for 5 minutes (fix-and-hold), 60-360 s"
seed: 714
duration_sec: 420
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
      - {kind: pair_wrong_fix, target: "1-2", start_sec: 60, duration_sec: 300, offset_W_m: [0, 0, 0.03]}

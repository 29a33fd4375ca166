# Wrong CLAS fixes on antennas 1 and 4 at once, 60-90 s (one and two L1 cycles)
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/wrong_fix_clas_two.yaml`; `adtbench study ambiguity` runs them all with
# every defence configuration. Faults start at 60 s, after CLAS first fix (TTFF p95 51 s).
name: wrong_fix_clas_two
description: "Wrong CLAS fixes on antennas 1 and 4 at once, 60-90 s (one and two L1 cycles)"
seed: 706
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
      - {kind: wrong_fix_clas, target: "1", start_sec: 60, duration_sec: 30, cycles: 1}
      - {kind: wrong_fix_clas, target: "4", start_sec: 60, duration_sec: 30, cycles: 2}

# Two simultaneous independent pair faults: 1-3 (one L1 cycle) and 2-4 (one L2 cycle, other direction), 60-90 s
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/two_pair_faults.yaml`; `adtbench study ambiguity` runs every file here with
# every defence configuration. Faults start after CLAS first fix (TTFF p95 51 s).
name: two_pair_faults
description: "Two simultaneous independent pair faults: 1-3 (one L1 cycle) and 2-4 (one L2 cycle, other direction), 60-90 s"
seed: 715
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
      - {kind: pair_wrong_fix, target: "1-3", start_sec: 60, duration_sec: 30, cycles: 1, wavelength_m: 0.1903,
         direction_W: [1, 0, 0.5]}
      - {kind: pair_wrong_fix, target: "2-4", start_sec: 60, duration_sec: 30, cycles: -1, wavelength_m: 0.2442,
         direction_W: [0, 1, 0.8]}

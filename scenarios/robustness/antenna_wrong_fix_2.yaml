# A wrong fix at antenna 2: one L1 cycle (19 cm, mostly north) on all three of its baselines, 60-90 s; every triangle still closes
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/antenna_wrong_fix_2.yaml`; `adtbench study ambiguity` runs every file here with
# every defence configuration. Faults start after CLAS first fix (TTFF p95 51 s).
name: antenna_wrong_fix_2
description: "A wrong fix at antenna 2: one L1 cycle (19 cm, mostly north) on all three of its baselines, 60-90 s; every triangle still closes"
seed: 711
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
      - {kind: antenna_wrong_fix, target: "2", start_sec: 60, duration_sec: 30, cycles: 1, wavelength_m: 0.1903,
         direction_W: [0, 1, 0.3]}

# Random wrong fixes on CLAS and moving base at a rate per fix event (swept by sweep_wrong_fix_rate.yaml)
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/random_wrong_fix.yaml`; `adtbench study ambiguity` runs them all with
# every defence configuration. Faults start at 60 s, after CLAS first fix (TTFF p95 51 s).
name: random_wrong_fix
description: "Random wrong fixes on CLAS and moving base at a rate per fix event (swept by sweep_wrong_fix_rate.yaml)"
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
    clas_wrong_fix_probability: 0.05
    mb_wrong_fix_probability: 0.05
    wrong_fix_mean_duration_sec: 20
    outages:
      - {start_sec: 45, duration_sec: 3}
      - {start_sec: 75, duration_sec: 3}
      - {start_sec: 100, duration_sec: 3}

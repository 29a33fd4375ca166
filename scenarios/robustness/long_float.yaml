# Long float periods: CLAS float episodes every few minutes lasting ~30 s (custom environment)
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/long_float.yaml`; `adtbench study ambiguity` runs them all with
# every defence configuration. Faults start at 60 s, after CLAS first fix (TTFF p95 51 s).
name: long_float
description: "Long float periods: CLAS float episodes every few minutes lasting ~30 s (custom environment)"
seed: 709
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
  clas:
    environment: custom
    status: {float_episode_rate_per_hour: 60, float_episode_mean_sec: 30}

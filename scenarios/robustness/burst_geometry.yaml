# Burst after re-initialisation with geometry offsets: loss of sky at 40 s and 80 s, fix events in the next 10 s wrong with probability 0.5, offsets from a 30-degree-mask sky
# Robustness study: figure-8 of ../figure8.yaml, shortened. Run alone with
# `adtbench run scenarios/robustness/burst_geometry.yaml`; `adtbench study ambiguity` runs every file here with
# every defence configuration. Faults start after CLAS first fix (TTFF p95 51 s).
name: burst_geometry
description: "Burst after re-initialisation with geometry offsets: loss of sky at 40 s and 80 s, fix events in the next 10 s wrong with probability 0.5, offsets from a 30-degree-mask sky"
seed: 716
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
  sky:
    elevation_mask_deg: 30
  faults:
    burst_window_sec: 10
    burst_wrong_fix_probability: 0.5
    wrong_fix_mean_duration_sec: 15
    geometry_offsets: true
    outages:
      - {start_sec: 40, duration_sec: 4}
      - {start_sec: 80, duration_sec: 4}

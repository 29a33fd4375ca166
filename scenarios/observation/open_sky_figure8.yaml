# Observation-level moving base in open sky: the paper's figure-8 at ~10 km/h, 10 Hz, 5 minutes.
# The four receivers' GPS + Galileo L1/L2C/E1/E5b observations are emulated from the truck truth,
# written as RINEX 3.04 and solved by RTKLIB's rnx2rtkp in moving-base mode for the six pairs
# (docs/OBSERVATION.md). CLAS and the reference RTK stay solution-level.
name: obs_open_sky_figure8
description: "Observation-level moving base (rnx2rtkp), open sky, GPS+Galileo dual frequency, figure-8, 10 Hz"
seed: 1
duration_sec: 300
route:
  kind: figure8
  speed_mps: 2.78
  figure8_lobe_radius_m: 20
gnss:
  rate_hz: 10
  clas:
    correlated_sigma_v_m: 0.038
    environment: custom
    status: {float_episode_rate_per_hour: 0, acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  moving_base:
    source: rtklib
  rtk:
    status: {acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
observation:
  dual_frequency: true
  rtklib:
    elevation_mask_deg: 15
    ar_mode: continuous
    ratio_threshold: 3.0
# The paper's three methods and the recommended defence against wrong fixes (proposed_robust,
# docs/ROBUSTNESS.md): real RTKLIB moving base is where its wrong fixes come from.
estimator:
  methods:
    - {name: clas_only, use_clas: true}
    - {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}
    - {name: rtk_reference, use_rtk: true, use_moving_base: true, use_baseline_length: true}
    - {name: proposed_robust, use_clas: true, use_moving_base: true, use_baseline_length: true, fault_search: true, use_hinge: true}
output:
  table: kinematic

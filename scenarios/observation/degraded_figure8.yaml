# Observation-level moving base in a degraded pit: single frequency, a 30 deg RTKLIB mask, a pit
# wall, heavy multipath (strongest at the rear antennas near the dump body), LLI-flagged cycle
# slips growing with speed, a tall dump body shading the front antennas as the truck articulates,
# an overpass zone, and receiver epoch gaps (stale base epochs). Float episodes, integer wrong
# fixes and stale-base wrong fixes emerge from RTKLIB; the oracle finds and stamps them.
name: obs_degraded_figure8
description: "Observation-level moving base (rnx2rtkp), degraded: L1 only, 30 deg mask, multipath, slips, overpass, epoch gaps"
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
  faults:
    outages:
      - {start_sec: 150, duration_sec: 4}   # an overpass: every antenna loses the sky for 4 s
observation:
  dual_frequency: false
  horizon:
    - {az_from_deg: 330, az_to_deg: 30, elevation_deg: 40}   # pit wall to the north
  body:
    - {section: rear, min_m: [-7.2, -1.7, -1.2], max_m: [-2.4, 1.7, 3.2]}   # tall dump body (rim 4.4 m above ground)
    - {section: front, min_m: [0.0, -1.4, -1.2], max_m: [4.0, 1.4, 2.4]}    # cab
  multipath_code_sigma_m: 0.15
  multipath_phase_sigma_m: 0.002
  multipath_tau_sec: 20
  multipath_scale: [1.0, 1.0, 3.0, 3.0]   # rear antennas beside the dump body
  slip_rate_per_hour: 6
  flag_slips: true
  epoch_drop_rate_per_minute: 1.0
  drop_min_sec: 0.2
  drop_max_sec: 1.0
  rtklib:
    elevation_mask_deg: 30
    ar_mode: continuous
    ratio_threshold: 3.0
# The paper's three methods, the recommended defence against wrong fixes (proposed_robust,
# docs/ROBUSTNESS.md) and the robust smoothers: real RTKLIB moving base is where wrong fixes come from.
estimator:
  methods:
    - {name: clas_only, use_clas: true}
    - {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}
    - {name: rtk_reference, use_rtk: true, use_moving_base: true, use_baseline_length: true}
    - {name: proposed_robust, use_clas: true, use_moving_base: true, use_baseline_length: true, fault_search: true, use_hinge: true}
    # The same without the joint factor (docs/ROBUSTNESS.md, "Hinge factor"): what the joint buys on real RTKLIB output.
    - {name: proposed_robust_no_hinge, use_clas: true, use_moving_base: true, use_baseline_length: true, fault_search: true}
    # The smoothers with the same defence inside their window (docs/SMOOTHER.md).
    - {name: smoother_fixed_lag_robust, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber, fault_search: true}
    - {name: smoother_batch_robust, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber, fault_search: true}
  # RTKLIB's baseline errors in this pit are correlated longer and more than the solution-level
  # emulator's (5 s, 0.514): fitted on seed 1 by scenarios/smoother/mb_correlation.py.
  smoother: {moving_base_correlated_fraction: 0.78, moving_base_tau_sec: 11}
output:
  table: kinematic

# Covariance honesty of every method on the static test: NEES of heading, articulation and control
# point over 250 seeds (one run holds only a few independent samples of the 2-minute common CLAS
# error, so a single run cannot judge it). Honest: mean = dof (1, 1, 3), ~95 % inside the bound.
# Run: adtbench sweep scenarios/sweeps/nees_static.yaml --out results/nees_static --jobs 2 && adtbench merge results/nees_static
name: nees_static
base: ../static.yaml
seed: 4242
repetitions: 250
set:
  duration_sec: 120
  output: {plots: false, write_gnss: false, write_truth: false, write_estimates: false}
  estimator:
    methods:
      - {name: clas_only, use_clas: true}
      - {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}
      - {name: rtk_reference, use_rtk: true, use_moving_base: true, use_baseline_length: true}
      - {name: proposed_robust, use_clas: true, use_moving_base: true, use_baseline_length: true,
         fault_search: true, use_hinge: true}
metrics:
  - truth.clas_only.heading_nees.mean
  - truth.clas_only.heading_nees.inside_95_pct
  - truth.clas_only.articulation_nees.mean
  - truth.clas_only.articulation_nees.inside_95_pct
  - truth.clas_only.control_point_nees.mean
  - truth.clas_only.control_point_nees.inside_95_pct
  - truth.proposed.heading_nees.mean
  - truth.proposed.heading_nees.inside_95_pct
  - truth.proposed.articulation_nees.mean
  - truth.proposed.articulation_nees.inside_95_pct
  - truth.proposed.control_point_nees.mean
  - truth.proposed.control_point_nees.inside_95_pct
  - truth.proposed_robust.heading_nees.mean
  - truth.proposed_robust.heading_nees.inside_95_pct
  - truth.proposed_robust.articulation_nees.mean
  - truth.proposed_robust.articulation_nees.inside_95_pct
  - truth.proposed_robust.control_point_nees.mean
  - truth.proposed_robust.control_point_nees.inside_95_pct
  - truth.rtk_reference.heading_nees.mean
  - truth.rtk_reference.heading_nees.inside_95_pct
  - truth.rtk_reference.articulation_nees.mean
  - truth.rtk_reference.articulation_nees.inside_95_pct
  - truth.rtk_reference.control_point_nees.mean
  - truth.rtk_reference.control_point_nees.inside_95_pct

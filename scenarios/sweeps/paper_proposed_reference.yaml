# Which assumption moves the kinematic *Proposed* angles "against rtk_reference" (the paper's
# procedure, Table 2: 0.021 / 0.027 deg)? The bench's rtk_reference shares the moving-base
# baselines with Proposed, so the difference hides the baseline noise; a reference from the four
# RTK positions alone (use_moving_base false) carries its own heading noise. 8 seeds each.
name: paper_proposed_reference
base: ../figure8.yaml
seed: 15
repetitions: 8
set:
  output: {plots: false, write_gnss: false, write_truth: false, write_estimates: false}
parameters:
  - key: estimator.methods
    values:
      - [{name: clas_only, use_clas: true}, {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}, {name: rtk_reference, use_rtk: true, use_moving_base: true, use_baseline_length: true}]
      - [{name: clas_only, use_clas: true}, {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}, {name: rtk_reference, use_rtk: true, use_baseline_length: true}]
metrics:
  - ref.proposed.heading_deg.rms
  - ref.proposed.articulation_deg.rms
  - ref.proposed.east_m.rms
  - ref.proposed.north_m.rms
  - ref.proposed.up_m.rms
  - truth.rtk_reference.heading_deg.rms
  - truth.proposed.heading_deg.rms

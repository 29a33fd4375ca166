# Random wrong fixes at a swept probability per fix event (CLAS and moving base together),
# 3 seeds each: `adtbench sweep scenarios/robustness/sweep_wrong_fix_rate.yaml --out results/wrong_fix_rate`.
name: wrong_fix_rate
base: random_wrong_fix.yaml
seed: 700
repetitions: 3
set:
  output: {plots: false, write_gnss: false, write_truth: false}
parameters:
  - key: gnss.faults.clas_wrong_fix_probability
    values: [0.0, 0.02, 0.05, 0.1, 0.2]
  - key: gnss.faults.mb_wrong_fix_probability
    values: [0.0, 0.05, 0.2]
metrics:
  - truth.proposed.heading_deg.rms
  - truth.proposed_robust.heading_deg.rms
  - truth.proposed.articulation_deg.rms
  - truth.proposed_robust.articulation_deg.rms
  - truth.proposed.horizontal_m.rms
  - truth.proposed_robust.horizontal_m.rms

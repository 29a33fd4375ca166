# Which assumption moves the *Proposed* angles against truth? The fixed moving-base noise (RMS of
# E and N; default 2.51 mm from RTKLIB open sky). pair_sigma_m is lowered to 0.7 mm for every
# point so that the smallest value stays valid. Kinematic test, 8 seeds each.
name: paper_proposed_mb_noise
base: ../figure8.yaml
seed: 15
repetitions: 8
set:
  gnss.moving_base.pair_sigma_m: 0.0007
  output: {plots: false, write_gnss: false, write_truth: false, write_estimates: false}
parameters:
  - key: gnss.moving_base.fixed_sigma_h_m
    values: [0.00125, 0.00251, 0.005]
metrics:
  - truth.proposed.heading_deg.rms
  - truth.proposed.articulation_deg.rms
  - ref.proposed.heading_deg.rms

# Why the kinematic *Only CLAS* East / North against truth (3.88 / 4.40 cm, 1.34x / 1.21x the
# paper's 2.89 / 3.63) miss their calibration while against rtk_reference (the paper's procedure)
# they hold (2.99 / 3.67 cm): the compliant truck rolls on its oscillation joint, and the yaw-only
# control-point formula puts the joint off by the roll times the antennas' height above it. The
# reference uses the same formula, so the paper's procedure does not see that error; truth does.
# Grid: oscillation joint off / on x control-point model yaw / attitude, 8 seeds each.
name: paper_clas_compliance
base: ../figure8.yaml
seed: 15
repetitions: 8
set:
  output: {plots: false, write_gnss: false, write_truth: false, write_estimates: false}
parameters:
  - key: truck.oscillation.enabled
    values: [false, true]
  - key: estimator.control_point_model
    values: [yaw, attitude]
metrics:
  - truth.clas_only.east_m.rms
  - truth.clas_only.north_m.rms
  - truth.proposed.east_m.rms
  - truth.proposed.north_m.rms
  - truth.rtk_reference.east_m.rms
  - truth.rtk_reference.north_m.rms
  - truth.clas_only.heading_deg.rms

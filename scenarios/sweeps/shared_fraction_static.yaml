# The paper's explanation of Table 1: a CLAS error common to all antennas does not average out.
# Static test, shared fraction 0.98 (default) vs 0 (independent antennas), 48 seeds each: the
# control-point position std should drop by about sqrt(4) = 2 when nothing is shared.
# Run: adtbench sweep scenarios/sweeps/shared_fraction_static.yaml --out results/sfs --jobs 2 && adtbench merge results/sfs
name: shared_fraction_static
base: ../static.yaml
seed: 77
repetitions: 48
set:
  # Same correlation time for the shared and the per-antenna parts, so that only the sharing
  # changes between the two combinations (default: 120 s shared, 30 s per antenna).
  gnss.clas.independent_tau_sec: 120
  output: {plots: false, write_gnss: false, write_truth: false, write_estimates: false}
parameters:
  - key: gnss.clas.shared_fraction
    values: [0.98, 0.0]
metrics:
  - truth.clas_only.east_m.std
  - truth.clas_only.north_m.std
  - truth.proposed.east_m.std
  - truth.proposed.north_m.std
  - truth.proposed.up_m.std
  - truth.proposed.heading_deg.std

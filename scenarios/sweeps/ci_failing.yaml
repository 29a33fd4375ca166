# A sweep with one run that physics forbids: a laden truck on a +30 % grade cannot hold its speed
# and the run stops with a RunError (the other three succeed). tools/ci_slurm.sh uses it to check
# that a failed job-array task reaches the merged summary with its error.
name: ci_failing
base: ../figure8.yaml
seed: 300
set:
  duration_sec: 10
  route: {kind: straight}
  terrain: {kind: slope}
  truck: {mass: {payload_kg: 40000}}
  output: {plots: false, write_gnss: false, write_truth: false}
parameters:
  - key: terrain.slope_grade_pct
    values: [0, 5, 10, 30]
metrics:
  - truth.proposed.heading_deg.rms

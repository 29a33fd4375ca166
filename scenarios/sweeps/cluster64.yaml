# 64 short figure-8 runs (2 shared fractions x 2 speeds x 16 seeds): the cluster-efficiency
# benchmark (tools/bench_slurm.sh) runs it locally with --jobs 2 and through a one-node Slurm.
name: cluster64
base: ../figure8.yaml
seed: 200
repetitions: 16
set:
  duration_sec: 20
  output: {plots: false, write_gnss: false, write_truth: false}
parameters:
  - key: gnss.clas.shared_fraction
    values: [0.0, 0.9]
  - key: route.speed_mps
    range: {start: 2.0, stop: 4.0, step: 2.0}
metrics:
  - truth.clas_only.heading_deg.rms
  - truth.proposed.heading_deg.rms
  - truth.proposed.articulation_deg.rms

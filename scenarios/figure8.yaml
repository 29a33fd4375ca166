# The paper's kinematic test: a figure-8 at about 10 km/h in open sky, 20 Hz, 10 minutes.
# Every key not given here keeps its documented default (scenarios/README.md).
name: figure8
description: "Kinematic test after Suzuki et al. (2024), Table 2: figure-8, ~10 km/h, open sky"
seed: 1
duration_sec: 600
route:
  kind: figure8
  speed_mps: 2.78
  figure8_lobe_radius_m: 20
output:
  table: kinematic

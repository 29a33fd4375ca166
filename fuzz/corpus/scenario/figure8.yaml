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
gnss:
  # Calibration to the paper's *Only CLAS* column (allowed: that column measures raw CLAS errors;
  # the Proposed column is a prediction). See "Calibration" in scenarios/README.md.
  clas:
    correlated_sigma_v_m: 0.038   # paper's CLAS Up (2.9 cm std static) is ~2x better than the spec
    environment: custom           # open sky without random float episodes: the paper's Only CLAS
    status:                       # heading RMS (0.936 deg) leaves no room for them
      float_episode_rate_per_hour: 0
      acquire_single_sec: 0       # receivers converged before the test started
      ttff_min_sec: 0
      ttff_mean_extra_sec: 0
  moving_base:
    status: {ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  rtk:
    status: {acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
output:
  table: kinematic

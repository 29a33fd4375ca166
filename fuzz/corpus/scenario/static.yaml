# The paper's static test: the truck stands still in open sky for 5 minutes (Table 1).
name: static
description: "Static test after Suzuki et al. (2024), Table 1: 5 minutes standing, open sky"
seed: 1
duration_sec: 300
route:
  kind: static
  heading_deg: 30
gnss:
  # Same calibration to the paper's Only CLAS column as scenarios/figure8.yaml.
  clas:
    correlated_sigma_v_m: 0.038
    environment: custom
    status:
      float_episode_rate_per_hour: 0
      acquire_single_sec: 0
      ttff_min_sec: 0
      ttff_mean_extra_sec: 0
  moving_base:
    status: {ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  rtk:
    status: {acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
output:
  table: static

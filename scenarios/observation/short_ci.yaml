# A short observation-level run CI can afford: 20 s of the open-sky figure-8 at 5 Hz with receiver
# epoch gaps, through rnx2rtkp for all six pairs (a few seconds of RTKLIB).
name: obs_short_ci
description: "Observation-level moving base (rnx2rtkp), 20 s at 5 Hz, open sky with receiver epoch gaps"
seed: 1
duration_sec: 20
route:
  kind: figure8
  speed_mps: 2.78
  figure8_lobe_radius_m: 20
gnss:
  rate_hz: 5
  clas:
    environment: custom
    status: {float_episode_rate_per_hour: 0, acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  moving_base:
    source: rtklib
  rtk:
    status: {acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
observation:
  epoch_drop_rate_per_minute: 6
output:
  table: kinematic
  plots: false

# The smoothers on a grade with crossfall (copy of ../haul_road.yaml plus the methods): a laden ADT up a
# 10 % hillside on a switchback ramp, 8 % grade along the road, 6 % crossfall alternating sides,
# 12 km/h. On the crossfall the truck creeps downhill by 1-4 cm/s, which the smoothers' crab
# allows (docs/SMOOTHER.md, "A grade and crossfall"). The control point keeps the paper's yaw
# formula, which every method errs by on a slope (scenarios/README.md); compare antenna positions.
# Run: adtbench run scenarios/smoother/haul_road.yaml --out results/smoother_haul_road
name: smoother_haul_road
description: "the haul-road ramp (8 % grade, 6 % crossfall) with smoother_fixed_lag and smoother_batch beside clas_only and proposed"
seed: 1
duration_sec: 170
truck:
  mass:
    payload_kg: 37000            # Volvo A40-class rated payload: 68 t gross with the ~31 t truck
route:
  kind: waypoints
  speed_mps: 3.33
  waypoints:
    - {x_m: 0.00, y_m: 0.00}
    - {x_m: 53.25, y_m: 71.00}
    - {x_m: 54.54, y_m: 73.04}
    - {x_m: 55.48, y_m: 75.26}
    - {x_m: 56.06, y_m: 77.60}
    - {x_m: 56.25, y_m: 80.00}
    - {x_m: 56.06, y_m: 82.40}
    - {x_m: 55.48, y_m: 84.74}
    - {x_m: 54.54, y_m: 86.96}
    - {x_m: 53.25, y_m: 89.00}
    - {x_m: 6.75, y_m: 151.00}
    - {x_m: 5.46, y_m: 153.04}
    - {x_m: 4.52, y_m: 155.26}
    - {x_m: 3.94, y_m: 157.60}
    - {x_m: 3.75, y_m: 160.00}
    - {x_m: 3.94, y_m: 162.40}
    - {x_m: 4.52, y_m: 164.74}
    - {x_m: 5.46, y_m: 166.96}
    - {x_m: 6.75, y_m: 169.00}
    - {x_m: 53.25, y_m: 231.00}
    - {x_m: 54.54, y_m: 233.04}
    - {x_m: 55.48, y_m: 235.26}
    - {x_m: 56.06, y_m: 237.60}
    - {x_m: 56.25, y_m: 240.00}
    - {x_m: 56.06, y_m: 242.40}
    - {x_m: 55.48, y_m: 244.74}
    - {x_m: 54.54, y_m: 246.96}
    - {x_m: 53.25, y_m: 249.00}
    - {x_m: 6.75, y_m: 311.00}
    - {x_m: 5.46, y_m: 313.04}
    - {x_m: 4.52, y_m: 315.26}
    - {x_m: 3.94, y_m: 317.60}
    - {x_m: 3.75, y_m: 320.00}
    - {x_m: 3.94, y_m: 322.40}
    - {x_m: 4.52, y_m: 324.74}
    - {x_m: 5.46, y_m: 326.96}
    - {x_m: 6.75, y_m: 329.00}
    - {x_m: 60.00, y_m: 400.00}
terrain:
  kind: slope
  slope_grade_pct: 10
  slope_direction_deg: 90         # rises to the north
gnss:
  # Open sky, the figure-8's calibration (scenarios/figure8.yaml).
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
  table: kinematic
estimator:
  methods:
    - {name: clas_only, use_clas: true}
    - {name: proposed, use_clas: true, use_moving_base: true, use_baseline_length: true}
    - {name: smoother_fixed_lag, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber}
    - {name: smoother_batch, use_clas: true, use_moving_base: true, use_baseline_length: true, moving_base_loss: huber}

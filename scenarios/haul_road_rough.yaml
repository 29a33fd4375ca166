# scenarios/haul_road.yaml on a rough road with the cab sprung: the same laden ADT and switchback
# ramp (10 % hillside, 8 % grade along the road, 6 % crossfall, 12 km/h, 37 t payload), the ground
# carrying ISO 8608 class C roughness (an unpaved but maintained haul road; classes and band in
# scenarios/README.md, "Terrain"), and antennas 1 and 2 on the operator cab's spring-damper mounts
# (they move relative to the chassis; the estimator's layout still takes them as rigid). The
# 409.6 m roughness grid covers the 400 m ramp without repeating. Every key not given here keeps
# its documented default (scenarios/README.md; truck defaults and their sources: "Truck defaults").
name: haul_road_rough
description: "Laden ADT up the switchback ramp on ISO 8608 class C ground, antennas 1-2 on the sprung cab"
seed: 1
duration_sec: 170
truck:
  mass:
    payload_kg: 37000            # Volvo A40-class rated payload: 68 t gross with the ~31 t truck
  cab:
    enabled: true                # antennas 1 and 2 ride on it (cab.antenna*_on_cab default true)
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
  iso8608_class: C
  iso8608_grid_points: 2048       # 2048 x 0.2 m = 409.6 m period
  iso8608_seed: 1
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

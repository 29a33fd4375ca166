// Options of the ODE articulated-truck simulation: the truck (geometry, masses, tyres, drive,
// brakes, steering actuator, physics stepper), the terrain it drives on and the route it follows.
// Plain structs with in-class defaults; every field is listed once in VisitFields (key, unit,
// doc, range) so the YAML loader, the schema docs and IsValid share one list.
//
// Defaults describe a typical empty 6x6 articulated dump truck (Volvo A30-A40 class, FACTS.md):
// front axle 3.4 m ahead of the hinge, tandem bogie centre 3.45 m behind it, 29.5R25 tyres.
//
// Usage:
//   adt::sim::TruckOptions truck;            // defaults
//   truck.articulation.limit_deg = 40.0;
//   adt::sim::RouteOptions route;
//   route.kind = adt::sim::RouteKind::kFigure8;
//   std::string why;
//   if (!truck.IsValid(&why)) throw adt::InputError(why);
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/antenna_layout.h"
#include "core/fields.h"

namespace adt::sim {

// ---------------------------------------------------------------------------------------------
// Truck

struct GeometryOptions {
  double l_f_m = 3.4;             // front axle -> hinge (FACTS.md)
  double l_r_m = 3.45;            // hinge -> bogie centre (FACTS.md)
  double bogie_spacing_m = 1.7;   // distance between the two rear axles
  double track_m = 2.7;           // wheel centre to wheel centre across an axle
  double wheel_radius_m = 0.87;   // 29.5R25 loaded radius
  double joint_height_m = 1.2;    // hinge (J) height above flat ground at rest

  template <class V>
  void VisitFields(V& v) {
    v("l_f_m", l_f_m, Field("m", "front axle to articulation joint").Positive());
    v("l_r_m", l_r_m, Field("m", "articulation joint to rear bogie centre").Positive());
    v("bogie_spacing_m", bogie_spacing_m, Field("m", "distance between the two rear axles").Positive());
    v("track_m", track_m, Field("m", "lateral distance between wheel centres of one axle").Positive());
    v("wheel_radius_m", wheel_radius_m, Field("m", "tyre loaded radius (29.5R25 ~ 0.87)").Positive());
    v("joint_height_m", joint_height_m, Field("m", "height of the joint above flat ground at rest").Positive());
  }
};

struct MassOptions {
  // Empty truck, front:rear 50:50 (FACTS.md); payload adds to the rear body.
  double front_mass_kg = 15000.0;
  double rear_mass_kg = 15000.0;
  double payload_kg = 0.0;
  // Centres of mass relative to J in the section frame (x forward, z up).
  double front_com_x_m = 2.4;
  double front_com_z_m = 0.4;
  double rear_com_x_m = -3.0;
  double rear_com_z_m = 0.5;
  double payload_com_x_m = -3.2;
  double payload_com_z_m = 1.2;
  // Inertia from a solid box of these outer dimensions (length, width, height) per section.
  std::array<double, 3> front_box_m = {5.0, 3.0, 2.5};
  std::array<double, 3> rear_box_m = {7.0, 3.2, 2.5};

  template <class V>
  void VisitFields(V& v) {
    v("front_mass_kg", front_mass_kg, Field("kg", "front section mass incl. front axle (an ADT section: 0.5-1000 t)").Range(500.0, 1e6));
    v("rear_mass_kg", rear_mass_kg, Field("kg", "rear section mass incl. bogie, empty (0.5-1000 t)").Range(500.0, 1e6));
    v("payload_kg", payload_kg, Field("kg", "payload in the dump body (0 = empty)").Range(0, 60000));
    v("front_com_x_m", front_com_x_m, Field("m", "front centre of mass ahead of J"));
    v("front_com_z_m", front_com_z_m, Field("m", "front centre of mass above J"));
    v("rear_com_x_m", rear_com_x_m, Field("m", "rear centre of mass x relative to J (negative = behind)"));
    v("rear_com_z_m", rear_com_z_m, Field("m", "rear centre of mass above J"));
    v("payload_com_x_m", payload_com_x_m, Field("m", "payload centre of mass x relative to J"));
    v("payload_com_z_m", payload_com_z_m, Field("m", "payload centre of mass above J"));
    v("front_box_m", front_box_m, Field("m", "front inertia box: length, width, height"));
    v("rear_box_m", rear_box_m, Field("m", "rear inertia box: length, width, height"));
  }
};

struct TyreOptions {
  // Vertical stiffness/damping of one tyre; the contact's soft ERP/CFM come from these.
  double vertical_stiffness_n_per_m = 1.0e6;
  double vertical_damping_n_s_per_m = 4.0e4;
  // Lateral force = C_alpha * slip angle with C_alpha = cornering_coefficient * normal load
  // (cornering stiffness grows about linearly with load); ODE slip2 = |v| / C_alpha.
  double cornering_coefficient_per_rad = 6.0;
  double friction_coefficient = 0.7;    // tyre-road peak friction (lateral, traction)
  double rolling_resistance = 0.02;     // rolling resistance coefficient (haul road ~0.02-0.04)

  template <class V>
  void VisitFields(V& v) {
    v("vertical_stiffness_n_per_m", vertical_stiffness_n_per_m, Field("N/m", "vertical tyre stiffness").Positive());
    v("vertical_damping_n_s_per_m", vertical_damping_n_s_per_m, Field("N s/m", "vertical tyre damping").Positive());
    v("cornering_coefficient_per_rad", cornering_coefficient_per_rad,
      Field("1/rad", "cornering stiffness per unit normal load (lateral force / load / slip angle)").Positive());
    v("friction_coefficient", friction_coefficient, Field("-", "tyre-road friction coefficient").Range(0.05, 2.0));
    v("rolling_resistance", rolling_resistance, Field("-", "rolling resistance coefficient").Range(0.0, 0.3));
  }
};

struct DriveOptions {
  // All six wheels driven: the drive force is split equally over the wheels in contact and a
  // wheel's share beyond its traction (mu N) passes to the wheels with grip to spare (what the
  // differential locks of an ADT do), so the total is limited by torque and by the grip of all
  // six wheels together. The speed controller is a PI on acceleration plus a feed-forward of the
  // grade (under the wheels, weighted by their loads) and rolling resistance; braking is friction
  // along the rolling direction (service brake and retarder lumped), limited by the tyre's grip.
  double max_drive_torque_nm = 150000.0;   // total at the wheels
  double brake_friction_coefficient = 0.6; // extra friction along the rolling direction at full brake
  double speed_kp_per_sec = 1.0;           // speed PI: commanded acceleration per m/s of error
  double speed_ki_per_sec2 = 0.3;
  double max_accel_mps2 = 1.0;             // PI output limit, both directions (grade feed-forward is extra)
  double stall_detect_sec = 5.0;           // drive or brake saturated this long off the command: RunError
  template <class V>
  void VisitFields(V& v) {
    v("max_drive_torque_nm", max_drive_torque_nm, Field("N m", "total drive torque limit at the wheels").Positive());
    v("brake_friction_coefficient", brake_friction_coefficient,
      Field("-", "braking friction along the rolling direction at full brake (service brake and retarder; "
                 "the sum with rolling resistance is capped at the tyre friction)").Range(0.0, 2.0));
    v("speed_kp_per_sec", speed_kp_per_sec, Field("1/s", "speed controller proportional gain").NonNegative());
    v("speed_ki_per_sec2", speed_ki_per_sec2, Field("1/s^2", "speed controller integral gain").NonNegative());
    v("max_accel_mps2", max_accel_mps2,
      Field("m/s^2", "speed controller acceleration limit (the grade and rolling-resistance feed-forward comes on top)")
          .Positive());
    v("stall_detect_sec", stall_detect_sec,
      Field("s", "a climb (descent) the drive (brakes) cannot hold, saturated this long with the speed off the "
                 "command, stops the run with an error naming time and grade; rolling backwards with drive "
                 "applied stops it at once").Positive());
  }
};

struct ArticulationOptions {
  double limit_deg = 45.0;               // hinge stops, both directions
  double max_rate_deg_per_sec = 20.0;    // hydraulic flow limit (FACTS.md: 15-25)
  double max_torque_nm = 165000.0;       // 2 x 21 MPa x 7.85e-3 m^2 x 0.5 m
  double gain_per_sec = 4.0;             // servo: rate = gain * (command - angle), then clamped

  template <class V>
  void VisitFields(V& v) {
    v("limit_deg", limit_deg, Field("deg", "articulation stop, both directions").Range(0, 90, true).Min(0, true));
    v("max_rate_deg_per_sec", max_rate_deg_per_sec, Field("deg/s", "articulation rate limit").Positive());
    v("max_torque_nm", max_torque_nm, Field("N m", "steering cylinder torque limit").Positive());
    v("gain_per_sec", gain_per_sec, Field("1/s", "articulation servo gain").Positive());
  }
};

struct OscillationOptions {
  // Roll joint between front and rear (the ADT's oscillation ring, free on a real ADT: the front
  // and rear frames roll independently within stops). Off: the hinge is rigid in roll. On (the
  // default): nearly free roll within the stops; the small spring-damper (far below the tyres'
  // roll stiffness, ~3.6e6 N m/rad per axle) only damps the joint.
  bool enabled = true;
  double limit_deg = 15.0;
  double stiffness_nm_per_rad = 1.0e4;
  double damping_nm_s_per_rad = 2.0e4;

  template <class V>
  void VisitFields(V& v) {
    v("enabled", enabled, Field("", "add a roll (oscillation) joint between front and rear"));
    v("limit_deg", limit_deg, Field("deg", "roll stop, both directions").Range(0, 45).Min(0, true));
    v("stiffness_nm_per_rad", stiffness_nm_per_rad, Field("N m/rad", "roll spring").NonNegative());
    v("damping_nm_s_per_rad", damping_nm_s_per_rad, Field("N m s/rad", "roll damper (stiffer is a locked joint: use enabled: false)").Range(0.0, 1e7));
  }
};

struct SuspensionOptions {
  // Rear tandem bogie as walking beams (one per side, pivoted midway between the axles): the two
  // wheels of a side share its load equally whatever the ground does under them, so the bogie
  // passes no pitch moment to the frame. Off: a rigid tandem (each wheel on its own contact).
  bool walking_beam = true;
  // Front axle suspension (struts between axle and frame) in series with the tyres: the front
  // wheel's vertical stiffness is k_t k_s / (k_t + k_s). 0 = no suspension (the tyres alone).
  double front_stiffness_n_per_m = 2.0e6;
  double front_damping_n_s_per_m = 8.0e4;

  template <class V>
  void VisitFields(V& v) {
    v("walking_beam", walking_beam, Field("", "rear bogie as walking beams (equal load on the two wheels of a side)"));
    v("front_stiffness_n_per_m", front_stiffness_n_per_m,
      Field("N/m", "front suspension stiffness per wheel, in series with the tyre (0 = none)").NonNegative());
    v("front_damping_n_s_per_m", front_damping_n_s_per_m,
      Field("N s/m", "front suspension damping per wheel, in series with the tyre's").NonNegative());
  }
};

struct CabOptions {
  // The operator cab as a sprung body on the front frame (an ADT cab sits on rubber or hydraulic
  // mounts): a rigid body held at its mount centre M by a linear spring-damper per front-frame
  // axis and a rotational one per axis, preloaded with its weight so that the nominal layout is
  // the equilibrium on level ground. Antennas on the cab move with it relative to the chassis
  // (the estimator's layout still assumes them rigid). The cab's mass is part of
  // mass.front_mass_kg (the front body carries the rest), so the truck's loads are unchanged.
  // Off (the default): antennas are rigid on their frames. The default mounts are an assumption
  // (no published ADT cab-mount data was found): cab 2.5 t, natural frequencies about 6 Hz
  // vertical, 4 Hz lateral and longitudinal, 3 Hz in roll and pitch, damping ratio about 0.2.
  bool enabled = false;
  bool antenna1_on_cab = true;
  bool antenna2_on_cab = true;
  double mass_kg = 2500.0;
  std::array<double, 3> box_m = {2.2, 2.0, 2.2};      // inertia box: length, width, height
  std::array<double, 3> p_JM_F_m = {2.0, 0.0, 1.2};   // mount centre relative to J, front frame
  double com_height_m = 0.9;                          // cab centre of mass above M
  // Translational stiffness and damping along the front frame's x, y, z at M.
  std::array<double, 3> stiffness_n_per_m = {1.6e6, 1.6e6, 3.55e6};
  std::array<double, 3> damping_n_s_per_m = {2.5e4, 2.5e4, 3.8e4};
  // Rotational stiffness and damping about the front frame's x (roll), y (pitch), z (yaw).
  std::array<double, 3> rotational_stiffness_nm_per_rad = {1.6e6, 1.6e6, 1.6e6};
  std::array<double, 3> rotational_damping_nm_s_per_rad = {2.5e4, 2.5e4, 2.5e4};

  // True if antenna i (0-based) rides on the cab.
  bool Carries(int i) const { return enabled && ((i == 0 && antenna1_on_cab) || (i == 1 && antenna2_on_cab)); }

  template <class V>
  void VisitFields(V& v) {
    v("enabled", enabled, Field("", "model the cab as a sprung body on the front frame"));
    v("antenna1_on_cab", antenna1_on_cab, Field("", "antenna 1 rides on the cab (else rigid on the front frame)"));
    v("antenna2_on_cab", antenna2_on_cab, Field("", "antenna 2 rides on the cab (else rigid on the front frame)"));
    v("mass_kg", mass_kg, Field("kg", "cab mass (part of mass.front_mass_kg)").Range(50.0, 20000.0));
    v("box_m", box_m, Field("m", "cab inertia box: length, width, height").Range(0.1, 10.0));
    v("p_JM_F_m", p_JM_F_m, Field("m", "cab mount centre relative to the joint, front frame (on the front section)").Range(-30, 30));
    v("com_height_m", com_height_m, Field("m", "cab centre of mass above the mount centre").Range(0.0, 5.0));
    v("stiffness_n_per_m", stiffness_n_per_m, Field("N/m", "mount stiffness along front x, y, z").Range(1e3, 1e9));
    v("damping_n_s_per_m", damping_n_s_per_m, Field("N s/m", "mount damping along front x, y, z").Range(0.0, 1e7));
    v("rotational_stiffness_nm_per_rad", rotational_stiffness_nm_per_rad,
      Field("N m/rad", "mount stiffness about front x (roll), y (pitch), z (yaw)").Range(1e3, 1e9));
    v("rotational_damping_nm_s_per_rad", rotational_damping_nm_s_per_rad,
      Field("N m s/rad", "mount damping about front x, y, z").Range(0.0, 1e7));
  }
};

enum class Stepper : std::uint8_t { kWorldStep = 0, kQuickStep = 1 };
std::span<const EnumName<Stepper>> EnumNames(Stepper);

struct PhysicsOptions {
  // Default chosen from physics_benchmark (10-minute figure-8, 2-core shared machine):
  // world_step 1/2.5/5/10 ms ran 84/190/576/1406x real time with the same steady-turn error
  // (-2.2% at 15 deg, -0.9% at 35 deg: tyre slip, not the step) and 0.37 m max cross-track;
  // quick_step is no faster here (2 bodies) and needs RNG reseeding. 5 ms divides the 20 Hz
  // epoch and keeps >= 200x with margin for the 2-3x timing swings of a shared machine.
  Stepper stepper = Stepper::kWorldStep;
  double step_sec = 0.005;
  int quick_step_iterations = 20;
  double gravity_mps2 = 9.81;
  double settle_sec = 1.0;          // settling with brakes on before t = 0 (not counted as steps)
  double max_speed_mps = 30.0;      // blow-up detection: faster than this is a runaway
  double max_tilt_deg = 60.0;       // blow-up detection: a section tilted more is "flipped"

  template <class V>
  void VisitFields(V& v) {
    v("stepper", stepper, Field("", "ODE stepper: world_step (exact LCP, repeatable) or quick_step (iterative)"));
    v("step_sec", step_sec, Field("s", "fixed physics step").Range(1e-4, 0.05));
    v("quick_step_iterations", quick_step_iterations, Field("-", "QuickStep iterations").Range(1, 1000));
    v("gravity_mps2", gravity_mps2, Field("m/s^2", "gravity").Range(0.1, 50));
    v("settle_sec", settle_sec, Field("s", "settling time before t = 0").Range(0, 30));
    v("max_speed_mps", max_speed_mps, Field("m/s", "runaway speed that aborts the run").Positive());
    v("max_tilt_deg", max_tilt_deg, Field("deg", "tilt from upright that counts as flipped").Range(1, 180));
  }
};

struct TruckOptions {
  GeometryOptions geometry;
  MassOptions mass;
  TyreOptions tyre;
  DriveOptions drive;
  ArticulationOptions articulation;
  OscillationOptions oscillation;
  SuspensionOptions suspension;
  CabOptions cab;
  PhysicsOptions physics;
  AntennaLayout antennas;

  template <class V>
  void VisitFields(V& v) {
    v("geometry", geometry, Field("", "dimensions"));
    v("mass", mass, Field("", "masses, centres of mass, inertia boxes"));
    v("tyre", tyre, Field("", "tyre contact model"));
    v("drive", drive, Field("", "drive train, brakes, speed controller"));
    v("articulation", articulation, Field("", "steering hinge actuator"));
    v("oscillation", oscillation, Field("", "roll (oscillation) joint between the sections"));
    v("suspension", suspension, Field("", "rear walking-beam bogie and front axle suspension"));
    v("cab", cab, Field("", "sprung cab on the front frame (antennas 1, 2 may ride on it)"));
    v("physics", physics, Field("", "ODE stepper and step"));
    v("antennas", antennas, Field("", "antenna lever arms relative to the joint"));
  }
  // Ranges of every field plus cross-field checks; *why names the key.
  bool IsValid(std::string* why) const;
};

// ---------------------------------------------------------------------------------------------
// Terrain: a height function z = h(x, y) in W (smooth, so one contact per wheel): the kind's
// surface, an optional crossfall, an optional raised block and an optional ISO 8608 roughness
// layer (sim/truck/terrain.h).

enum class TerrainKind : std::uint8_t { kFlat = 0, kSlope = 1, kHeightfield = 2 };
std::span<const EnumName<TerrainKind>> EnumNames(TerrainKind);

// ISO 8608 road class by its geometric-mean displacement PSD Gd(n0) at n0 = 0.1 cycles/m
// (A 16e-6, B 64e-6, C 256e-6, D 1024e-6, E 4096e-6 m^3). kNone: no roughness layer.
enum class RoughnessClass : std::uint8_t { kNone = 0, kA = 1, kB = 2, kC = 3, kD = 4, kE = 5 };
std::span<const EnumName<RoughnessClass>> EnumNames(RoughnessClass);

struct TerrainOptions {
  TerrainKind kind = TerrainKind::kFlat;
  double slope_grade_pct = 8.0;          // rise per run, percent (haul roads: 8-10%)
  double slope_direction_deg = 0.0;      // direction of ascent, counter-clockwise from east
  // A lateral grade added to any kind: the plane rises crossfall_pct to the left of
  // slope_direction_deg (a road's cross slope; 2-4 % drains a haul road). 0 = none.
  double crossfall_pct = 0.0;
  double heightfield_amplitude_m = 0.15; // h = A sin(2 pi x / L) sin(2 pi y / L)
  double heightfield_wavelength_m = 20.0;
  // A raised block added to any kind: bump_height_m over the square of side bump_size_m centred
  // at (bump_x_m, bump_y_m), with smooth (cubic) edges bump_ramp_m wide. 0 = none.
  double bump_height_m = 0.0;
  double bump_x_m = 0.0;
  double bump_y_m = 0.0;
  double bump_size_m = 1.0;
  double bump_ramp_m = 0.3;
  // ISO 8608 roughness added to any kind: an isotropic Gaussian field whose profile along any
  // straight line has the class's displacement PSD Gd(n) = Gd(n0) (n / n0)^-2 between the band
  // limits, synthesised once on a periodic grid (iso8608_grid_points^2 nodes iso8608_grid_spacing_m
  // apart, so it repeats every points * spacing metres) from the random stream "terrain/iso8608"
  // of iso8608_seed, and interpolated C1 (bicubic) between the nodes.
  RoughnessClass iso8608_class = RoughnessClass::kNone;
  double iso8608_min_cycles_per_m = 0.011;   // ISO 8608's lowest band edge (90 m wavelength)
  double iso8608_max_cycles_per_m = 1.0;     // 1 m wavelength: a 1.74 m tyre bridges shorter ones
  double iso8608_grid_spacing_m = 0.2;
  int iso8608_grid_points = 1024;            // per side, a power of two: 204.8 m period
  std::uint64_t iso8608_seed = 1;

  // The grid's period, m.
  double iso8608_period_m() const { return iso8608_grid_points * iso8608_grid_spacing_m; }

  template <class V>
  void VisitFields(V& v) {
    v("kind", kind, Field("", "flat, slope or heightfield"));
    v("bump_height_m", bump_height_m, Field("m", "raised block on the terrain (0 = none)").Range(-1, 1));
    v("bump_x_m", bump_x_m, Field("m", "block centre, east"));
    v("bump_y_m", bump_y_m, Field("m", "block centre, north"));
    v("bump_size_m", bump_size_m, Field("m", "block side (flat top)").Range(0.01, 100));
    v("bump_ramp_m", bump_ramp_m, Field("m", "width of the block's smooth edges").Range(0.01, 10));
    v("slope_grade_pct", slope_grade_pct, Field("%", "slope grade (rise per run)").Range(-40, 40));
    v("slope_direction_deg", slope_direction_deg, Field("deg", "direction of ascent, CCW from east"));
    v("crossfall_pct", crossfall_pct,
      Field("%", "lateral grade added to any kind: rises to the left of slope_direction_deg (0 = none)").Range(-40, 40));
    v("heightfield_amplitude_m", heightfield_amplitude_m, Field("m", "heightfield amplitude").Range(0, 2));
    v("heightfield_wavelength_m", heightfield_wavelength_m, Field("m", "heightfield wavelength").Min(2.0));
    v("iso8608_class", iso8608_class,
      Field("", "ISO 8608 roughness added to any kind: none, A, B, C, D or E (Gd(0.1/m) = 16e-6 * 4^k m^3)"));
    v("iso8608_min_cycles_per_m", iso8608_min_cycles_per_m,
      Field("1/m", "roughness band, lowest spatial frequency (ISO 8608: 0.011)").Positive());
    v("iso8608_max_cycles_per_m", iso8608_max_cycles_per_m,
      Field("1/m", "roughness band, highest spatial frequency (<= 0.25 / grid spacing)").Positive());
    v("iso8608_grid_spacing_m", iso8608_grid_spacing_m, Field("m", "roughness grid spacing").Range(0.01, 10));
    v("iso8608_grid_points", iso8608_grid_points,
      Field("-", "roughness grid nodes per side, a power of two (period = points * spacing)").Range(16, 2048));
    v("iso8608_seed", iso8608_seed, Field("", "seed of the roughness field's random stream"));
  }
  bool IsValid(std::string* why) const;
};

// ---------------------------------------------------------------------------------------------
// Route: a reference path for the front axle centre plus a speed.

enum class RouteKind : std::uint8_t { kStatic = 0, kFigure8 = 1, kCircle = 2, kStraight = 3, kWaypoints = 4 };
std::span<const EnumName<RouteKind>> EnumNames(RouteKind);

struct Waypoint {
  double x_m = 0.0;  // east
  double y_m = 0.0;  // north

  template <class V>
  void VisitFields(V& v) {
    v("x_m", x_m, Field("m", "east"));
    v("y_m", y_m, Field("m", "north"));
  }
};

struct RouteOptions {
  RouteKind kind = RouteKind::kFigure8;
  double speed_mps = 2.78;                // 10 km/h, the paper's kinematic test
  // Generated routes (figure8, circle, straight, static) start at (start_x_m, start_y_m) heading
  // heading_deg; waypoints are absolute and start at the first waypoint.
  double start_x_m = 0.0;
  double start_y_m = 0.0;
  double heading_deg = 0.0;               // CCW from east
  // Figure-8: two lobes of this radius joined by straights crossing at 90 deg at the start. 20 m
  // needs ~19.4 deg articulation at the default geometry (limit 45).
  double figure8_lobe_radius_m = 20.0;
  double circle_radius_m = 20.0;          // circle turns left (CCW)
  double straight_length_m = 200.0;
  std::vector<Waypoint> waypoints;        // at least 2 for kind waypoints; driven once, then stop
  double lookahead_m = 6.0;               // pure-pursuit lookahead distance
  double stop_decel_mps2 = 0.5;           // speed ramp-down before the end of an open route

  template <class V>
  void VisitFields(V& v) {
    v("kind", kind, Field("", "static, figure8, circle, straight or waypoints"));
    v("speed_mps", speed_mps, Field("m/s", "commanded speed (2.78 = 10 km/h)").Range(0, 15));
    v("start_x_m", start_x_m, Field("m", "route start, east"));
    v("start_y_m", start_y_m, Field("m", "route start, north"));
    v("heading_deg", heading_deg, Field("deg", "initial heading of generated routes, CCW from east"));
    v("figure8_lobe_radius_m", figure8_lobe_radius_m, Field("m", "figure-8 lobe radius").Range(5.0, 1000.0));
    v("circle_radius_m", circle_radius_m, Field("m", "circle radius").Range(5.0, 1000.0));
    v("straight_length_m", straight_length_m, Field("m", "straight route length (the path is sampled every 0.1 m)").Positive().Max(100000.0));
    v("waypoints", waypoints, Field("", "waypoint list (kind waypoints)"));
    v("lookahead_m", lookahead_m, Field("m", "pure-pursuit lookahead").Range(1.0, 50.0));
    v("stop_decel_mps2", stop_decel_mps2, Field("m/s^2", "deceleration when stopping at the end").Positive());
  }
  bool IsValid(std::string* why) const;
};

}  // namespace adt::sim

#include "sim/truck/truck_simulation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "core/angles.h"
#include "core/error.h"
#include "core/truck_state.h"
#include "sim/truck/ode_handles.h"
#include "sim/truck/route_follower.h"
#include "sim/truck/route.h"
#include "sim/truck/terrain.h"

namespace adt::sim {
namespace {

constexpr int kNumWheels = 6;
constexpr int kFront = 0;
constexpr int kRear = 1;

Eigen::Vector3d ToEigen(const dReal* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

Eigen::Matrix3d BodyRotation(dBodyID body) {
  const dReal* r = dBodyGetRotation(body);  // 3x4 row-major
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}

void SetBodyRotation(dBodyID body, const Eigen::Matrix3d& m) {
  dMatrix3 r = {m(0, 0), m(0, 1), m(0, 2), 0, m(1, 0), m(1, 1), m(1, 2), 0, m(2, 0), m(2, 1), m(2, 2), 0};
  dBodySetRotation(body, r);
}

double Yaw(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

struct Wheel {
  int section = kFront;
  Eigen::Vector3d p_cm_local = Eigen::Vector3d::Zero();  // wheel centre relative to body COM, body frame
  dJointFeedback feedback{};
  bool in_contact = false;
  double normal_force_n = 0.0;  // from the previous step
};

}  // namespace

struct TruckSimulation::Impl {
  Impl(const TruckOptions& truck, const TerrainOptions& terrain, const RouteOptions& route);

  void Step(double h_sec);
  void UpdateControls(double h_sec);
  void UpdateSpeedControl(double speed_cmd_mps, double speed_mps, double h_sec);
  void AddContactsAndDrive(double h_sec);
  void ApplyCabMount();
  void CheckState() const;
  Eigen::Vector3d JointPosition(int section) const;
  double MeasuredArticulation() const;

  TruckOptions opt;
  TerrainOptions terrain;
  Terrain ground;  // the terrain with its roughness layer, synthesised once
  RouteOptions route;
  adt::sim::ReferencePath path;

  ode::World world;
  ode::JointGroup contact_group;
  dBodyID body[2] = {nullptr, nullptr};
  dJointID joint = nullptr;  // hinge, or universal when oscillation is enabled
  std::array<Wheel, kNumWheels> wheels;
  // Sprung cab (truck.cab.enabled), else nullptr: its mount centre M in the cab body's frame
  // (relative to the cab's COM) and in the front body's (relative to the front COM), and the
  // lever arms of the antennas it carries from the cab's COM in its frame.
  dBodyID cab = nullptr;
  Eigen::Vector3d p_CM_cab = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_FM_front = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, kNumAntennas> p_CA_cab{};
  Eigen::Vector3d p_Jcm_local[2];  // body COM relative to J in the section frame
  // Sine of the grade under the wheels along their rolling direction, weighted by the wheel
  // loads of the last step (0 before the first contact).
  double load_weighted_sin_grade = 0.0;
  double total_mass_kg = 0.0;
  double nominal_wheel_load_n = 0.0;  // mean static load of one wheel

  // Controls.
  bool manual = false;
  double manual_speed_mps = 0.0;
  double manual_articulation_rad = 0.0;
  std::optional<RouteFollower> follower;         // built with the path
  std::optional<SpeedController> speed_control;  // built with the masses
  std::unique_ptr<EstimateFeedback> feedback;    // closed loop only
  ServoArticulation feedback_servo = ServoArticulation::kEstimate;
  double speed_cmd_mps = 0.0;
  double peak_rate_demand_rad_per_sec = 0.0;     // since TakeControlSample
  double articulation_cmd_rad = 0.0;
  double drive_force_n = 0.0;  // total demand, split over the wheels by AddContactsAndDrive
  double brake_coefficient = 0.0;  // friction added along the rolling direction by the brakes
  bool settling = true;
  // How long the drive (brakes) has been saturated with the speed below (above) the command.
  double drive_saturated_sec = 0.0;
  double brake_saturated_sec = 0.0;

  std::uint64_t steps = 0;        // whole physics steps on the grid k * step_sec since t = 0
  std::uint64_t all_steps = 0;    // including the shorter steps that land on off-grid sample times
  bool on_grid = true;            // time_sec == steps * step_sec
  double time_sec = 0.0;
  bool inject_nan = false;
};

TruckSimulation::Impl::Impl(const TruckOptions& truck_in, const TerrainOptions& terrain_in,
                            const RouteOptions& route_in)
    : opt(truck_in), terrain(terrain_in), ground(terrain_in), route(route_in) {
  path = BuildReferencePath(route);
  const GeometryOptions& g = opt.geometry;
  const MassOptions& m = opt.mass;

  dWorldID w = world.get();
  dWorldSetGravity(w, 0, 0, -opt.physics.gravity_mps2);
  dWorldSetQuickStepNumIterations(w, opt.physics.quick_step_iterations);
  // The hinge's drift correction (stops and joint rows; contacts set their own ERP): ODE's 0.2
  // left the two sections' joints 2e-5 m apart on a circle at the articulation limit, 0.8 keeps
  // that at 5e-6 m.
  dWorldSetERP(w, 0.8);
  dWorldSetAutoDisableFlag(w, 0);

  // Masses: boxes about each section's COM; the payload is merged into the rear body.
  dMass mass_front;
  const double cab_mass_kg = opt.cab.enabled ? opt.cab.mass_kg : 0.0;  // carried by the front section
  dMassSetBoxTotal(&mass_front, m.front_mass_kg - cab_mass_kg, m.front_box_m[0], m.front_box_m[1], m.front_box_m[2]);
  p_Jcm_local[kFront] = Eigen::Vector3d(m.front_com_x_m, 0.0, m.front_com_z_m);
  dMass mass_rear;
  dMassSetBoxTotal(&mass_rear, m.rear_mass_kg, m.rear_box_m[0], m.rear_box_m[1], m.rear_box_m[2]);
  Eigen::Vector3d rear_com(m.rear_com_x_m, 0.0, m.rear_com_z_m);
  if (m.payload_kg > 0.0) {
    dMassTranslate(&mass_rear, rear_com.x(), rear_com.y(), rear_com.z());
    dMass payload;
    dMassSetBoxTotal(&payload, m.payload_kg, 0.7 * m.rear_box_m[0], 0.9 * m.rear_box_m[1], 0.5 * m.rear_box_m[2]);
    dMassTranslate(&payload, m.payload_com_x_m, 0.0, m.payload_com_z_m);
    dMassAdd(&mass_rear, &payload);
    rear_com = Eigen::Vector3d(mass_rear.c[0], mass_rear.c[1], mass_rear.c[2]);
    dMassTranslate(&mass_rear, -rear_com.x(), -rear_com.y(), -rear_com.z());
  }
  p_Jcm_local[kRear] = rear_com;
  total_mass_kg = mass_front.mass + cab_mass_kg + mass_rear.mass;
  nominal_wheel_load_n = total_mass_kg * opt.physics.gravity_mps2 / kNumWheels;
  follower.emplace(path, route, g, DegToRad(opt.articulation.limit_deg));
  speed_control.emplace(opt, total_mass_kg);

  // Wheels: centres relative to J at rest are (x, +-track/2, r - joint_height).
  const double z_wheel = g.wheel_radius_m - g.joint_height_m;
  const double half_track = 0.5 * g.track_m;
  const std::array<double, 3> axle_x = {g.l_f_m, -g.l_r_m + 0.5 * g.bogie_spacing_m, -g.l_r_m - 0.5 * g.bogie_spacing_m};
  for (int a = 0; a < 3; ++a) {
    for (int side = 0; side < 2; ++side) {
      Wheel& wheel = wheels[2 * a + side];
      wheel.section = a == 0 ? kFront : kRear;
      const Eigen::Vector3d p_J(axle_x[a], side == 0 ? half_track : -half_track, z_wheel);
      wheel.p_cm_local = p_J - p_Jcm_local[wheel.section];
    }
  }

  // Initial pose: front axle centre over the first path point, aligned with the path, on the
  // terrain plane there, tyres pre-compressed by the mean static load.
  const double heading = path.start_heading_rad;
  const Eigen::Vector2d p_F0 = path.points_W.front();
  const Eigen::Vector2d p_J0_xy = p_F0 - g.l_f_m * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d p_mid = 0.5 * (p_F0 + p_J0_xy - g.l_r_m * Eigen::Vector2d(std::cos(heading), std::sin(heading)));
  const Eigen::Vector3d n = ground.Normal(p_mid.x(), p_mid.y());
  Eigen::Vector3d x_axis(std::cos(heading), std::sin(heading), 0.0);
  x_axis = (x_axis - x_axis.dot(n) * n).normalized();
  Eigen::Matrix3d R0;
  R0.col(0) = x_axis;
  R0.col(1) = n.cross(x_axis);
  R0.col(2) = n;
  const double sink_m = total_mass_kg * opt.physics.gravity_mps2 / (kNumWheels * opt.tyre.vertical_stiffness_n_per_m);
  const double ground_J = ground.Height(p_J0_xy.x(), p_J0_xy.y());
  const Eigen::Vector3d p_J0(p_J0_xy.x(), p_J0_xy.y(), ground_J + (g.joint_height_m - sink_m) / n.z());

  dMass* masses[2] = {&mass_front, &mass_rear};
  for (int s = 0; s < 2; ++s) {
    body[s] = dBodyCreate(w);
    dBodySetMass(body[s], masses[s]);
    const Eigen::Vector3d p = p_J0 + R0 * p_Jcm_local[s];
    dBodySetPosition(body[s], p.x(), p.y(), p.z());
    SetBodyRotation(body[s], R0);
  }

  if (opt.cab.enabled) {
    const CabOptions& c = opt.cab;
    const Eigen::Vector3d p_JM(c.p_JM_F_m[0], c.p_JM_F_m[1], c.p_JM_F_m[2]);
    const Eigen::Vector3d p_JC = p_JM + Eigen::Vector3d(0.0, 0.0, c.com_height_m);  // cab COM at rest
    p_CM_cab = p_JM - p_JC;
    p_FM_front = p_JM - p_Jcm_local[kFront];
    for (int i = 0; i < kNumAntennas; ++i) p_CA_cab[i] = opt.antennas.p_JA(i) - p_JC;
    dMass mass_cab;
    dMassSetBoxTotal(&mass_cab, c.mass_kg, c.box_m[0], c.box_m[1], c.box_m[2]);
    cab = dBodyCreate(w);
    dBodySetMass(cab, &mass_cab);
    const Eigen::Vector3d p = p_J0 + R0 * p_JC;
    dBodySetPosition(cab, p.x(), p.y(), p.z());
    SetBodyRotation(cab, R0);
  }

  const double limit_rad = DegToRad(opt.articulation.limit_deg);
  const Eigen::Vector3d up = R0.col(2);
  if (opt.oscillation.enabled) {
    joint = dJointCreateUniversal(w, nullptr);
    dJointAttach(joint, body[kFront], body[kRear]);
    dJointSetUniversalAnchor(joint, p_J0.x(), p_J0.y(), p_J0.z());
    dJointSetUniversalAxis1(joint, up.x(), up.y(), up.z());
    dJointSetUniversalAxis2(joint, x_axis.x(), x_axis.y(), x_axis.z());
    dJointSetUniversalParam(joint, dParamLoStop, -limit_rad);
    dJointSetUniversalParam(joint, dParamHiStop, limit_rad);
    dJointSetUniversalParam(joint, dParamFMax, opt.articulation.max_torque_nm);
    const double roll_rad = DegToRad(opt.oscillation.limit_deg);
    dJointSetUniversalParam(joint, dParamLoStop2, -roll_rad);
    dJointSetUniversalParam(joint, dParamHiStop2, roll_rad);
  } else {
    joint = dJointCreateHinge(w, nullptr);
    dJointAttach(joint, body[kFront], body[kRear]);
    dJointSetHingeAnchor(joint, p_J0.x(), p_J0.y(), p_J0.z());
    dJointSetHingeAxis(joint, up.x(), up.y(), up.z());
    dJointSetHingeParam(joint, dParamLoStop, -limit_rad);
    dJointSetHingeParam(joint, dParamHiStop, limit_rad);
    dJointSetHingeParam(joint, dParamFMax, opt.articulation.max_torque_nm);
  }

  // Settle with brakes on and the articulation held at zero, then start the clock at rest.
  const auto settle_steps = static_cast<std::uint64_t>(std::llround(opt.physics.settle_sec / opt.physics.step_sec));
  settling = true;
  for (std::uint64_t i = 0; i < settle_steps; ++i) Step(opt.physics.step_sec);
  // A truck twisted on rough ground takes longer: settle on (at most 10 s more) until both
  // sections are still, so the parked truth does not creep after t = 0.
  auto moving = [&] {
    for (dBodyID b : {body[kFront], body[kRear], cab}) {
      if (b == nullptr) continue;
      const double v = ToEigen(dBodyGetLinearVel(b)).norm() + 3.0 * ToEigen(dBodyGetAngularVel(b)).norm();
      if (v > 1e-3) return true;
    }
    return false;
  };
  const auto max_extra = static_cast<std::uint64_t>(std::llround(10.0 / opt.physics.step_sec));
  for (std::uint64_t i = 0; i < max_extra && moving(); ++i) Step(opt.physics.step_sec);
  for (dBodyID b : {body[kFront], body[kRear], cab}) {
    if (b == nullptr) continue;
    dBodySetLinearVel(b, 0, 0, 0);
    dBodySetAngularVel(b, 0, 0, 0);
  }
  settling = false;
  steps = 0;
  all_steps = 0;
  time_sec = 0.0;
}

Eigen::Vector3d TruckSimulation::Impl::JointPosition(int section) const {
  dVector3 p;
  const Eigen::Vector3d q = -p_Jcm_local[section];
  dBodyGetRelPointPos(body[section], q.x(), q.y(), q.z(), p);
  return ToEigen(p);
}

double TruckSimulation::Impl::MeasuredArticulation() const {
  return opt.oscillation.enabled ? dJointGetUniversalAngle1(joint) : dJointGetHingeAngle(joint);
}

void TruckSimulation::Impl::UpdateControls(double h_sec) {
  const Eigen::Matrix3d R_f = BodyRotation(body[kFront]);
  const double heading = Yaw(R_f);
  const Eigen::Vector3d p_F = JointPosition(kFront) + R_f * Eigen::Vector3d(opt.geometry.l_f_m, 0, 0);
  dVector3 v;
  dBodyGetPointVel(body[kFront], p_F.x(), p_F.y(), p_F.z(), v);
  const double speed = ToEigen(v).dot(R_f.col(0));
  const double limit_rad = DegToRad(opt.articulation.limit_deg);

  double speed_cmd = 0.0;
  if (settling || (!manual && route.kind == RouteKind::kStatic)) {
    // Parked: the hinge is held straight (steering towards the static route's stub would swing
    // the sections of a truck twisted on rough ground).
    articulation_cmd_rad = 0.0;
  } else if (manual) {
    speed_cmd = manual_speed_mps;
    articulation_cmd_rad = std::clamp(manual_articulation_rad, -limit_rad, limit_rad);
  } else if (feedback && !feedback->status().have_estimate) {
    // Closed loop before the first estimate: the truck waits, hinge held.
  } else {
    // Open loop the follower steers on the truck's own pose; closed loop on the estimate.
    FollowerPose pose;
    pose.t_sec = time_sec;
    pose.p_WF_W = p_F.head<2>();
    pose.heading_rad = heading;
    pose.articulation_rad = MeasuredArticulation();
    pose.speed_mps = speed;
    const FollowerCommand cmd = follower->Update(feedback ? feedback->pose() : pose);
    articulation_cmd_rad = cmd.articulation_rad;
    speed_cmd = feedback ? std::min(cmd.speed_mps, feedback->status().speed_limit_mps) : cmd.speed_mps;
  }

  // Articulation servo: rate-limited velocity command, torque-limited by the motor's FMax.
  const double rate_max = DegToRad(opt.articulation.max_rate_deg_per_sec);
  const bool servo_on_estimate = feedback && feedback->status().have_estimate &&
                                 feedback_servo == ServoArticulation::kEstimate;
  const double rate_demand = opt.articulation.gain_per_sec *
                             (articulation_cmd_rad - (servo_on_estimate ? feedback->pose().articulation_rad : MeasuredArticulation()));
  const double rate_cmd = std::clamp(rate_demand, -rate_max, rate_max);
  if (!settling) peak_rate_demand_rad_per_sec = std::max(peak_rate_demand_rad_per_sec, std::abs(rate_demand));
  if (opt.oscillation.enabled) {
    dJointSetUniversalParam(joint, dParamVel, rate_cmd);
    const double roll = dJointGetUniversalAngle2(joint);
    const double roll_rate = dJointGetUniversalAngle2Rate(joint);
    dJointAddUniversalTorques(joint, 0.0,
                              -opt.oscillation.stiffness_nm_per_rad * roll - opt.oscillation.damping_nm_s_per_rad * roll_rate);
  } else {
    dJointSetHingeParam(joint, dParamVel, rate_cmd);
  }

  UpdateSpeedControl(speed_cmd, speed, h_sec);
  speed_cmd_mps = speed_cmd;
  if (feedback && !settling) feedback->Advance(h_sec, speed_cmd, rate_cmd);
}

// Speed: the PI of SpeedController (route_follower.h) on the truck's own speed, from the grade
// the truck's wheels stand on. Standing still with a zero command parks the truck. A limit that
// keeps the speed off the command for drive.stall_detect_sec, or rolling backwards with drive
// applied, is a RunError: physics cannot hold the command there and a silent crawl backwards or
// runaway would corrupt the truth.
void TruckSimulation::Impl::UpdateSpeedControl(double speed_cmd, double speed, double h_sec) {
  if (settling || (speed_cmd <= 0.0 && std::abs(speed) < 0.1)) {
    const SpeedControlOutput parked = speed_control->Park();
    drive_force_n = parked.drive_force_n;
    brake_coefficient = parked.brake_coefficient;
    drive_saturated_sec = 0.0;
    brake_saturated_sec = 0.0;
    return;
  }
  // The grade the truck stands on (uphill > 0): the rise of each wheel's rolling direction on the
  // terrain, weighted by the wheel's load, so that m g sin is the gravity the drive must carry
  // even where the wheels stand on different grades (a heightfield). The sections' own frames
  // would add the tyres' static deflection (~0.2 deg nose down), which no grade is.
  const DriveOptions& d = opt.drive;
  const SpeedControlOutput out = speed_control->Update({speed_cmd, speed, load_weighted_sin_grade, h_sec});
  drive_force_n = out.drive_force_n;
  brake_coefficient = out.brake_coefficient;
  const double force = out.force_n;
  const double max_drive_n = out.max_drive_n;
  const double max_brake_n = out.max_brake_n;

  // Outcomes physics forbids: name the time and the terrain's grade along the heading under the
  // joint (what the scenario set; the sections' pitch adds the tyres' deflection).
  auto fail = [&](const std::string& what) {
    const Eigen::Vector3d p_J = JointPosition(kFront);
    const Eigen::Vector3d n_J = TerrainNormal(terrain, p_J.x(), p_J.y());
    const Eigen::Vector2d u = BodyRotation(body[kFront]).col(0).head<2>().normalized();
    const double grade_pct = -100.0 * (n_J.x() * u.x() + n_J.y() * u.y()) / n_J.z();
    std::ostringstream os;
    os << "truck cannot hold the commanded " << speed_cmd << " m/s at t = " << time_sec << " s on a "
       << (grade_pct >= 0 ? "+" : "") << grade_pct << " % grade: " << what;
    throw RunError(os.str());
  };
  if (force > 0.0 && speed < -0.1) {
    std::ostringstream os;
    os << "rolls backwards at " << speed << " m/s with drive applied (drive limit " << max_drive_n / 1000.0
       << " kN from truck.drive.max_drive_torque_nm and tyre grip, needed " << force / 1000.0 << " kN)";
    fail(os.str());
  }
  const bool drive_saturated = force >= max_drive_n && speed < 0.9 * speed_cmd;
  drive_saturated_sec = drive_saturated ? drive_saturated_sec + h_sec : 0.0;
  if (drive_saturated_sec > d.stall_detect_sec) {
    std::ostringstream os;
    os << "stalled at " << speed << " m/s, drive saturated for " << drive_saturated_sec << " s (limit "
       << max_drive_n / 1000.0 << " kN from truck.drive.max_drive_torque_nm and tyre grip, needed "
       << force / 1000.0 << " kN)";
    fail(os.str());
  }
  const bool brake_saturated = force <= -max_brake_n && speed > 1.1 * speed_cmd + 0.1;
  brake_saturated_sec = brake_saturated ? brake_saturated_sec + h_sec : 0.0;
  if (brake_saturated_sec > d.stall_detect_sec) {
    std::ostringstream os;
    os << "slides at " << speed << " m/s, brakes saturated for " << brake_saturated_sec << " s (limit "
       << max_brake_n / 1000.0 << " kN from truck.drive.brake_friction_coefficient and tyre grip, needed "
       << -force / 1000.0 << " kN)";
    fail(os.str());
  }
}

void TruckSimulation::Impl::AddContactsAndDrive(double h_sec) {
  contact_group.Empty();
  const TyreOptions& t = opt.tyre;
  const double h = h_sec;
  std::array<Eigen::Vector3d, kNumWheels> drive_at;   // contact point
  std::array<Eigen::Vector3d, kNumWheels> drive_dir;  // rolling direction
  std::array<double, kNumWheels> traction{};          // mu N from the last step, 0 = no contact
  const double r = opt.geometry.wheel_radius_m;
  // Soft contact from the wheel's vertical stiffness and damping: the tyre's, in series with the
  // front suspension on the front axle.
  auto soft = [&](double k, double c, double* erp, double* cfm) {
    *erp = h * k / (h * k + c);
    *cfm = 1.0 / (h * k + c);
  };
  double soft_erp, soft_cfm, front_erp, front_cfm;
  soft(t.vertical_stiffness_n_per_m, t.vertical_damping_n_s_per_m, &soft_erp, &soft_cfm);
  const SuspensionOptions& sus = opt.suspension;
  if (sus.front_stiffness_n_per_m > 0.0) {
    const double k = t.vertical_stiffness_n_per_m * sus.front_stiffness_n_per_m /
                     (t.vertical_stiffness_n_per_m + sus.front_stiffness_n_per_m);
    const double c = sus.front_damping_n_s_per_m > 0.0
                         ? t.vertical_damping_n_s_per_m * sus.front_damping_n_s_per_m /
                               (t.vertical_damping_n_s_per_m + sus.front_damping_n_s_per_m)
                         : t.vertical_damping_n_s_per_m;
    soft(k, c, &front_erp, &front_cfm);
  } else {
    front_erp = soft_erp;
    front_cfm = soft_cfm;
  }
  // Geometry of every wheel first: a walking beam gives the two wheels of a side the mean of
  // their penetrations, so they carry equal loads whatever the ground does under them.
  struct Geo {
    Eigen::Vector3d axle, n, p;
    double depth;
  };
  std::array<Geo, kNumWheels> geo;
  for (int w = 0; w < kNumWheels; ++w) {
    dBodyID b = body[wheels[w].section];
    dVector3 c_raw, a_raw;
    dBodyGetRelPointPos(b, wheels[w].p_cm_local.x(), wheels[w].p_cm_local.y(), wheels[w].p_cm_local.z(), c_raw);
    dBodyVectorToWorld(b, 0, 1, 0, a_raw);
    const Eigen::Vector3d c = ToEigen(c_raw);
    Geo& gw = geo[w];
    gw.axle = ToEigen(a_raw);
    gw.n = ground.Normal(c.x(), c.y());
    // Lowest point of the wheel disc towards the ground.
    const Eigen::Vector3d down = -(gw.n - gw.n.dot(gw.axle) * gw.axle).normalized();
    gw.p = c + r * down;
    gw.depth = (ground.Height(gw.p.x(), gw.p.y()) - gw.p.z()) * gw.n.z();
  }
  if (sus.walking_beam) {
    for (int side = 0; side < 2; ++side) {
      const double mean = 0.5 * (geo[2 + side].depth + geo[4 + side].depth);
      geo[2 + side].depth = mean;
      geo[4 + side].depth = mean;
    }
  }
  for (Wheel& wheel : wheels) {
    const int w = static_cast<int>(&wheel - wheels.data());
    dBodyID b = body[wheel.section];
    const Eigen::Vector3d& axle = geo[w].axle;
    const Eigen::Vector3d& n = geo[w].n;
    const Eigen::Vector3d& p = geo[w].p;
    const double depth = geo[w].depth;
    wheel.normal_force_n = wheel.in_contact ? ToEigen(wheel.feedback.f1).dot(n) : 0.0;
    wheel.in_contact = depth > 0.0;
    traction[w] = 0.0;
    if (!wheel.in_contact) continue;

    const Eigen::Vector3d fdir1 = axle.cross(n).normalized();  // rolling direction (forward)
    dVector3 v;
    dBodyGetPointVel(b, p.x(), p.y(), p.z(), v);
    // Floored at 1 cm/s: at standstill exactly rigid lateral rows are redundant and break the LCP.
    const double v_roll = std::max(std::abs(ToEigen(v).dot(fdir1)), 0.01);

    dContact contact{};
    contact.surface.mode =
        dContactFDir1 | dContactMu2 | dContactSlip1 | dContactSlip2 | dContactSoftERP | dContactSoftCFM | dContactApprox1;
    contact.surface.mu = t.rolling_resistance + brake_coefficient;
    contact.surface.mu2 = t.friction_coefficient;
    // Load from the previous step, floored so a wheel touching down is not frictionless.
    const double load_n = std::max(wheel.normal_force_n, 0.2 * nominal_wheel_load_n);
    contact.surface.slip2 = v_roll / (t.cornering_coefficient_per_rad * load_n);
    // A tiny longitudinal creep (1e-4 m/s at the nominal load) regularises the six rolling-direction
    // friction rows, which are redundant on two bodies and made dWorldStep's LCP fail.
    contact.surface.slip1 = 1e-4 / nominal_wheel_load_n;
    contact.surface.soft_erp = wheel.section == kFront ? front_erp : soft_erp;
    contact.surface.soft_cfm = wheel.section == kFront ? front_cfm : soft_cfm;
    for (int k = 0; k < 3; ++k) {
      contact.geom.pos[k] = p[k];
      contact.geom.normal[k] = n[k];
      contact.fdir1[k] = fdir1[k];
    }
    contact.geom.depth = depth;
    dJointID cj = dJointCreateContact(world.get(), contact_group.get(), &contact);
    dJointAttach(cj, b, nullptr);
    dJointSetFeedback(cj, &wheel.feedback);

    traction[w] = t.friction_coefficient * std::max(wheel.normal_force_n, 0.0);
    drive_at[w] = p;
    drive_dir[w] = fdir1;
  }

  double load_sum = 0.0, weighted_sin = 0.0;
  for (int w = 0; w < kNumWheels; ++w) {
    if (!wheels[w].in_contact) continue;
    const double load = std::max(wheels[w].normal_force_n, 0.0);
    load_sum += load;
    weighted_sin += load * drive_dir[w].z();
  }
  load_weighted_sin_grade = load_sum > 0.0 ? weighted_sin / load_sum : 0.0;

  // Drive: equal shares over the wheels in contact; a share beyond a wheel's traction goes to the
  // others (differential locks), so only the total grip limits the drive.
  std::array<double, kNumWheels> share{};
  std::array<bool, kNumWheels> open{};
  int num_open = 0;
  for (int w = 0; w < kNumWheels; ++w) {
    open[w] = wheels[w].in_contact;
    num_open += open[w] ? 1 : 0;
  }
  double remaining = drive_force_n;
  while (num_open > 0 && remaining > 0.0) {
    const double equal = remaining / num_open;
    bool capped = false;
    for (int w = 0; w < kNumWheels; ++w) {
      if (open[w] && traction[w] < equal) {
        share[w] = traction[w];
        remaining -= traction[w];
        open[w] = false;
        --num_open;
        capped = true;
      }
    }
    if (capped) continue;
    for (int w = 0; w < kNumWheels; ++w) {
      if (open[w]) share[w] = equal;
    }
    break;
  }
  for (int w = 0; w < kNumWheels; ++w) {
    const double f = share[w];
    if (f <= 0.0) continue;
    const Eigen::Vector3d& p = drive_at[w];
    const Eigen::Vector3d& u = drive_dir[w];
    dBodyAddForceAtPos(body[wheels[w].section], f * u.x(), f * u.y(), f * u.z(), p.x(), p.y(), p.z());
  }
}

// The cab mounts: spring-dampers between the cab's and the front body's mount centre M, along and
// about the front frame's axes, with the cab's weight as preload (front frame z), so the nominal
// pose is the equilibrium on level ground. Equal and opposite at one point: no spurious couple.
void TruckSimulation::Impl::ApplyCabMount() {
  if (cab == nullptr) return;
  const CabOptions& c = opt.cab;
  dBodyID front = body[kFront];
  const Eigen::Matrix3d R_f = BodyRotation(front);
  const Eigen::Matrix3d R_c = BodyRotation(cab);
  dVector3 pf, pc, vf, vc;
  dBodyGetRelPointPos(front, p_FM_front.x(), p_FM_front.y(), p_FM_front.z(), pf);
  dBodyGetRelPointPos(cab, p_CM_cab.x(), p_CM_cab.y(), p_CM_cab.z(), pc);
  dBodyGetRelPointVel(front, p_FM_front.x(), p_FM_front.y(), p_FM_front.z(), vf);
  dBodyGetRelPointVel(cab, p_CM_cab.x(), p_CM_cab.y(), p_CM_cab.z(), vc);
  const Eigen::Vector3d d_F = R_f.transpose() * (ToEigen(pc) - ToEigen(pf));
  const Eigen::Vector3d dd_F = R_f.transpose() * (ToEigen(vc) - ToEigen(vf));
  Eigen::Vector3d f_F(0.0, 0.0, c.mass_kg * opt.physics.gravity_mps2);
  const Eigen::Matrix3d R_fc = R_f.transpose() * R_c;
  // Small-angle rotation vector of the cab against the front frame, and the relative rate.
  const Eigen::Vector3d theta_F = 0.5 * Eigen::Vector3d(R_fc(2, 1) - R_fc(1, 2), R_fc(0, 2) - R_fc(2, 0), R_fc(1, 0) - R_fc(0, 1));
  const Eigen::Vector3d w_F = R_f.transpose() * (ToEigen(dBodyGetAngularVel(cab)) - ToEigen(dBodyGetAngularVel(front)));
  Eigen::Vector3d tau_F;
  for (int a = 0; a < 3; ++a) {
    f_F[a] -= c.stiffness_n_per_m[a] * d_F[a] + c.damping_n_s_per_m[a] * dd_F[a];
    tau_F[a] = -c.rotational_stiffness_nm_per_rad[a] * theta_F[a] - c.rotational_damping_nm_s_per_rad[a] * w_F[a];
  }
  const Eigen::Vector3d f_W = R_f * f_F;
  const Eigen::Vector3d tau_W = R_f * tau_F;
  dBodyAddForceAtPos(cab, f_W.x(), f_W.y(), f_W.z(), pc[0], pc[1], pc[2]);
  dBodyAddForceAtPos(front, -f_W.x(), -f_W.y(), -f_W.z(), pc[0], pc[1], pc[2]);
  dBodyAddTorque(cab, tau_W.x(), tau_W.y(), tau_W.z());
  dBodyAddTorque(front, -tau_W.x(), -tau_W.y(), -tau_W.z());
}

void TruckSimulation::Impl::Step(double h_sec) {
  UpdateControls(h_sec);
  AddContactsAndDrive(h_sec);
  ApplyCabMount();
  if (opt.physics.stepper == Stepper::kQuickStep) {
    dRandSetSeed(0);  // QuickStep shuffles constraints with ODE's global generator
    dWorldQuickStep(world.get(), h_sec);
  } else {
    dWorldStep(world.get(), h_sec);
  }
}

void TruckSimulation::Impl::CheckState() const {
  const char* names[2] = {"front", "rear"};
  auto fail = [&](const std::string& what) {
    std::ostringstream os;
    os << "truck simulation blew up at t = " << time_sec << " s: " << what;
    throw RunError(os.str());
  };
  const double cos_tilt = std::cos(DegToRad(opt.physics.max_tilt_deg));
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3d p = ToEigen(dBodyGetPosition(body[s]));
    const Eigen::Vector3d v = ToEigen(dBodyGetLinearVel(body[s]));
    const Eigen::Vector3d w = ToEigen(dBodyGetAngularVel(body[s]));
    const Eigen::Matrix3d R = BodyRotation(body[s]);
    if (!p.allFinite() || !v.allFinite() || !w.allFinite() || !R.allFinite()) {
      fail(std::string(names[s]) + " section state is not finite");
    }
    if (v.norm() > opt.physics.max_speed_mps) {
      std::ostringstream os;
      os << names[s] << " section speed " << v.norm() << " m/s exceeds physics.max_speed_mps = "
         << opt.physics.max_speed_mps;
      fail(os.str());
    }
    if (R(2, 2) < cos_tilt) {
      std::ostringstream os;
      os << names[s] << " section tilted " << RadToDeg(std::acos(std::clamp(R(2, 2), -1.0, 1.0)))
         << " deg from upright (flipped; physics.max_tilt_deg = " << opt.physics.max_tilt_deg << ")";
      fail(os.str());
    }
  }
  if (cab != nullptr) {
    const Eigen::Vector3d p = ToEigen(dBodyGetPosition(cab));
    const Eigen::Vector3d v = ToEigen(dBodyGetLinearVel(cab));
    const Eigen::Vector3d w = ToEigen(dBodyGetAngularVel(cab));
    if (!p.allFinite() || !v.allFinite() || !w.allFinite()) fail("cab state is not finite");
  }
}

void TruckSimulation::CheckOptions(const TruckOptions& truck, const TerrainOptions& terrain, const RouteOptions& route) {
  std::string why;
  if (!truck.IsValid(&why)) throw InputError("truck." + why);
  if (!terrain.IsValid(&why)) throw InputError("terrain." + why);
  if (!route.IsValid(&why)) throw InputError("route." + why);
  std::string layout_why;
  if (!truck.antennas.IsValid(&layout_why)) throw InputError("truck.antennas: " + layout_why);
  // The route's tightest curvature must be reachable inside the articulation limit (with a
  // margin so the follower can correct errors).
  const double limit_rad = DegToRad(truck.articulation.limit_deg);
  auto check_radius = [&](const char* key, double radius_m) {
    const double gamma = ArticulationForCurvature(1.0 / radius_m, truck.geometry.l_f_m, truck.geometry.l_r_m);
    if (!std::isfinite(gamma) || gamma > 0.8 * limit_rad) {
      std::ostringstream os;
      os << "route." << key << ": " << radius_m << " m needs "
         << (std::isfinite(gamma) ? RadToDeg(gamma) : 90.0) << " deg articulation, more than 80% of "
         << "truck.articulation.limit_deg = " << truck.articulation.limit_deg;
      throw InputError(os.str());
    }
  };
  if (route.kind == RouteKind::kFigure8) check_radius("figure8_lobe_radius_m", route.figure8_lobe_radius_m);
  if (route.kind == RouteKind::kCircle) check_radius("circle_radius_m", route.circle_radius_m);
}

TruckSimulation::TruckSimulation(const TruckOptions& truck, const TerrainOptions& terrain, const RouteOptions& route) {
  CheckOptions(truck, terrain, route);
  impl_ = std::make_unique<Impl>(truck, terrain, route);
  impl_->CheckState();
}

TruckSimulation::~TruckSimulation() = default;

void TruckSimulation::AdvanceTo(double t_sec) {
  Impl& s = *impl_;
  const double dt = s.opt.physics.step_sec;
  // Whole steps on the grid k * dt, then (if t is off the grid) one shorter step that lands on t
  // exactly; the next call first completes the interrupted grid step. On-grid times (the usual
  // case) take exactly the steps they always did.
  const auto target_steps = static_cast<std::uint64_t>(std::max(0.0, std::floor(t_sec / dt + 1e-9)));
  auto step = [&](double h) {
    if (s.inject_nan) {
      dBodySetLinearVel(s.body[kFront], std::numeric_limits<double>::quiet_NaN(), 0, 0);
      s.inject_nan = false;
      // ODE asserts (aborts) on a non-finite state, so a corrupted state must be caught before
      // stepping; genuine blow-ups of the step itself are caught after it.
      s.CheckState();
    }
    s.Step(h);
    ++s.all_steps;
  };
  while (s.steps < target_steps) {
    const double next_grid = static_cast<double>(s.steps + 1) * dt;
    step(s.on_grid ? dt : next_grid - s.time_sec);
    ++s.steps;
    s.on_grid = true;
    s.time_sec = static_cast<double>(s.steps) * dt;
    s.CheckState();
  }
  // Off the grid by more than a negligible sliver (1e-9 steps): step to t itself.
  if (t_sec - s.time_sec > 1e-9 * dt) {
    step(t_sec - s.time_sec);
    s.on_grid = false;
    s.time_sec = t_sec;
    s.CheckState();
  }
}

TruthSample TruckSimulation::Truth() const {
  const Impl& s = *impl_;
  TruthSample truth;
  truth.t_sec = s.time_sec;
  const Eigen::Matrix3d R_f = BodyRotation(s.body[kFront]);
  const Eigen::Matrix3d R_r = BodyRotation(s.body[kRear]);
  truth.X_WF = Eigen::Isometry3d::Identity();
  truth.X_WF.linear() = R_f;
  truth.X_WF.translation() = s.JointPosition(kFront);
  truth.X_WR = Eigen::Isometry3d::Identity();
  truth.X_WR.linear() = R_r;
  truth.X_WR.translation() = s.JointPosition(kRear);
  for (int i = 0; i < kNumAntennas; ++i) {
    truth.p_WA_W[i] = (AntennaLayout::OnFront(i) ? truth.X_WF : truth.X_WR) * s.opt.antennas.p_JA(i);
  }
  if (s.cab != nullptr) {
    const Eigen::Matrix3d R_c = BodyRotation(s.cab);
    const Eigen::Vector3d p_c = ToEigen(dBodyGetPosition(s.cab));
    for (int i = 0; i < kNumAntennas; ++i) {
      if (s.opt.cab.Carries(i)) truth.p_WA_W[i] = p_c + R_c * s.p_CA_cab[i];
    }
  }
  // Heading and articulation by the one definition the estimator uses (core/truck_state.h), so
  // they are the truck's for any layout; the control point is the joint itself.
  const TruckState state = TruckStateFromAntennas(truth.p_WA_W, s.opt.antennas, ControlPointRotation::kYaw);
  truth.heading_rad = state.heading_rad;
  truth.heading_rear_rad = state.heading_rear_rad;
  truth.articulation_rad = state.articulation_rad;
  truth.antenna_azimuth_12_rad = state.antenna_azimuth_12_rad;
  truth.antenna_azimuth_diff_rad = state.antenna_azimuth_diff_rad;
  truth.p_WC_W = truth.X_WF.translation();
  dVector3 v;
  const Eigen::Vector3d& j = truth.p_WC_W;
  dBodyGetPointVel(s.body[kFront], j.x(), j.y(), j.z(), v);
  truth.v_WF_W = ToEigen(v);
  truth.speed_mps = truth.v_WF_W.dot(R_f.col(0));
  return truth;
}

double TruckSimulation::time_sec() const { return impl_->time_sec; }
std::uint64_t TruckSimulation::physics_steps() const { return impl_->all_steps; }
std::vector<Eigen::Vector2d> TruckSimulation::ReferencePath() const { return impl_->path.points_W; }

void TruckSimulation::SetManualCommand(double speed_mps, double articulation_rad) {
  impl_->manual = true;
  impl_->manual_speed_mps = speed_mps;
  impl_->manual_articulation_rad = articulation_rad;
}
void TruckSimulation::ClearManualCommand() { impl_->manual = false; }

Eigen::Vector3d TruckSimulation::FrontAxleCentre() const {
  const Eigen::Matrix3d R_f = BodyRotation(impl_->body[kFront]);
  const GeometryOptions& g = impl_->opt.geometry;
  return impl_->JointPosition(kFront) + R_f * Eigen::Vector3d(g.l_f_m, 0.0, g.wheel_radius_m - g.joint_height_m);
}

double TruckSimulation::articulation_command_rad() const { return impl_->articulation_cmd_rad; }

void TruckSimulation::EnableClosedLoop(const ClosedLoopOptions& options) {
  impl_->feedback = std::make_unique<EstimateFeedback>(options, impl_->opt.geometry, impl_->route.speed_mps);
  impl_->feedback_servo = options.servo_articulation;
}
void TruckSimulation::DeliverEstimate(const StateEstimate& estimate) {
  if (impl_->feedback) impl_->feedback->Deliver(estimate);
}
const FeedbackStatus* TruckSimulation::closed_loop_status() const {
  return impl_->feedback ? &impl_->feedback->status() : nullptr;
}
TruckSimulation::ControlSample TruckSimulation::TakeControlSample() {
  ControlSample c{impl_->speed_cmd_mps, impl_->articulation_cmd_rad, impl_->peak_rate_demand_rad_per_sec};
  impl_->peak_rate_demand_rad_per_sec = 0.0;
  return c;
}
void TruckSimulation::InjectNanForTest() { impl_->inject_nan = true; }

}  // namespace adt::sim

#include "sim/truck/truck_simulation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/angles.h"
#include "core/error.h"
#include "core/truck_state.h"
#include "sim/truck/ode_handles.h"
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

  void Step();
  void UpdateControls();
  void AddContactsAndDrive();
  void CheckState() const;
  Eigen::Vector3d JointPosition(int section) const;
  double MeasuredArticulation() const;

  TruckOptions opt;
  TerrainOptions terrain;
  RouteOptions route;
  adt::sim::ReferencePath path;

  ode::World world;
  ode::JointGroup contact_group;
  dBodyID body[2] = {nullptr, nullptr};
  dJointID joint = nullptr;  // hinge, or universal when oscillation is enabled
  std::array<Wheel, kNumWheels> wheels;
  Eigen::Vector3d p_Jcm_local[2];  // body COM relative to J in the section frame
  double total_mass_kg = 0.0;
  double nominal_wheel_load_n = 0.0;  // mean static load of one wheel

  // Controls.
  bool manual = false;
  double manual_speed_mps = 0.0;
  double manual_articulation_rad = 0.0;
  double speed_integral = 0.0;
  int nearest_index = 0;
  double articulation_cmd_rad = 0.0;
  double drive_force_per_wheel_n = 0.0;
  double brake_fraction = 1.0;
  bool settling = true;

  std::uint64_t steps = 0;
  double time_sec = 0.0;
  bool inject_nan = false;
};

TruckSimulation::Impl::Impl(const TruckOptions& truck_in, const TerrainOptions& terrain_in,
                            const RouteOptions& route_in)
    : opt(truck_in), terrain(terrain_in), route(route_in) {
  path = BuildReferencePath(route);
  const GeometryOptions& g = opt.geometry;
  const MassOptions& m = opt.mass;

  dWorldID w = world.get();
  dWorldSetGravity(w, 0, 0, -opt.physics.gravity_mps2);
  dWorldSetQuickStepNumIterations(w, opt.physics.quick_step_iterations);
  dWorldSetAutoDisableFlag(w, 0);

  // Masses: boxes about each section's COM; the payload is merged into the rear body.
  dMass mass_front;
  dMassSetBoxTotal(&mass_front, m.front_mass_kg, m.front_box_m[0], m.front_box_m[1], m.front_box_m[2]);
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
  total_mass_kg = mass_front.mass + mass_rear.mass;
  nominal_wheel_load_n = total_mass_kg * opt.physics.gravity_mps2 / kNumWheels;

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
  const Eigen::Vector3d n = TerrainNormal(terrain, p_mid.x(), p_mid.y());
  Eigen::Vector3d x_axis(std::cos(heading), std::sin(heading), 0.0);
  x_axis = (x_axis - x_axis.dot(n) * n).normalized();
  Eigen::Matrix3d R0;
  R0.col(0) = x_axis;
  R0.col(1) = n.cross(x_axis);
  R0.col(2) = n;
  const double sink_m = total_mass_kg * opt.physics.gravity_mps2 / (kNumWheels * opt.tyre.vertical_stiffness_n_per_m);
  const double ground_J = TerrainHeight(terrain, p_J0_xy.x(), p_J0_xy.y());
  const Eigen::Vector3d p_J0(p_J0_xy.x(), p_J0_xy.y(), ground_J + (g.joint_height_m - sink_m) / n.z());

  dMass* masses[2] = {&mass_front, &mass_rear};
  for (int s = 0; s < 2; ++s) {
    body[s] = dBodyCreate(w);
    dBodySetMass(body[s], masses[s]);
    const Eigen::Vector3d p = p_J0 + R0 * p_Jcm_local[s];
    dBodySetPosition(body[s], p.x(), p.y(), p.z());
    SetBodyRotation(body[s], R0);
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
  for (std::uint64_t i = 0; i < settle_steps; ++i) Step();
  for (int s = 0; s < 2; ++s) {
    dBodySetLinearVel(body[s], 0, 0, 0);
    dBodySetAngularVel(body[s], 0, 0, 0);
  }
  settling = false;
  steps = 0;
  time_sec = 0.0;
  speed_integral = 0.0;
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

void TruckSimulation::Impl::UpdateControls() {
  const Eigen::Matrix3d R_f = BodyRotation(body[kFront]);
  const double heading = Yaw(R_f);
  const Eigen::Vector3d p_F = JointPosition(kFront) + R_f * Eigen::Vector3d(opt.geometry.l_f_m, 0, 0);
  dVector3 v;
  dBodyGetPointVel(body[kFront], p_F.x(), p_F.y(), p_F.z(), v);
  const double speed = ToEigen(v).dot(R_f.col(0));
  const double limit_rad = DegToRad(opt.articulation.limit_deg);

  double speed_cmd = 0.0;
  if (settling) {
    articulation_cmd_rad = 0.0;
  } else if (manual) {
    speed_cmd = manual_speed_mps;
    articulation_cmd_rad = std::clamp(manual_articulation_rad, -limit_rad, limit_rad);
  } else {
    // Nearest path point: a local search ahead of the last one keeps the follower on its branch
    // where the figure-8 crosses itself.
    const auto& pts = path.points_W;
    const int n = static_cast<int>(pts.size());
    const Eigen::Vector2d p = p_F.head<2>();
    int best = nearest_index;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (int di = -20; di <= 300; ++di) {
      int i = nearest_index + di;
      if (path.closed) {
        i = ((i % n) + n) % n;
      } else if (i < 0 || i >= n) {
        continue;
      }
      const double d2 = (pts[i] - p).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    nearest_index = best;
    // Lookahead point at arc length lookahead_m ahead (beyond the end: along the last tangent).
    double remaining_lookahead = route.lookahead_m;
    int i = best;
    Eigen::Vector2d target = pts[i];
    bool reached_end = false;
    while (remaining_lookahead > 0.0) {
      int next = i + 1;
      if (next >= n) {
        if (!path.closed) {
          reached_end = true;
          break;
        }
        next = 0;
      }
      const double seg = (pts[next] - pts[i]).norm();
      if (seg >= remaining_lookahead) {
        target = pts[i] + (pts[next] - pts[i]) * (remaining_lookahead / seg);
        remaining_lookahead = 0.0;
      } else {
        remaining_lookahead -= seg;
        i = next;
        target = pts[i];
      }
    }
    if (reached_end) {
      const Eigen::Vector2d tangent = (pts[n - 1] - pts[n - 2]).normalized();
      target = pts[n - 1] + tangent * remaining_lookahead;
    }
    const Eigen::Vector2d d = target - p;
    const double c = std::cos(heading), s = std::sin(heading);
    const double y_local = -s * d.x() + c * d.y();
    const double curvature = 2.0 * y_local / std::max(d.squaredNorm(), 1e-6);
    double gamma = ArticulationForCurvature(curvature, opt.geometry.l_f_m, opt.geometry.l_r_m);
    if (!std::isfinite(gamma)) gamma = curvature > 0 ? limit_rad : -limit_rad;
    articulation_cmd_rad = std::clamp(gamma, -limit_rad, limit_rad);

    if (route.kind != RouteKind::kStatic) {
      speed_cmd = route.speed_mps;
      if (!path.closed) {
        // Remaining arc length from the nearest point (point spacing <= 0.1 m).
        const double remaining = (n - 1 - best) * (path.length_m / std::max(n - 1, 1));
        speed_cmd = std::min(speed_cmd, std::sqrt(2.0 * route.stop_decel_mps2 * std::max(remaining - 0.5, 0.0)));
      }
    }
  }

  // Articulation servo: rate-limited velocity command, torque-limited by the motor's FMax.
  const double rate_max = DegToRad(opt.articulation.max_rate_deg_per_sec);
  const double rate_cmd =
      std::clamp(opt.articulation.gain_per_sec * (articulation_cmd_rad - MeasuredArticulation()), -rate_max, rate_max);
  if (opt.oscillation.enabled) {
    dJointSetUniversalParam(joint, dParamVel, rate_cmd);
    const double roll = dJointGetUniversalAngle2(joint);
    const double roll_rate = dJointGetUniversalAngle2Rate(joint);
    dJointAddUniversalTorques(joint, 0.0,
                              -opt.oscillation.stiffness_nm_per_rad * roll - opt.oscillation.damping_nm_s_per_rad * roll_rate);
  } else {
    dJointSetHingeParam(joint, dParamVel, rate_cmd);
  }

  // Speed: PI on the commanded acceleration plus a rolling-resistance feed-forward; negative
  // force demands become brake friction. Standing still with a zero command parks the truck.
  const double g = opt.physics.gravity_mps2;
  if (settling || (speed_cmd <= 0.0 && std::abs(speed) < 0.1)) {
    speed_integral = 0.0;
    drive_force_per_wheel_n = 0.0;
    brake_fraction = 1.0;
    return;
  }
  const double error = speed_cmd - speed;
  const double dt = opt.physics.step_sec;
  const DriveOptions& d = opt.drive;
  double accel = d.speed_kp_per_sec * error + d.speed_ki_per_sec2 * speed_integral;
  if (std::abs(accel) < d.max_accel_mps2 || accel * error < 0.0) speed_integral += error * dt;  // anti-windup
  accel = std::clamp(accel, -d.max_accel_mps2, d.max_accel_mps2);
  const double force = total_mass_kg * (accel + opt.tyre.rolling_resistance * g);
  if (force >= 0.0) {
    const double max_force = d.max_drive_torque_nm / opt.geometry.wheel_radius_m;
    drive_force_per_wheel_n = std::min(force, max_force) / kNumWheels;
    brake_fraction = 0.0;
  } else {
    drive_force_per_wheel_n = 0.0;
    brake_fraction = d.brake_friction_coefficient > 0.0
                         ? std::min(1.0, -force / (d.brake_friction_coefficient * total_mass_kg * g))
                         : 0.0;
  }
}

void TruckSimulation::Impl::AddContactsAndDrive() {
  contact_group.Empty();
  const TyreOptions& t = opt.tyre;
  const double h = opt.physics.step_sec;
  const double r = opt.geometry.wheel_radius_m;
  const double soft_erp = h * t.vertical_stiffness_n_per_m / (h * t.vertical_stiffness_n_per_m + t.vertical_damping_n_s_per_m);
  const double soft_cfm = 1.0 / (h * t.vertical_stiffness_n_per_m + t.vertical_damping_n_s_per_m);
  for (Wheel& wheel : wheels) {
    dBodyID b = body[wheel.section];
    dVector3 c_raw, a_raw;
    dBodyGetRelPointPos(b, wheel.p_cm_local.x(), wheel.p_cm_local.y(), wheel.p_cm_local.z(), c_raw);
    dBodyVectorToWorld(b, 0, 1, 0, a_raw);
    const Eigen::Vector3d c = ToEigen(c_raw);
    const Eigen::Vector3d axle = ToEigen(a_raw);
    const Eigen::Vector3d n = TerrainNormal(terrain, c.x(), c.y());
    // Lowest point of the wheel disc towards the ground.
    const Eigen::Vector3d down = -(n - n.dot(axle) * axle).normalized();
    const Eigen::Vector3d p = c + r * down;
    const double depth = (TerrainHeight(terrain, p.x(), p.y()) - p.z()) * n.z();
    wheel.normal_force_n = wheel.in_contact ? ToEigen(wheel.feedback.f1).dot(n) : 0.0;
    wheel.in_contact = depth > 0.0;
    if (!wheel.in_contact) continue;

    const Eigen::Vector3d fdir1 = axle.cross(n).normalized();  // rolling direction (forward)
    dVector3 v;
    dBodyGetPointVel(b, p.x(), p.y(), p.z(), v);
    // Floored at 1 cm/s: at standstill exactly rigid lateral rows are redundant and break the LCP.
    const double v_roll = std::max(std::abs(ToEigen(v).dot(fdir1)), 0.01);

    dContact contact{};
    contact.surface.mode =
        dContactFDir1 | dContactMu2 | dContactSlip1 | dContactSlip2 | dContactSoftERP | dContactSoftCFM | dContactApprox1;
    contact.surface.mu = t.rolling_resistance + brake_fraction * opt.drive.brake_friction_coefficient;
    contact.surface.mu2 = t.friction_coefficient;
    // Load from the previous step, floored so a wheel touching down is not frictionless.
    const double load_n = std::max(wheel.normal_force_n, 0.2 * nominal_wheel_load_n);
    contact.surface.slip2 = v_roll / (t.cornering_coefficient_per_rad * load_n);
    // A tiny longitudinal creep (1e-4 m/s at the nominal load) regularises the six rolling-direction
    // friction rows, which are redundant on two bodies and made dWorldStep's LCP fail.
    contact.surface.slip1 = 1e-4 / nominal_wheel_load_n;
    contact.surface.soft_erp = soft_erp;
    contact.surface.soft_cfm = soft_cfm;
    for (int k = 0; k < 3; ++k) {
      contact.geom.pos[k] = p[k];
      contact.geom.normal[k] = n[k];
      contact.fdir1[k] = fdir1[k];
    }
    contact.geom.depth = depth;
    dJointID cj = dJointCreateContact(world.get(), contact_group.get(), &contact);
    dJointAttach(cj, b, nullptr);
    dJointSetFeedback(cj, &wheel.feedback);

    // Drive force at the contact, limited by the traction this wheel had last step.
    const double traction = t.friction_coefficient * std::max(wheel.normal_force_n, 0.0);
    const double f = std::min(drive_force_per_wheel_n, traction);
    if (f > 0.0) dBodyAddForceAtPos(b, f * fdir1.x(), f * fdir1.y(), f * fdir1.z(), p.x(), p.y(), p.z());
  }
}

void TruckSimulation::Impl::Step() {
  UpdateControls();
  AddContactsAndDrive();
  if (opt.physics.stepper == Stepper::kQuickStep) {
    dRandSetSeed(0);  // QuickStep shuffles constraints with ODE's global generator
    dWorldQuickStep(world.get(), opt.physics.step_sec);
  } else {
    dWorldStep(world.get(), opt.physics.step_sec);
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
}

TruckSimulation::TruckSimulation(const TruckOptions& truck, const TerrainOptions& terrain, const RouteOptions& route) {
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
  impl_ = std::make_unique<Impl>(truck, terrain, route);
  impl_->CheckState();
}

TruckSimulation::~TruckSimulation() = default;

void TruckSimulation::AdvanceTo(double t_sec) {
  Impl& s = *impl_;
  const double dt = s.opt.physics.step_sec;
  const auto target_steps = static_cast<std::uint64_t>(std::max(0.0, std::floor(t_sec / dt + 1e-9)));
  while (s.steps < target_steps) {
    if (s.inject_nan) {
      dBodySetLinearVel(s.body[kFront], std::numeric_limits<double>::quiet_NaN(), 0, 0);
      s.inject_nan = false;
      // ODE asserts (aborts) on a non-finite state, so a corrupted state must be caught before
      // stepping; genuine blow-ups of the step itself are caught after it.
      s.CheckState();
    }
    s.Step();
    ++s.steps;
    s.time_sec = static_cast<double>(s.steps) * dt;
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
std::uint64_t TruckSimulation::physics_steps() const { return impl_->steps; }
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
void TruckSimulation::InjectNanForTest() { impl_->inject_nan = true; }

}  // namespace adt::sim

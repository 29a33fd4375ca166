#include "sim/truck/route_follower.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "core/polyline.h"

namespace adt::sim {

namespace {
constexpr std::array<EnumName<DegradedReaction>, 3> kDegradedReactionNames = {
    {{DegradedReaction::kHold, "hold"}, {DegradedReaction::kCrawl, "crawl"}, {DegradedReaction::kStop, "stop"}}};
constexpr std::array<EnumName<ServoArticulation>, 2> kServoArticulationNames = {
    {{ServoArticulation::kEstimate, "estimate"}, {ServoArticulation::kHingeSensor, "hinge_sensor"}}};
}  // namespace

std::span<const EnumName<DegradedReaction>> EnumNames(DegradedReaction) { return kDegradedReactionNames; }
std::span<const EnumName<ServoArticulation>> EnumNames(ServoArticulation) { return kServoArticulationNames; }

Eigen::Vector2d FrontAxleFromControlPoint(const Eigen::Vector3d& p_WC_W, double heading_rad, double l_f_m) {
  return p_WC_W.head<2>() + l_f_m * Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad));
}

RouteFollower::RouteFollower(ReferencePath path, const RouteOptions& route, const GeometryOptions& geometry,
                             double articulation_limit_rad)
    : path_(std::move(path)),
      route_(route),
      geometry_(geometry),
      limit_rad_(articulation_limit_rad),
      max_segment_m_(MaxSegmentLength(path_.points_W, path_.closed)) {
  const auto& pts = path_.points_W;
  segment_m_.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) segment_m_[i] = (pts[i + 1 == pts.size() ? 0 : i + 1] - pts[i]).norm();
}

FollowerCommand RouteFollower::Update(const FollowerPose& pose) {
  FollowerCommand cmd;
  const auto& pts = path_.points_W;
  const int n = static_cast<int>(pts.size());
  const Eigen::Vector2d& p = pose.p_WF_W;
  int best = nearest_index_;
  double best_d2 = std::numeric_limits<double>::infinity();
  // Window [nearest - 20, nearest + 300] in this order (the first of equal distances wins), as
  // runs of consecutive indices: the follower runs at every physics step, and a modulo per point
  // cost more than the distances themselves.
  // Far points are skipped without changing the answer: point i + m is at least
  // |p - pts[i]| - m * max_segment_m_ from p, so while that stays above a distance some point of
  // the window has (the last nearest point's, or the best so far; 1e-9 relative and 1e-9 m
  // margins, far beyond rounding) it is not the window's nearest, nor tied with it.
  const double step_m = max_segment_m_ * (1.0 + 1e-9);
  const double last_d2 = nearest_index_ < n ? (pts[nearest_index_] - p).squaredNorm()
                                            : std::numeric_limits<double>::infinity();
  auto scan = [&](int from, int to) {  // indices [from, to), all inside the path
    for (int i = from; i < to; ++i) {
      const double d2 = (pts[i] - p).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
      if (!(step_m > 0.0)) continue;
      const double gap_m = std::sqrt(d2) - (std::sqrt(std::min(best_d2, last_d2)) * (1.0 + 1e-9) + 1e-9);
      const double skip = std::min(gap_m / step_m - 1.0, static_cast<double>(to - i));
      if (skip >= 1.0) i += static_cast<int>(skip);
    }
  };
  constexpr int kBehind = 20, kAhead = 300;
  int k = nearest_index_ - kBehind;
  const int end = nearest_index_ + kAhead + 1;
  if (!path_.closed) {
    scan(std::max(k, 0), std::min(end, n));
  } else {
    while (k < end) {
      const int i = ((k % n) + n) % n;
      const int run = std::min(end - k, n - i);
      scan(i, i + run);
      k += run;
    }
  }
  nearest_index_ = best;
  // Lookahead point at arc length lookahead_m ahead (beyond the end: along the last tangent).
  double remaining_lookahead = route_.lookahead_m;
  int i = best;
  Eigen::Vector2d target = pts[i];
  bool reached_end = false;
  while (remaining_lookahead > 0.0) {
    int next = i + 1;
    if (next >= n) {
      if (!path_.closed) {
        reached_end = true;
        break;
      }
      next = 0;
    }
    const double seg = segment_m_[i];  // (pts[next] - pts[i]).norm()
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
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  const double y_local = -s * d.x() + c * d.y();
  const double curvature = 2.0 * y_local / std::max(d.squaredNorm(), 1e-6);
  double gamma = ArticulationForCurvature(curvature, geometry_.l_f_m, geometry_.l_r_m);
  if (!std::isfinite(gamma)) gamma = curvature > 0 ? limit_rad_ : -limit_rad_;
  cmd.articulation_rad = std::clamp(gamma, -limit_rad_, limit_rad_);

  if (route_.kind != RouteKind::kStatic) {
    cmd.speed_mps = route_.speed_mps;
    if (!path_.closed) {
      // Remaining arc length from the nearest point (point spacing <= 0.1 m).
      const double remaining = (n - 1 - best) * (path_.length_m / std::max(n - 1, 1));
      cmd.speed_mps = std::min(cmd.speed_mps, std::sqrt(2.0 * route_.stop_decel_mps2 * std::max(remaining - 0.5, 0.0)));
    }
  }
  return cmd;
}

SpeedController::SpeedController(const TruckOptions& truck, double total_mass_kg)
    : drive_(truck.drive),
      friction_coefficient_(truck.tyre.friction_coefficient),
      rolling_resistance_(truck.tyre.rolling_resistance),
      wheel_radius_m_(truck.geometry.wheel_radius_m),
      gravity_mps2_(truck.physics.gravity_mps2),
      total_mass_kg_(total_mass_kg) {}

double SpeedController::MaxBrakeCoefficient() const {
  return std::clamp(friction_coefficient_ - rolling_resistance_, 0.0, drive_.brake_friction_coefficient);
}

SpeedControlOutput SpeedController::Park() {
  integral_ = 0.0;
  SpeedControlOutput out;
  out.brake_coefficient = MaxBrakeCoefficient();
  return out;
}

SpeedControlOutput SpeedController::Update(const SpeedControlInput& in) {
  SpeedControlOutput out;
  const double g = gravity_mps2_;
  const double sin_pitch = in.sin_grade;
  const double cos_pitch = std::sqrt(std::max(0.0, 1.0 - sin_pitch * sin_pitch));
  const double normal_n = total_mass_kg_ * g * cos_pitch;
  const double error = in.speed_cmd_mps - in.speed_mps;
  const DriveOptions& d = drive_;
  const double accel_raw = d.speed_kp_per_sec * error + d.speed_ki_per_sec2 * integral_;
  const double accel = std::clamp(accel_raw, -d.max_accel_mps2, d.max_accel_mps2);
  const double force = total_mass_kg_ * (accel + g * sin_pitch + rolling_resistance_ * g * cos_pitch);
  const double max_drive_n = std::min(d.max_drive_torque_nm / wheel_radius_m_, friction_coefficient_ * normal_n);
  const double max_brake_coefficient = MaxBrakeCoefficient();
  const double max_brake_n = max_brake_coefficient * normal_n;
  const bool drive_limited = accel_raw >= d.max_accel_mps2 || force >= max_drive_n;
  const bool brake_limited = accel_raw <= -d.max_accel_mps2 || force <= -max_brake_n;
  if ((!drive_limited && !brake_limited) || (drive_limited && error < 0.0) || (brake_limited && error > 0.0)) {
    integral_ += error * in.h_sec;  // anti-windup: hold the integral while a limit holds the output
  }
  if (force >= 0.0) {
    out.drive_force_n = std::min(force, max_drive_n);
    out.brake_coefficient = 0.0;
  } else {
    out.drive_force_n = 0.0;
    const double fraction =
        max_brake_coefficient > 0.0 ? std::min(1.0, -force / (max_brake_coefficient * total_mass_kg_ * g * cos_pitch))
                                    : 0.0;
    out.brake_coefficient = fraction * max_brake_coefficient;
  }
  out.force_n = force;
  out.max_drive_n = max_drive_n;
  out.max_brake_n = max_brake_n;
  return out;
}

// ---------------------------------------------------------------------------------------------

EstimateFeedback::EstimateFeedback(const ClosedLoopOptions& options, const GeometryOptions& geometry,
                                   double route_speed_mps)
    : options_(options), geometry_(geometry), route_speed_mps_(route_speed_mps) {
  status_.speed_limit_mps = route_speed_mps_;
}

// The kinematic articulated model of route.h: the front axle point moves along the heading at
// v, theta_f' = (v sin(gamma) + l_r gamma') / (l_f cos(gamma) + l_r), gamma' = the rate command.
void EstimateFeedback::Propagate(FollowerPose* pose, double h_sec, double speed_mps, double rate_rad_per_sec) const {
  if (!options_.propagate) return;
  const double l_f = geometry_.l_f_m, l_r = geometry_.l_r_m;
  const double gamma = pose->articulation_rad;
  const double heading_rate = (speed_mps * std::sin(gamma) + l_r * rate_rad_per_sec) / (l_f * std::cos(gamma) + l_r);
  // Midpoint heading over the step: second-order accurate on a turn.
  const double heading_mid = pose->heading_rad + 0.5 * heading_rate * h_sec;
  pose->p_WF_W += speed_mps * h_sec * Eigen::Vector2d(std::cos(heading_mid), std::sin(heading_mid));
  pose->heading_rad += heading_rate * h_sec;
  pose->articulation_rad += rate_rad_per_sec * h_sec;
  pose->speed_mps = speed_mps;
}

void EstimateFeedback::Deliver(const StateEstimate& e) {
  const bool articulation_needed = options_.servo_articulation == ServoArticulation::kEstimate;
  const bool usable = e.heading_valid && e.control_point_valid && (e.articulation_valid || !articulation_needed) &&
                      std::isfinite(e.heading_rad) && e.p_WC_W.allFinite() &&
                      (!articulation_needed || std::isfinite(e.articulation_rad));
  good_ = usable && !(options_.react_to_degraded && e.degraded);
  if (!usable) return;  // steer on (propagate) the last usable estimate
  FollowerPose pose;
  pose.t_sec = e.t_sec;
  pose.p_WF_W = FrontAxleFromControlPoint(e.p_WC_W, e.heading_rad, geometry_.l_f_m);
  pose.heading_rad = e.heading_rad;
  pose.articulation_rad = e.articulation_valid ? e.articulation_rad : pose_.articulation_rad;
  pose.speed_mps = pose_.speed_mps;
  // Replay the commands applied since the estimate's time (its latency) to bring it to now.
  while (!history_.empty() && history_.front().t_end_sec <= e.t_sec + 1e-9) history_.pop_front();
  for (const Command& c : history_) Propagate(&pose, c.h_sec, c.speed_mps, c.rate_rad_per_sec);
  pose_ = pose;
  status_.have_estimate = true;
  status_.pose_age_sec = now_sec_ - pose_.t_sec;
}

void EstimateFeedback::Advance(double h_sec, double speed_cmd_mps, double articulation_rate_cmd_rad_per_sec) {
  now_sec_ += h_sec;
  history_.push_back({now_sec_, h_sec, speed_cmd_mps, articulation_rate_cmd_rad_per_sec});
  // Commands older than a few seconds can no longer be replayed onto any estimate that matters.
  while (history_.size() > 2000) history_.pop_front();
  if (status_.have_estimate) Propagate(&pose_, h_sec, speed_cmd_mps, articulation_rate_cmd_rad_per_sec);
  status_.pose_age_sec = status_.have_estimate ? now_sec_ - pose_.t_sec : 0.0;

  // Safety reaction: starts on the first bad estimate, ends after resume_sec of good ones.
  if (good_) {
    good_sec_ += h_sec;
    bad_sec_ = 0.0;
  } else {
    bad_sec_ += h_sec;
    good_sec_ = 0.0;
  }
  if (!status_.reacting && !good_ && status_.have_estimate) {
    status_.reacting = true;
    ++status_.reaction_events;
  } else if (status_.reacting && good_ && good_sec_ >= options_.resume_sec) {
    status_.reacting = false;
  }
  double target = route_speed_mps_;
  if (status_.reacting) {
    switch (options_.on_degraded) {
      case DegradedReaction::kHold:
        target = bad_sec_ > options_.hold_max_sec ? 0.0 : route_speed_mps_;
        break;
      case DegradedReaction::kCrawl:
        target = std::min(options_.crawl_speed_mps, route_speed_mps_);
        break;
      case DegradedReaction::kStop:
        target = 0.0;
        break;
    }
  }
  // The limit ramps at route speed per reaction_sec both ways.
  const double step = route_speed_mps_ / options_.reaction_sec * h_sec;
  double& limit = status_.speed_limit_mps;
  limit = limit > target ? std::max(target, limit - step) : std::min(target, limit + step);
}

}  // namespace adt::sim

#include "render/synthetic_run.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "core/angles.h"
#include "core/rng.h"

namespace adt::render {
namespace {

// First-order Gauss-Markov stream with steady-state sigma and correlation time tau.
class GaussMarkov {
 public:
  GaussMarkov(std::uint64_t seed, std::string_view name, double sigma, double tau_sec, double dt_sec)
      : rng_(seed, name), phi_(std::exp(-dt_sec / tau_sec)), sigma_(sigma) {
    x_ = sigma_ * rng_.Normal();
  }
  double Next() {
    x_ = phi_ * x_ + sigma_ * std::sqrt(1.0 - phi_ * phi_) * rng_.Normal();
    return x_;
  }

 private:
  RandomStream rng_;
  double phi_;
  double sigma_;
  double x_ = 0.0;
};

Eigen::Isometry3d PoseAt(const Eigen::Vector3d& p_WJ, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p_WJ;
  return X;
}

}  // namespace

double SyntheticGroundHeight(double e_m, double n_m) {
  return 0.6 * std::sin(e_m / 35.0) + 0.4 * std::cos(n_m / 25.0);
}

RunData MakeSyntheticRun(const SyntheticRunOptions& o) {
  RunData run;
  run.name = o.is_static ? "synthetic_static" : "synthetic_figure8";
  run.methods = {"clas_only", "proposed", "rtk_reference"};
  const double dt = 1.0 / o.rate_hz;
  const int n = static_cast<int>(std::floor(o.duration_sec * o.rate_hz + 1e-9));
  const double d = o.duration_sec;
  const double wheel_radius_m = run.shape.wheel_radius_m;
  const double l_f = run.shape.front_axle_x_m.front();
  const double l_r = -0.5 * (run.shape.rear_axle_x_m.front() + run.shape.rear_axle_x_m.back());
  const double A = o.figure8_half_width_m, omega = 2.0 * kPi / o.lap_sec;

  auto path = [&](double t, Eigen::Vector2d* p, Eigen::Vector2d* v, Eigen::Vector2d* a) {
    const double s = omega * t;
    *p = {A * std::sin(s), A * std::sin(s) * std::cos(s)};
    *v = {A * omega * std::cos(s), A * omega * std::cos(2 * s)};
    *a = {-A * omega * omega * std::sin(s), -2 * A * omega * omega * std::sin(2 * s)};
  };
  for (int i = 0; i <= 400; ++i) {
    Eigen::Vector2d p, v, a;
    path(o.lap_sec * i / 400.0, &p, &v, &a);
    run.reference_path_W.push_back(o.is_static ? Eigen::Vector2d(-10.0 + 20.0 * i / 400.0, 0.0) : p);
  }

  // Error streams: per method heading, articulation, and east/north/up position errors.
  struct MethodErrors {
    std::unique_ptr<GaussMarkov> heading, articulation, e, n, u;
  };
  const std::array<double, 3> heading_sigma = {o.clas_heading_sigma_deg, o.proposed_heading_sigma_deg,
                                               o.rtk_heading_sigma_deg};
  const std::array<double, 3> pos_sigma = {o.clas_position_sigma_m, o.proposed_position_sigma_m,
                                           o.rtk_position_sigma_m};
  std::vector<MethodErrors> errors(3);
  for (int m = 0; m < 3; ++m) {
    const std::string p = "synthetic/" + run.methods[m] + "/";
    errors[m].heading = std::make_unique<GaussMarkov>(o.seed, p + "heading", DegToRad(heading_sigma[m]), 5.0, dt);
    errors[m].articulation =
        std::make_unique<GaussMarkov>(o.seed, p + "articulation", DegToRad(1.2 * heading_sigma[m]), 5.0, dt);
    errors[m].e = std::make_unique<GaussMarkov>(o.seed, p + "e", pos_sigma[m], 10.0, dt);
    errors[m].n = std::make_unique<GaussMarkov>(o.seed, p + "n", 1.2 * pos_sigma[m], 10.0, dt);
    errors[m].u = std::make_unique<GaussMarkov>(o.seed, p + "u", 2.0 * pos_sigma[m], 10.0, dt);
    run.estimates.emplace_back(n);
  }
  run.truth.resize(n);
  run.gnss.resize(n);
  run.gnss_errors.resize(n);
  auto in = [d](double t, double a, double b) { return t >= a * d && t < b * d; };
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    TruthSample& s = run.truth[k];
    s.t_sec = t;
    double yaw_path = 0.0, articulation = DegToRad(o.static_articulation_deg), speed = 0.0;
    Eigen::Vector2d p(0.0, 0.0);
    if (!o.is_static) {
      Eigen::Vector2d v, a;
      path(t, &p, &v, &a);
      speed = v.norm();
      yaw_path = std::atan2(v.y(), v.x());
      const double curvature = (v.x() * a.y() - v.y() * a.x()) / std::pow(std::max(speed, 1e-6), 3);
      articulation = std::clamp(std::atan(curvature * (l_f + l_r)), -DegToRad(40), DegToRad(40));
    }
    const double yaw_f = yaw_path + 0.5 * articulation, yaw_r = yaw_path - 0.5 * articulation;
    const Eigen::Vector3d p_WJ(p.x(), p.y(), SyntheticGroundHeight(p.x(), p.y()) + wheel_radius_m);
    s.X_WF = PoseAt(p_WJ, yaw_f);
    s.X_WR = PoseAt(p_WJ, yaw_r);
    s.articulation_rad = WrapToPi(yaw_f - yaw_r);
    s.heading_rad = WrapToPi(yaw_f);
    s.heading_rear_rad = WrapToPi(yaw_r);
    for (int i = 0; i < kNumAntennas; ++i) {
      s.p_WA_W[i] = (AntennaLayout::OnFront(i) ? s.X_WF : s.X_WR) * run.antennas.p_JA(i);
    }
    s.p_WC_W = p_WJ;
    s.v_WF_W = Eigen::Vector3d(speed * std::cos(yaw_path), speed * std::sin(yaw_path), 0.0);
    s.speed_mps = speed;

    GnssEpoch& g = run.gnss[k];
    GnssErrorTruth& ge = run.gnss_errors[k];
    g.t_sec = ge.t_sec = t;
    const bool clas_outage = in(t, 0.5, 0.52);
    for (int i = 0; i < kNumAntennas; ++i) {
      g.clas[i].p_W = s.p_WA_W[i];
      g.clas[i].status = clas_outage ? FixStatus::kNone
                         : (i == 2 && in(t, 0.15, 0.2)) ? FixStatus::kFloat
                                                        : FixStatus::kFix;
      g.rtk[i].p_W = s.p_WA_W[i];
      g.rtk[i].status = FixStatus::kFix;
      ge.clas[i].true_value = s.p_WA_W[i];
      ge.clas[i].is_wrong_fix = i == 1 && in(t, 0.7, 0.73);
    }
    for (int m = 0; m < kNumPairs; ++m) {
      g.moving_base[m].b_W = s.p_WA_W[kPairs[m].rover] - s.p_WA_W[kPairs[m].base];
      g.moving_base[m].status = (m == 0 && in(t, 0.3, 0.33)) ? FixStatus::kFloat : FixStatus::kFix;
      ge.moving_base[m].is_wrong_fix = m == 5 && in(t, 0.8, 0.81);
    }

    const bool clas_wrong = in(t, 0.7, 0.73);
    for (int m = 0; m < 3; ++m) {
      StateEstimate& e = run.estimates[m][k];
      e.t_sec = t;
      const double dh = errors[m].heading->Next() + (m == 0 && clas_wrong ? DegToRad(2.0) : 0.0);
      const double da = errors[m].articulation->Next();
      Eigen::Vector3d dp(errors[m].e->Next(), errors[m].n->Next(), errors[m].u->Next());
      if (m == 0 && clas_wrong) dp.x() += 0.15;
      const bool valid = !(clas_outage && m < 2);
      e.heading_valid = e.articulation_valid = e.control_point_valid = valid;
      e.antenna_valid.fill(valid);
      e.heading_rad = WrapToPi(s.heading_rad + dh);
      e.articulation_rad = WrapToPi(s.articulation_rad + da);
      e.p_WC_W = s.p_WC_W + dp;
      for (int i = 0; i < kNumAntennas; ++i) e.p_WA_W[i] = s.p_WA_W[i] + dp;
      e.heading_var_rad2 = std::pow(DegToRad(heading_sigma[m]), 2);
      e.report.termination = valid ? SolveTermination::kConverged : SolveTermination::kNotRun;
      if (!valid) {
        // Garbage on purpose: figures must not draw values whose flags are false.
        e.heading_rad = 3.0;
        e.articulation_rad = -3.0;
        e.p_WC_W = Eigen::Vector3d(1e4, -1e4, 1e3);
      }
    }
  }
  return run;
}

}  // namespace adt::render

#include "sim/gnss/gnss_emulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace adt::gnss {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Vector3d HV(double h, double v) { return {h, h, v}; }
Eigen::Vector3d ToVector(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
// Per-axis factors of a horizontal sigma given as the RMS of E and N with N / E = ratio.
Eigen::Vector3d NorthEastAxes(double ratio) {
  const double e = std::sqrt(2.0 / (1.0 + ratio * ratio));
  return {e, ratio * e, 1.0};
}
std::string AntennaName(int i) { return std::to_string(i + 1); }
std::string PairName(int m) {
  return std::to_string(kPairs[m].base + 1) + "-" + std::to_string(kPairs[m].rover + 1);
}

// Diagonal reported covariance from per-axis model variances.
Eigen::Matrix3d ReportedCov(const Eigen::Vector3d& variance, double scale, double floor_sigma_m) {
  Eigen::Vector3d v = variance * scale * scale;
  v = v.cwiseMax(floor_sigma_m * floor_sigma_m);
  return v.asDiagonal();
}

WrongFixParams WrongParams(const FaultOptions& f, double probability) {
  WrongFixParams p;
  p.probability = probability;
  p.burst_probability = f.burst_wrong_fix_probability;
  p.burst_window_sec = f.burst_window_sec;
  p.mean_duration_sec = f.wrong_fix_mean_duration_sec;
  p.wavelengths_m = f.wrong_fix_wavelengths_m;
  return p;
}

// A covariance as a receiver prints it: sigmas and signed square roots of the cross terms
// (RTKLIB sdne, sdeu, sdun) rounded to `decimals` in metres. May become singular (0.0000).
void QuantiseCov(int decimals, Eigen::Matrix3d* cov) {
  if (!cov->allFinite()) return;
  const double scale = std::pow(10.0, decimals);
  auto q = [&](double v) {
    const double root = std::copysign(std::sqrt(std::abs(v)), v);
    const double printed = std::round(root * scale) / scale;
    return std::copysign(printed * printed, printed);
  };
  for (int r = 0; r < 3; ++r) {
    for (int c = r; c < 3; ++c) {
      const double v = q((*cov)(r, c));
      (*cov)(r, c) = v;
      (*cov)(c, r) = v;
    }
  }
}

void SetNone(PositionSolution* s) {
  s->p_W.setConstant(kNaN);
  s->cov_W.setConstant(kNaN);
  s->status = FixStatus::kNone;
}

}  // namespace

GnssEmulator::FaultState::FaultState(const GnssOptions& o, std::uint64_t seed)
    : options(o),
      sky(o.sky, seed),
      geometry(&sky, options.faults),
      ids(static_cast<std::uint32_t>(o.faults.scheduled.size()) + 1) {}

GnssEmulator::GnssEmulator(const GnssOptions& options, std::uint64_t seed)
    : options_(options),
      timing_scale_(options.noise_scale > 0.0 ? 1.0 : 0.0),
      environment_(ResolveEnvironment(options.clas)),
      faults_(std::make_unique<FaultState>(options, seed)),
      clas_common_(HV(options.clas.common_tau_h_sec, options.clas.common_tau_v_sec),
                   RandomStream(seed, "gnss/clas/common")),
      rtk_common_(Eigen::Vector3d::Constant(options.rtk.common_tau_sec), RandomStream(seed, "gnss/rtk/common")),
      sky_stream_(seed, "gnss/sky/common") {
  std::string why;
  ADT_CHECK(options_.IsValid(&why));
  const ClasOptions& c = options_.clas;
  const MovingBaseOptions& mb = options_.moving_base;
  const RtkOptions& r = options_.rtk;
  const FaultOptions& f = options_.faults;
  const double ns = options_.noise_scale;

  FixStateOptions clas_status = c.status;
  clas_status.float_episode_rate_per_hour = environment_.clas_float_episode_rate_per_hour;
  clas_status.float_episode_mean_sec = environment_.clas_float_episode_mean_sec;
  for (int i = 0; i < kNumAntennas; ++i) {
    const std::string a = AntennaName(i);
    clas_.push_back(ClasAntenna{
        GaussMarkov3(Eigen::Vector3d::Constant(c.independent_tau_sec), RandomStream(seed, "gnss/clas/antenna" + a)),
        GaussMarkov3(Eigen::Vector3d::Zero(), RandomStream(seed, "gnss/clas/antenna" + a + "/white")),
        GaussMarkov3(Eigen::Vector3d::Constant(c.float_tau_sec), RandomStream(seed, "gnss/clas/antenna" + a + "/float")),
        GaussMarkov3(Eigen::Vector3d::Constant(c.single_tau_sec), RandomStream(seed, "gnss/clas/antenna" + a + "/single")),
        FixStateMachine(clas_status, timing_scale_, true, WrongParams(f, f.clas_wrong_fix_probability),
                        RandomStream(seed, "gnss/clas/state/antenna" + a))});
    rtk_.push_back(RtkAntenna{
        GaussMarkov3(Eigen::Vector3d::Constant(r.tau_sec), RandomStream(seed, "gnss/rtk/antenna" + a)),
        GaussMarkov3(Eigen::Vector3d::Zero(), RandomStream(seed, "gnss/rtk/antenna" + a + "/white")),
        GaussMarkov3(Eigen::Vector3d::Constant(r.float_tau_sec), RandomStream(seed, "gnss/rtk/antenna" + a + "/float")),
        GaussMarkov3(Eigen::Vector3d::Constant(r.single_tau_sec), RandomStream(seed, "gnss/rtk/antenna" + a + "/single")),
        FixStateMachine(r.status, timing_scale_, true, WrongParams(f, 0.0), RandomStream(seed, "gnss/rtk/state/antenna" + a))});
    mb_antenna_.push_back(MbAntenna{
        GaussMarkov3(Eigen::Vector3d::Constant(mb.fixed_tau_sec), RandomStream(seed, "gnss/mb/antenna" + a)),
        GaussMarkov3(Eigen::Vector3d::Zero(), RandomStream(seed, "gnss/mb/antenna" + a + "/white"))});
  }
  for (int m = 0; m < kNumPairs; ++m) {
    const std::string p = PairName(m);
    mb_pair_.push_back(MbPair{
        GaussMarkov3(Eigen::Vector3d::Constant(mb.float_tau_sec), RandomStream(seed, "gnss/mb/pair" + p + "/float")),
        FixStateMachine(mb.status, timing_scale_, false, WrongParams(f, f.mb_wrong_fix_probability),
                        RandomStream(seed, "gnss/mb/pair" + p + "/state")),
        RandomStream(seed, "gnss/mb/pair" + p + "/ratio"),
        GaussMarkov3(Eigen::Vector3d::Zero(), RandomStream(seed, "gnss/mb/pair" + p + "/noise")),
        RandomStream(seed, "gnss/mb/pair" + p + "/wrong")});
  }
  faults_->models = MakeFaultModels(faults_->options, seed, &faults_->ids);
  (void)ns;
}

void GnssEmulator::UpdateBlockage(double t_sec) {
  const double rate_per_sec = environment_.blockage_rate_per_hour / 3600.0;
  if (!started_) {
    if (timing_scale_ > 0.0 && rate_per_sec > 0.0) {
      block_start_sec_ = t_sec + sky_stream_.Exponential(1.0 / rate_per_sec);
      block_end_sec_ = block_start_sec_ + sky_stream_.Exponential(environment_.blockage_mean_sec);
    } else {
      block_start_sec_ = block_end_sec_ = kInf;
    }
  }
  while (t_sec >= block_end_sec_) {
    block_start_sec_ = block_end_sec_ + sky_stream_.Exponential(1.0 / rate_per_sec);
    block_end_sec_ = block_start_sec_ + sky_stream_.Exponential(environment_.blockage_mean_sec);
  }
}

bool GnssEmulator::SkyVisible(int antenna, const TruthSample& truth, double t_sec) const {
  if (t_sec >= block_start_sec_ && t_sec < block_end_sec_) return false;
  const Eigen::Vector3d& p = truth.p_WA_W[antenna];
  for (const Outage& o : options_.faults.outages) {
    if (o.radius_m > 0.0) {
      if (std::hypot(p.x() - o.center_e_m, p.y() - o.center_n_m) <= o.radius_m) return false;
    } else if (t_sec >= o.start_sec && t_sec < o.start_sec + o.duration_sec) {
      return false;
    }
  }
  return true;
}

void GnssEmulator::Measure(const TruthSample& truth, GnssEpoch* epoch, GnssErrorTruth* errors) {
  ADT_CHECK(epoch != nullptr);
  const double t = truth.t_sec;
  if (started_) {
    const double dt = t - last_t_sec_;
    ADT_CHECK(dt > 0.0);
    clas_common_.Step(dt);
    rtk_common_.Step(dt);
    for (auto& a : clas_) {
      a.independent.Step(dt);
      a.white.Step(dt);
      a.float_error.Step(dt);
      a.single_error.Step(dt);
    }
    for (auto& a : rtk_) {
      a.independent.Step(dt);
      a.white.Step(dt);
      a.float_error.Step(dt);
      a.single_error.Step(dt);
    }
    for (auto& a : mb_antenna_) {
      a.correlated.Step(dt);
      a.white.Step(dt);
    }
    for (auto& p : mb_pair_) {
      p.float_error.Step(dt);
      p.noise.Step(dt);
    }
  }
  UpdateBlockage(t);
  started_ = true;
  last_t_sec_ = t;

  GnssErrorTruth local_errors;
  GnssErrorTruth& err = errors != nullptr ? *errors : local_errors;
  epoch->t_sec = t;
  err.t_sec = t;

  const ClasOptions& c = options_.clas;
  const MovingBaseOptions& mbo = options_.moving_base;
  const RtkOptions& r = options_.rtk;
  const FaultOptions& fo = options_.faults;
  const double ns = options_.noise_scale;
  const double floor_m = options_.reported_sigma_floor_m;
  FaultContext ctx;
  ctx.t_sec = t;
  ctx.truth = &truth;
  ctx.ratio_threshold = mbo.ratio_threshold;
  ctx.geometry = &faults_->geometry;

  std::array<bool, kNumAntennas> sky{};
  for (int i = 0; i < kNumAntennas; ++i) sky[i] = SkyVisible(i, truth, t);

  // ---- CLAS ------------------------------------------------------------------------------
  const double speed_mps = truth.v_WF_W.norm();
  const double moving = std::min(speed_mps / c.moving_speed_mps, 1.0);
  const Eigen::Vector3d k_common = HV(1.0 + (c.moving_common_factor_h - 1.0) * moving,
                                      1.0 + (c.moving_common_factor_v - 1.0) * moving);
  const Eigen::Vector3d k_antenna = HV(1.0 + (c.moving_independent_factor_h - 1.0) * moving,
                                       1.0 + (c.moving_independent_factor_v - 1.0) * moving);
  const double f = c.shared_fraction;
  const Eigen::Vector3d axes = NorthEastAxes(c.north_east_ratio);
  const Eigen::Vector3d sigma_corr = HV(c.correlated_sigma_h_m, c.correlated_sigma_v_m).cwiseProduct(axes);
  const Eigen::Vector3d sigma_common = ns * std::sqrt(f) * k_common.cwiseProduct(sigma_corr);
  // White (receiver) noise does not grow with speed.
  const Eigen::Vector3d sigma_white = ns * HV(c.white_sigma_h_m, c.white_sigma_v_m).cwiseProduct(axes);
  const Eigen::Vector3d common_W = clas_common_.Scaled(sigma_common);
  const Eigen::Vector3d datum_W = ToVector(c.datum_offset_W_m);
  for (int i = 0; i < kNumAntennas; ++i) {
    ClasAntenna& a = clas_[i];
    InjectedError& e = err.clas[i];
    PositionSolution& out = epoch->clas[i];
    // The site multipath of a standing truck (multipath_scale) plus the growth when moving, which
    // is the same for every antenna: var = sigma^2 (scale^2 + k^2 - 1).
    const double scale2 = c.multipath_scale[i] * c.multipath_scale[i];
    const Eigen::Vector3d growth = (k_antenna.cwiseAbs2().array() - 1.0 + scale2).cwiseMax(0.0).sqrt().matrix();
    const Eigen::Vector3d sigma_ind = ns * std::sqrt(1.0 - f) * growth.cwiseProduct(sigma_corr);
    const FixStatus status = a.state.Update(t, sky[i]);
    e = InjectedError{};
    e.true_value = truth.p_WA_W[i];
    e.common = common_W;
    e.independent = a.independent.Scaled(sigma_ind);
    e.white = a.white.Scaled(sigma_white);
    e.fault = datum_W;
    if (status == FixStatus::kFix && a.state.wrong_fix()) {
      if (a.state.wrong_fix_events() != a.wrong_events_seen) {
        a.wrong_events_seen = a.state.wrong_fix_events();
        a.wrong_fix_id = faults_->ids.Next();
      }
      e.fault += a.state.wrong_fix_offset_W();
      e.is_wrong_fix = true;
      Stamp(&e, a.wrong_fix_id, FaultKind::kClasWrongFix);
    }
    const Eigen::Vector3d variance_fix = sigma_common.cwiseAbs2() + sigma_ind.cwiseAbs2() + sigma_white.cwiseAbs2();
    ctx.clas_fix_cov_W[i] = ReportedCov(variance_fix, c.reported_cov_scale_fix, floor_m);
    Eigen::Vector3d variance = variance_fix;
    Eigen::Vector3d status_error = Eigen::Vector3d::Zero();
    double scale = c.reported_cov_scale_fix;
    if (status == FixStatus::kFloat) {
      const Eigen::Vector3d s = ns * HV(c.float_sigma_h_m, c.float_sigma_v_m);
      status_error = a.float_error.Scaled(s);
      variance += s.cwiseAbs2();
      scale = c.reported_cov_scale_float;
    } else if (status == FixStatus::kSingle) {
      const Eigen::Vector3d s = ns * HV(c.single_sigma_h_m, c.single_sigma_v_m);
      status_error = a.single_error.Scaled(s);
      variance += s.cwiseAbs2();
      scale = c.reported_cov_scale_single;
    }
    out = PositionSolution{};
    out.status = status;
    out.age_sec = 0.0;
    if (status == FixStatus::kNone) {
      SetNone(&out);
      e.total.setConstant(kNaN);
      e.is_wrong_fix = false;
    } else {
      out.p_W = e.true_value + e.common + e.independent + e.white + status_error + e.fault;
      out.cov_W = ReportedCov(variance, scale, floor_m);
      e.total = out.p_W - e.true_value;
    }
  }

  // ---- Moving base -------------------------------------------------------------------------
  // Per-axis total sigma of a fixed baseline; the per-pair white part is taken out of it and the
  // rest split over the two antennas.
  const double w = mbo.white_variance_fraction;
  const double r_ne = mbo.fixed_north_east_ratio;
  const double sigma_e = mbo.fixed_sigma_h_m * std::sqrt(2.0 / (1.0 + r_ne * r_ne));
  const Eigen::Vector3d sigma_mb = ns * Eigen::Vector3d(sigma_e, r_ne * sigma_e, mbo.fixed_sigma_v_m);
  const Eigen::Vector3d sigma_pair = Eigen::Vector3d::Constant(ns * mbo.pair_sigma_m);
  const Eigen::Vector3d sigma_ant = (sigma_mb.cwiseAbs2() - sigma_pair.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  std::array<Eigen::Vector3d, kNumAntennas> mb_corr_W, mb_white_W;
  for (int i = 0; i < kNumAntennas; ++i) {
    mb_corr_W[i] = mb_antenna_[i].correlated.Scaled(sigma_ant * std::sqrt((1.0 - w) / 2.0));
    mb_white_W[i] = mb_antenna_[i].white.Scaled(sigma_ant * std::sqrt(w / 2.0));
  }
  const double fresh_age_sec = fo.mb_reports_age ? 0.0 : kNaN;
  for (int m = 0; m < kNumPairs; ++m) {
    MbPair& p = mb_pair_[m];
    const int base = kPairs[m].base;
    const int rover = kPairs[m].rover;
    InjectedError& e = err.moving_base[m];
    BaselineSolution& out = epoch->moving_base[m];
    const FixStatus status = p.state.Update(t, sky[base] && sky[rover]);
    const double u_ratio = p.ratio_stream.Uniform();
    e = InjectedError{};
    e.true_value = truth.p_WA_W[rover] - truth.p_WA_W[base];
    e.independent = mb_corr_W[rover] - mb_corr_W[base];
    e.white = mb_white_W[rover] - mb_white_W[base] + p.noise.Scaled(sigma_pair);
    const Eigen::Vector3d variance = sigma_mb.cwiseAbs2();
    ctx.mb_fix_cov_W[m] = ReportedCov(variance, mbo.reported_cov_scale_fix, floor_m);
    out = BaselineSolution{};
    out.status = status;
    out.age_sec = fresh_age_sec;
    if (status == FixStatus::kNone) {
      out.b_W.setConstant(kNaN);
      out.cov_W.setConstant(kNaN);
      out.ratio = 0.0;
      e.total.setConstant(kNaN);
      continue;
    }
    double scale = mbo.reported_cov_scale_fix;
    Eigen::Vector3d status_error = Eigen::Vector3d::Zero();
    Eigen::Vector3d reported_variance = variance;
    if (status == FixStatus::kFloat) {
      const Eigen::Vector3d s = ns * HV(mbo.float_sigma_h_m, mbo.float_sigma_v_m);
      status_error = p.float_error.Scaled(s);
      reported_variance += s.cwiseAbs2();
      scale = mbo.reported_cov_scale_float;
      out.ratio = 1.0 + (mbo.ratio_threshold - 1.0) * u_ratio;
    } else {
      out.ratio = mbo.ratio_threshold - mbo.fix_ratio_mean_extra * std::log1p(-u_ratio);
    }
    if (status == FixStatus::kFix && p.state.wrong_fix()) {
      if (p.state.wrong_fix_events() != p.wrong_events_seen) {
        p.wrong_events_seen = p.state.wrong_fix_events();
        p.wrong_fix_id = faults_->ids.Next();
        if (fo.geometry_offsets && !fo.wrong_fix_wavelengths_m.empty()) {
          const double lambda = fo.wrong_fix_wavelengths_m[p.wrong_stream.UniformInt(fo.wrong_fix_wavelengths_m.size())];
          const int skip = static_cast<int>(p.wrong_stream.UniformInt(static_cast<std::uint64_t>(fo.geometry_candidates)));
          const double sign = p.wrong_stream.Bernoulli(0.5) ? 1.0 : -1.0;
          const Eigen::Vector3d offset = faults_->geometry.WrongFixOffset(t, lambda, skip);
          if (offset.norm() > 0.0) p.state.set_wrong_fix_offset_W(sign * offset);
        }
        p.wrong_ratio = WrongFixRatio(mbo.ratio_threshold, fo.wrong_fix_ratio_mean_extra, &p.wrong_stream);
      }
      e.fault = p.state.wrong_fix_offset_W();
      e.is_wrong_fix = true;
      out.ratio = p.wrong_ratio;
      Stamp(&e, p.wrong_fix_id, FaultKind::kPairWrongFix);
    }
    out.b_W = e.true_value + e.independent + e.white + status_error + e.fault;
    out.cov_W = ReportedCov(reported_variance, scale, floor_m);
    e.total = out.b_W - e.true_value;
  }

  // ---- Reference-station RTK ---------------------------------------------------------------
  const Eigen::Vector3d base_W = ToVector(r.base_position_W_m);
  const double wr = r.white_variance_fraction;
  const Eigen::Vector3d sigma_rtk = ns * HV(r.sigma_h_m, r.sigma_v_m).cwiseProduct(NorthEastAxes(r.north_east_ratio));
  for (int i = 0; i < kNumAntennas; ++i) {
    RtkAntenna& a = rtk_[i];
    InjectedError& e = err.rtk[i];
    PositionSolution& out = epoch->rtk[i];
    const FixStatus status = a.state.Update(t, sky[i]);
    const double distance_m = (truth.p_WA_W[i] - base_W).norm();
    const Eigen::Vector3d sigma_ppm = ns * 1e-6 * distance_m * HV(r.ppm_h, r.ppm_v);
    const Eigen::Vector3d sigma_shared =
        (r.shared_fraction * sigma_rtk.cwiseAbs2() + sigma_ppm.cwiseAbs2()).cwiseSqrt();
    const Eigen::Vector3d sigma_ind = sigma_rtk * std::sqrt((1.0 - r.shared_fraction) * (1.0 - wr));
    const Eigen::Vector3d sigma_wh = sigma_rtk * std::sqrt((1.0 - r.shared_fraction) * wr);
    e = InjectedError{};
    e.true_value = truth.p_WA_W[i];
    e.common = rtk_common_.Scaled(sigma_shared);
    e.independent = a.independent.Scaled(sigma_ind);
    e.white = a.white.Scaled(sigma_wh);
    Eigen::Vector3d variance = sigma_ppm.cwiseAbs2() + sigma_rtk.cwiseAbs2();
    Eigen::Vector3d status_error = Eigen::Vector3d::Zero();
    if (status == FixStatus::kFloat) {
      const Eigen::Vector3d s = ns * HV(r.float_sigma_h_m, r.float_sigma_v_m);
      status_error = a.float_error.Scaled(s);
      variance += s.cwiseAbs2();
    } else if (status == FixStatus::kSingle) {
      const Eigen::Vector3d s = ns * HV(r.single_sigma_h_m, r.single_sigma_v_m);
      status_error = a.single_error.Scaled(s);
      variance += s.cwiseAbs2();
    }
    out = PositionSolution{};
    out.status = status;
    out.age_sec = 0.0;
    if (status == FixStatus::kNone) {
      SetNone(&out);
      e.total.setConstant(kNaN);
      continue;
    }
    out.p_W = e.true_value + e.common + e.independent + e.white + status_error;
    out.cov_W = ReportedCov(variance, r.reported_cov_scale, floor_m);
    e.total = out.p_W - e.true_value;
  }

  // ---- Faults, then what the receivers print ---------------------------------------------
  for (auto& model : faults_->models) model->Apply(ctx, epoch, &err);
  if (options_.reported_sd_decimals > 0) {
    const int d = options_.reported_sd_decimals;
    for (auto& s : epoch->clas) QuantiseCov(d, &s.cov_W);
    for (auto& s : epoch->rtk) QuantiseCov(d, &s.cov_W);
    for (auto& b : epoch->moving_base) QuantiseCov(d, &b.cov_W);
  }
}

}  // namespace adt::gnss

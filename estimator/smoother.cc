#include "estimator/smoother.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/truck_state.h"
#include "estimator/covariance.h"
#include "estimator/cpu_clock.h"
#include "estimator/fault_search.h"

namespace adt::est {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Span of the heading difference that gives a transition's yaw rate: the heading's noise
// (~0.05 deg per epoch from the baselines) over 0.25 s is ~5e-3 rad/s.
constexpr double kYawSpanSec = 0.25;

// Per-axis model variances (E, N, U) of the bias processes when no fixed CLAS has been seen: the
// options' calibration at standstill.
void DefaultSigmas(const SmootherOptions& o, double shared, TransitionSigmas* s) {
  for (int axis = 0; axis < 3; ++axis) {
    const double corr = axis < 2 ? o.clas_correlated_sigma_h_m : o.clas_correlated_sigma_v_m;
    s->common_sigma(axis) = std::sqrt(shared) * corr;
    for (auto& a : s->antenna_sigma) a(axis) = std::sqrt(1.0 - shared) * corr;
  }
}

// The factors a per-epoch solution's defences excluded or altered (not bad data, which
// BuildProblem refuses itself, nor the kernel's down-weighting, which the smoother's own kernel
// repeats).
FactorMask DefendedMask(adt::StateEstimate* e) {
  FactorMask mask;
  for (int slot = 0; slot < kNumFactorSlots; ++slot) {
    const FactorId id = SlotId(slot);
    const FactorVerdict v = VerdictOf(e, id);
    const FactorReason r = ReasonOf(e, id);
    const bool excluded = v == FactorVerdict::kRejected && r != FactorReason::kBadData && r != FactorReason::kNone;
    const bool altered = v == FactorVerdict::kDownWeighted && r == FactorReason::kTemporal;
    if (excluded || altered) mask.Set(id);
  }
  return mask;
}

void InvalidateOutputs(adt::StateEstimate* e) {
  e->antenna_valid.fill(false);
  for (auto& p : e->p_WA_W) p = Eigen::Vector3d::Constant(kNaN);
  e->heading_valid = e->articulation_valid = e->control_point_valid = false;
  e->heading_rad = e->articulation_rad = e->heading_var_rad2 = e->articulation_var_rad2 = kNaN;
  e->p_WC_W = Eigen::Vector3d::Constant(kNaN);
  e->cov_WC_W = Eigen::Matrix3d::Constant(kNaN);
}

}  // namespace

double MovingBaseInformationScale(const EpochProblem& p, double antenna_fraction) {
  // Baseline (a, b) = x_b - x_a + e_b - e_a: with the antenna errors e iid (variance s^2, so
  // 2 s^2 per baseline), E baselines over V antennas treated as independent carry the graph
  // Laplacian L / (2 s^2) where the truth carries (1 / s^2)(I - 1 1^T / V) on the relative
  // positions. For a tree (E = V - 1) the two agree; for the complete graph (K4: the six
  // baselines, L = V I - 1 1^T) the independent model counts V / 2 times the information.
  // (V - 1) / E is exact for both and a fair scalar in between; the per-pair part of the
  // variance (1 - antenna_fraction) is independent and keeps its weight.
  int edges = 0;
  std::array<bool, kNumAntennas> touched{};
  for (int k = 0; k < p.num_factors; ++k) {
    const Factor& f = p.factors[k];
    if (f.id.kind != FactorKind::kMovingBase) continue;
    ++edges;
    for (int v = 0; v < f.num_variables; ++v) touched[f.variables[v]] = true;
  }
  const int nodes = static_cast<int>(std::count(touched.begin(), touched.end(), true));
  if (edges == 0 || nodes < 2) return 1.0;
  const double info_fraction = std::min(1.0, static_cast<double>(nodes - 1) / edges);
  // Variance of a baseline under the model: antenna part / info_fraction + pair part.
  return 1.0 / std::sqrt(antenna_fraction / info_fraction + (1.0 - antenna_fraction));
}

double CorrelatedAverageInflation(double n_eff, double phi, double correlated_fraction) {
  const double n = std::max(n_eff, 1.0);
  const double a = (n - 1.0) / (n + 1.0);
  return (1.0 - correlated_fraction) + correlated_fraction * (1.0 + a * phi) / (1.0 - a * phi);
}

SmootherKind SmootherKindOf(std::string_view name) {
  if (name.starts_with("smoother_batch")) return SmootherKind::kBatch;
  if (name.starts_with("smoother_fixed_lag")) return SmootherKind::kFixedLag;
  return SmootherKind::kNone;
}

MethodOptions SmootherBatchMethod() {
  MethodOptions m = ProposedMethod();
  m.name = "smoother_batch";
  m.moving_base_loss = RobustLoss::kHuber;
  return m;
}

MethodOptions SmootherFixedLagMethod() {
  MethodOptions m = SmootherBatchMethod();
  m.name = "smoother_fixed_lag";
  return m;
}

std::string SmootherReport::BriefReport() const {
  std::ostringstream os;
  os << epochs << " epochs, " << iterations << " iterations, " << (converged ? "converged" : "not converged")
     << (failed ? ", failed" : "") << ", " << solve_sec << " s CPU, slip gains front " << slip_gain_s2pm[0]
     << " rear " << slip_gain_s2pm[1] << " s^2/m, roll gains front " << roll_gain_radpmps2[0] << " rear "
     << roll_gain_radpmps2[1] << " rad/(m/s^2) (residual " << roll_residual_ratio[0] << " / " << roll_residual_ratio[1]
     << " x the noise model's; applied " << (roll_applied[0] ? "front" : "-") << "/" << (roll_applied[1] ? "rear" : "-")
     << " at the end, on " << roll_applied_epochs[0] << " / " << roll_applied_epochs[1] << " of " << control_point_epochs
     << " control-point epochs), crab on " << crab_epochs[0] << " / " << crab_epochs[1] << " epochs, at most "
     << crab_max_mps[0] << " / " << crab_max_mps[1] << " m/s, standing "
     << standing_transitions << " transitions";
  return os.str();
}

SmootherReport Smoother::report() const {
  SmootherReport r = report_;
  for (int section = 0; section < 2; ++section) {
    r.slip_gain_s2pm[section] = slip_[section]->gain_s2pm;
    r.roll_gain_radpmps2[section] = roll_gain_[section];
    r.roll_residual_ratio[section] = roll_ratio_[section];
    r.roll_applied[section] = roll_passes_[section];
  }
  return r;
}

Smoother::Smoother(SmootherKind kind, const MethodOptions& method, const EstimatorOptions& options,
                   const SmootherOptions& smoother, const adt::AntennaLayout& layout)
    : kind_(kind), method_(method), options_(options), smoother_(smoother), layout_(layout),
      per_epoch_(method, options, layout) {
  shared_of_correlated_ = ClasSharedOfCorrelated(options_.clas_shared_fraction, smoother_.clas_correlated_sigma_h_m,
                                                 smoother_.clas_white_sigma_h_m);
  DefaultSigmas(smoother_, shared_of_correlated_, &sigmas_);
  sigmas_.accel_psd = Eigen::Vector3d(smoother_.accel_psd_h_m2ps3, smoother_.accel_psd_h_m2ps3, smoother_.accel_psd_v_m2ps3);
  sigmas_.common_tau = Eigen::Vector3d(smoother_.clas_common_tau_h_sec, smoother_.clas_common_tau_h_sec,
                                       smoother_.clas_common_tau_v_sec);
  sigmas_.antenna_tau = smoother_.clas_antenna_tau_sec;
  for (int section = 0; section < 2; ++section) {
    const bool rear = section == 1;
    slip_[section] = std::make_shared<AxleSlip>();
    if (smoother_.nonholonomic_sigma_mps > 0.0) {
      nonholonomic_[section] = std::make_shared<NonholonomicCost>(layout_, rear, AxlePoint(rear),
                                                                  smoother_.nonholonomic_sigma_mps, slip_[section]);
    }
  }
}

Eigen::Vector2d Smoother::AxlePoint(bool rear) const {
  return {rear ? -smoother_.rear_axle_from_joint_m : smoother_.front_axle_from_joint_m, 0.0};
}

double Smoother::CrabDisplacementSigmaM(int section) const {
  // Over a window the samples' lateral velocity is about the lateral displacement of the
  // per-epoch track over their span, over that span: its slow CLAS error is the difference of
  // the section's mean position error at the two ends (common bias and the pair's mean of the
  // per-antenna ones, the current epoch's sigmas), taken uncorrelated (the lateral direction
  // turns with the truck).
  const int a = 2 * section, b = a + 1;
  const double var = sigmas_.common_sigma(0) * sigmas_.common_sigma(0) +
                     0.25 * (sigmas_.antenna_sigma[a](0) * sigmas_.antenna_sigma[a](0) +
                             sigmas_.antenna_sigma[b](0) * sigmas_.antenna_sigma[b](0));
  return std::sqrt(2.0 * var);
}

AxleCrab Smoother::CrabOver(int section, double from_sec, double to_sec, double displacement_sigma_m) const {
  const std::deque<CrabSample>& samples = crab_samples_[section];
  auto it = std::lower_bound(samples.begin(), samples.end(), from_sec,
                             [](const CrabSample& c, double t) { return c.t_sec < t; });
  const double k = slip_[section]->gain_s2pm;
  // The median of the samples' lateral velocity beyond the slip model: a creep moves every
  // sample, a CLAS jump (a re-fix decimetres off) only the few whose span straddles it, which
  // the mean would spread over the window as a creep of jump / window. Its error is taken as
  // the mean's: the track's slow CLAS error over the span.
  std::vector<double>& beyond = crab_scratch_;
  beyond.clear();
  double regressor = 0.0, epoch_gap = kInf;
  // The track the samples cover: each is a difference over its span, centred on its time.
  // Its end is an epoch's time (the sample's centre alternates with the span's rounding).
  const double from_track_sec = it != samples.end() ? it->t_sec - 0.5 * it->span_sec : 0.0;
  double to_track_sec = kNaN;
  for (; it != samples.end() && it->t_sec <= to_sec; ++it) {
    beyond.push_back(it->lateral_mps - k * it->regressor_m2ps3);
    regressor += it->regressor_m2ps3;
    const double end_sec = it->t_sec + 0.5 * it->span_sec;
    if (end_sec > to_track_sec) epoch_gap = std::min(epoch_gap, end_sec - to_track_sec);
    to_track_sec = end_sec;
  }
  const int n = static_cast<int>(beyond.size());
  if (n == 0) return AxleCrab{};  // no tied track in the window (a CLAS outage, float pairs): none
  regressor /= n;
  auto median = [](std::vector<double>* v) {
    const std::size_t m = v->size() / 2;
    std::nth_element(v->begin(), v->begin() + m, v->end());
    double x = (*v)[m];
    if (v->size() % 2 == 0) x = 0.5 * (x + *std::max_element(v->begin(), v->begin() + m));
    return x;
  };
  const double crab_mps = median(&beyond);
  // Samples only near the window's ends (an untied stretch between) would make a long span of a
  // few noisy samples: the samples must cover half the track they span (each epoch one).
  const double track_sec = to_track_sec - from_track_sec;
  if (n * epoch_gap < 0.5 * track_sec) return AxleCrab{};  // one sample (no gap) covers its own
  const double sigma_mps = displacement_sigma_m / track_sec;
  if (!(std::abs(crab_mps) > smoother_.crab_min_sigmas * sigma_mps)) return AxleCrab{};
  AxleCrab crab;
  // With this gain the factor reads crab_mps; a later gain moves it by the window's mean regressor.
  crab.regressor_m2ps3 = regressor;
  crab.lateral_mps = crab_mps + k * regressor;
  const double sigma = smoother_.nonholonomic_sigma_mps;
  crab.sigma_scale = std::sqrt(1.0 + n * sigma_mps * sigma_mps / (sigma * sigma));
  return crab;
}

std::shared_ptr<const AxleCrab> Smoother::EpochCrab(int section, double t_sec) {
  // The fixed lag: the last window's median; the batch's is set in Finish(), centred.
  if (kind_ == SmootherKind::kBatch) {
    batch_crabs_[section].push_back(std::make_shared<AxleCrab>());
    batch_crab_displacement_sigma_m_[section].push_back(CrabDisplacementSigmaM(section));
    return batch_crabs_[section].back();
  }
  auto crab = std::make_shared<const AxleCrab>(
      CrabOver(section, t_sec - smoother_.crab_window_sec, t_sec, CrabDisplacementSigmaM(section)));
  NoteCrab(section, *crab);
  return crab;
}

void Smoother::NoteCrab(int section, const AxleCrab& crab) {
  const double crab_mps = std::abs(CrabOf(crab, slip_[section]->gain_s2pm));
  report_.crab_max_mps[section] = std::max(report_.crab_max_mps[section], crab_mps);
  report_.crab_epochs[section] += crab_mps > 0.0;
}

double Smoother::SectionHeading(const SmootherState& x, int section) const {
  // The azimuth of the section's antenna pair less that pair's azimuth in the layout.
  const int a = 2 * section, b = a + 1;
  const Eigen::Vector2d d = (x.segment<3>(kPosOffset + 3 * b) - x.segment<3>(kPosOffset + 3 * a)).head<2>();
  const Eigen::Vector2d d_S = (layout_.p_JA(b) - layout_.p_JA(a)).head<2>();
  return std::atan2(d.y(), d.x()) - std::atan2(d_S.y(), d_S.x());
}

std::array<double, 2> Smoother::YawRates(int from, int to) const {
  // The heading change between two chain epochs (positions, which the baselines hold to the mm;
  // the velocity states are only as good as the motion prior, which a CLAS outage leaves alone).
  std::array<double, 2> rate{};
  const double dt = chain_.epoch(to).t_sec - chain_.epoch(from).t_sec;
  if (!(dt > 0.0)) return rate;
  for (int section = 0; section < 2; ++section) {
    const double d = std::remainder(SectionHeading(chain_.epoch(to).x, section) -
                                        SectionHeading(chain_.epoch(from).x, section),
                                    2.0 * M_PI);
    rate[section] = std::isfinite(d) ? d / dt : 0.0;
  }
  return rate;
}

std::array<double, 2> Smoother::VelocityYawRates(const SmootherState& x) const {
  // cross(d, v_b - v_a) / |d|^2 of each section's antenna pair.
  std::array<double, 2> rate{};
  for (int section = 0; section < 2; ++section) {
    const int a = 2 * section, b = a + 1;
    const Eigen::Vector2d d = (x.segment<3>(kPosOffset + 3 * b) - x.segment<3>(kPosOffset + 3 * a)).head<2>();
    const Eigen::Vector2d dv = (x.segment<3>(kVelOffset + 3 * b) - x.segment<3>(kVelOffset + 3 * a)).head<2>();
    const double omega = d.squaredNorm() > 0.0 ? (d.x() * dv.y() - d.y() * dv.x()) / d.squaredNorm() : 0.0;
    rate[section] = std::isfinite(omega) ? omega : 0.0;
  }
  return rate;
}

void Smoother::SetTruckMotion(const SmootherState& from, const std::array<double, 2>& yaw_rate_radps,
                              double along_psd, TransitionSigmas* sigmas) const {
  // Each section's heading at the state the transition starts from; its yaw rate from around it.
  sigmas->truck_motion = smoother_.accel_psd_along_m2ps3 > 0.0;
  if (!sigmas->truck_motion) return;
  for (int section = 0; section < 2; ++section) {
    const double psi = SectionHeading(from, section);
    Eigen::Matrix2d t;
    t << std::cos(psi), -std::sin(psi), std::sin(psi), std::cos(psi);
    Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
    q.topLeftCorner<2, 2>() = t * Eigen::Vector2d(along_psd, smoother_.accel_psd_h_m2ps3).asDiagonal() * t.transpose();
    q(2, 2) = smoother_.accel_psd_v_m2ps3;
    for (const int i : {2 * section, 2 * section + 1}) {
      sigmas->accel_psd_W[i] = q;
      sigmas->yaw_rate_radps[i] = yaw_rate_radps[section];
    }
  }
}

void Smoother::LearnMotion(double t_sec, double span_sec, const std::array<Eigen::Vector3d, kNumAntennas>& then_W,
                           const std::array<Eigen::Vector3d, kNumAntennas>& now_W, const std::array<bool, 2>& crab_sample) {
  // Positions at the middle of the span and velocities over it: over one epoch the CLAS noise
  // would dominate the velocity; over 0.5 s the slip (cm/s) and accelerations stand out.
  std::array<Eigen::Vector2d, kNumAntennas> x, v;
  Eigen::Vector2d mean_v = Eigen::Vector2d::Zero();
  for (int i = 0; i < kNumAntennas; ++i) {
    x[i] = 0.5 * (then_W[i] + now_W[i]).head<2>();
    v[i] = (now_W[i] - then_W[i]).head<2>() / span_sec;
    mean_v += v[i] / kNumAntennas;
  }
  const double t_mid = t_sec - 0.5 * span_sec;
  for (int section = 0; section < 2 && nonholonomic_[section]; ++section) {
    const int a = 2 * section, b = a + 1;
    double u, lateral, omega;
    nonholonomic_[section]->kinematics().Evaluate(x[a].data(), x[b].data(), v[a].data(), v[b].data(), &u, &lateral,
                                                  &omega);
    const double regressor = u * u * omega;
    if (!std::isfinite(regressor) || !std::isfinite(lateral)) continue;
    if (smoother_.crab_window_sec > 0.0 && crab_sample[section]) {
      std::deque<CrabSample>& samples = crab_samples_[section];
      samples.push_back({t_mid, span_sec, lateral, regressor});
      while (kind_ != SmootherKind::kBatch && t_mid - samples.front().t_sec > smoother_.crab_window_sec) {
        samples.pop_front();
      }
    }
    if (!(smoother_.axle_slip_gain_sigma_s2pm > 0.0)) continue;
    slip_xx_[section] += regressor * regressor;
    slip_xy_[section] += regressor * lateral;
    // The prior: one sample's noise (the factor's sigma) against the gain's sigma.
    const double ratio = smoother_.nonholonomic_sigma_mps / smoother_.axle_slip_gain_sigma_s2pm;
    slip_[section]->gain_s2pm = slip_xy_[section] / (slip_xx_[section] + ratio * ratio);
  }
  if (smoother_.acceleration_persistence_sec <= 0.0) return;
  const double speed = mean_v.norm();
  while (motion_speed_.size() >= 2 && t_mid - motion_speed_[1].first >= span_sec - 1e-9) motion_speed_.pop_front();
  if (!motion_speed_.empty()) {
    const double gap = t_mid - motion_speed_.front().first;
    if (gap >= span_sec - 1e-9 && gap < 2.0 * span_sec) {
      acceleration_.emplace_back(t_mid - 0.5 * gap, std::abs(speed - motion_speed_.front().second) / gap);
    }
  }
  motion_speed_.emplace_back(t_mid, speed);
  // The fixed lag needs the last seconds only (AlongPsd looks one second back).
  constexpr double kKeepSec = 2.0;
  while (kind_ != SmootherKind::kBatch && !acceleration_.empty() && t_sec - acceleration_.front().first > kKeepSec) {
    acceleration_.pop_front();
  }
}

double Smoother::AlongPsd(double t_sec, bool centred) const {
  const double base = smoother_.accel_psd_along_m2ps3;
  if (smoother_.acceleration_persistence_sec <= 0.0 || acceleration_.empty()) return base;
  const double from = centred ? t_sec - 0.5 : t_sec - 1.0, to = centred ? t_sec + 0.5 : t_sec;
  // acceleration_ is in time order: the first entry at or after `from` by binary search.
  auto it = std::lower_bound(acceleration_.begin(), acceleration_.end(), from,
                             [](const std::pair<double, double>& e, double t) { return e.first < t; });
  double largest = 0.0;
  for (; it != acceleration_.end() && it->first <= to; ++it) largest = std::max(largest, it->second);
  return base + largest * largest * smoother_.acceleration_persistence_sec;
}

double Smoother::SpeedAt(double t_sec, const Eigen::Vector3d& mean_W, bool valid) {
  // The speed over the last speed_window_sec of the per-epoch solution's mean antenna position
  // (over one epoch its noise would look like motion). Unknown: the last value.
  if (!valid) return speed_mps_;
  const double window = smoother_.speed_window_sec;
  while (speed_history_.size() >= 2 && t_sec - speed_history_[1].first >= window) speed_history_.pop_front();
  if (!speed_history_.empty() && t_sec - speed_history_.front().first >= window - 1e-9) {
    speed_mps_ = (mean_W - speed_history_.front().second).norm() / (t_sec - speed_history_.front().first);
  }
  speed_history_.emplace_back(t_sec, mean_W);
  return speed_mps_;
}

bool Smoother::Standing(double t_sec) const {
  const double window = smoother_.speed_window_sec;
  if (!(smoother_.standstill_speed_mps > 0.0) || speed_history_.size() < 2 ||
      t_sec - speed_history_.front().first < window - 1e-9) {
    return false;
  }
  const Eigen::Vector3d& now = speed_history_.back().second;
  // Horizontal: a truck drives on the ground, and the height is the noisiest axis of CLAS.
  auto slow = [&](const std::pair<double, Eigen::Vector3d>& then) {
    return (now - then.second).head<2>().norm() < smoother_.standstill_speed_mps * (t_sec - then.first);
  };
  if (!slow(speed_history_.front())) return false;
  // The half window: a start from rest shows there first (the whole window lags).
  for (auto it = speed_history_.rbegin(); it != speed_history_.rend(); ++it) {
    if (t_sec - it->first >= 0.5 * window - 1e-9) return slow(*it);
  }
  return false;
}

Eigen::Vector3d Smoother::HeldDisplacementSigmas(bool standing) const {
  if (standing) return Eigen::Vector3d::Constant(smoother_.standstill_sigma_mps);
  return Eigen::Vector3d(0.0, 0.0, smoother_.level_ground_sigma_mps);
}

void Smoother::AddEpoch(const adt::GnssEpoch& epoch) {
  adt::StateEstimate e0 = per_epoch_.Solve(epoch);
  EpochProblem p;
  StateVector x0;
  EpochRecord record;
  record.verdicts.t_sec = epoch.t_sec;
  // The method's defences (fault search, checks) decide per epoch as in the per-epoch method: what
  // they excluded, or altered (a held fix put back with its offset removed: its raw value is
  // wrong), stays out of the window, with their reason.
  const FactorMask mask = DefendedMask(&e0);
  record.any_factor = per_epoch_.BuildProblem(epoch, &p, &x0, &record.verdicts, &mask, /*keep_unanchored=*/true);
  for (int slot = 0; slot < kNumFactorSlots; ++slot) {
    const FactorId id = SlotId(slot);
    if (mask.Has(id)) ReasonOf(&record.verdicts, id) = ReasonOf(&e0, id);
  }
  // The per-epoch angle variances where the epoch's own baselines hold the angle: a section's
  // azimuth needs its two antennas tied (lengths do not fix a direction).
  std::array<bool, 2> pair_tied{};
  if (record.any_factor) {
    const std::array<int, kNumAntennas> tied = BaselineComponents(p);
    const bool front = tied[0] == tied[1], rear = tied[2] == tied[3];
    pair_tied = {front, rear};
    record.baselines_tie_all = front && rear && tied[0] == tied[2];
    if (front && e0.heading_valid && std::isfinite(e0.heading_var_rad2)) epoch_heading_var_ = e0.heading_var_rad2;
    if (front && rear && e0.articulation_valid && std::isfinite(e0.articulation_var_rad2)) {
      epoch_articulation_var_ = e0.articulation_var_rad2;
    }
  }
  for (int section = 0; section < 2; ++section) {
    if (!pair_tied[section]) {
      tied_since_sec_[section] = kInf;
    } else if (tied_since_sec_[section] == kInf) {
      tied_since_sec_[section] = epoch.t_sec;
    }
  }
  record.epoch_heading_var_rad2 = epoch_heading_var_;
  record.epoch_articulation_var_rad2 = epoch_articulation_var_;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  bool all = true;
  for (int i = 0; i < kNumAntennas; ++i) {
    all = all && e0.antenna_valid[i];
    if (e0.antenna_valid[i]) mean += e0.p_WA_W[i];
  }
  const double speed = SpeedAt(epoch.t_sec, mean / kNumAntennas, all);
  record.speed_mps = speed;
  record.standing = all && Standing(epoch.t_sec);
  const ClasFractions fractions = ClasErrorFractions(smoother_, shared_of_correlated_, speed);
  if (!have_origin_) {
    bool absolute = false;
    for (int n = 0; n < p.num_factors; ++n) {
      absolute = absolute || p.factors[n].id.kind == FactorKind::kClas || p.factors[n].id.kind == FactorKind::kRtk;
    }
    if (!record.any_factor || !absolute) {
      records_.push_back(record);  // before the first absolute measurement: no state, output invalid
      return;
    }
    origin_W_ = p.origin_W;
    have_origin_ = true;
  }

  // Bias process sigmas from the fixed CLAS solutions' reported covariances (held otherwise).
  Eigen::Vector3d common_var = Eigen::Vector3d::Zero();
  int fixed = 0;
  for (int k = 0; k < p.num_factors; ++k) {
    const Factor& f = p.factors[k];
    if (f.id.kind != FactorKind::kClas || epoch.clas[f.id.index].status != FixStatus::kFix) continue;
    const Eigen::Vector3d var = epoch.clas[f.id.index].cov_W.diagonal();
    common_var += fractions.common.cwiseProduct(var);
    sigmas_.antenna_sigma[f.id.index] = fractions.antenna.cwiseProduct(var).cwiseSqrt();
    ++fixed;
  }
  if (fixed > 0) sigmas_.common_sigma = (common_var / fixed).cwiseSqrt();

  // The state guess: the per-epoch solution, else the motion prediction.
  SmootherState x = SmootherState::Zero();
  const bool first = chain_.size() == 0 && !chain_.prior().active;
  double dt = 0.0;
  if (chain_.size() > 0) {
    const ChainEpoch& prev = chain_.epoch(chain_.size() - 1);
    dt = std::max(epoch.t_sec - prev.t_sec, 1e-3);
    x = prev.x;
    x.segment<12>(kPosOffset) += dt * prev.x.segment<12>(kVelOffset);
    x.segment<3>(kCommonBiasOffset) = prev.x.segment<3>(kCommonBiasOffset).cwiseProduct(
        Eigen::Vector3d(GaussMarkovPhi(dt, sigmas_.common_tau(0)), GaussMarkovPhi(dt, sigmas_.common_tau(1)),
                        GaussMarkovPhi(dt, sigmas_.common_tau(2))));
    x.segment<12>(kAntennaBiasOffset) *= GaussMarkovPhi(dt, sigmas_.antenna_tau);
  }
  for (int i = 0; i < kNumAntennas; ++i) {
    if (e0.antenna_valid[i]) x.segment<3>(kPosOffset + 3 * i) = e0.p_WA_W[i] - origin_W_;
  }
  // The batch's guesses are never solved before Finish(): their velocities (which set the
  // transitions' headings and yaw rates) come from the per-epoch positions over guess_span.
  // The fixed lag starts from its solved previous state instead.
  if (all) {
    std::array<Eigen::Vector3d, kNumAntennas> p_now;
    for (int i = 0; i < kNumAntennas; ++i) p_now[i] = e0.p_WA_W[i];
    constexpr double kGuessSpanSec = 0.5;
    while (guess_history_.size() >= 2 && epoch.t_sec - guess_history_[1].first >= kGuessSpanSec) {
      guess_history_.pop_front();
    }
    const double span = guess_history_.empty() ? 0.0 : epoch.t_sec - guess_history_.front().first;
    if (span > 0.5 * kGuessSpanSec && span < 4.0 * kGuessSpanSec) {
      if (kind_ == SmootherKind::kBatch) {
        for (int i = 0; i < kNumAntennas; ++i) {
          x.segment<3>(kVelOffset + 3 * i) = (p_now[i] - guess_history_.front().second[i]) / span;
        }
      }
      std::array<bool, 2> crab_sample{};
      for (int section = 0; section < 2; ++section) {
        crab_sample[section] = pair_tied[section] && tied_since_sec_[section] <= guess_history_.front().first;
      }
      LearnMotion(epoch.t_sec, span, guess_history_.front().second, p_now, crab_sample);
    }
    guess_history_.emplace_back(epoch.t_sec, p_now);
  }
  chain_.PushEpoch(epoch.t_sec, x);
  const int k = chain_.size() - 1;
  if (k > 0 && kind_ == SmootherKind::kBatch) {
    pending_.push_back(PendingTransition{dt, sigmas_});  // built in Finish(), with the accelerations after it
  } else if (k > 0) {
    // The yaw rate over the last solved states (k - 1 and the one kYawSpanSec before it).
    int back = k - 1;
    while (back > 0 && chain_.epoch(k - 1).t_sec - chain_.epoch(back).t_sec < kYawSpanSec) --back;
    const std::array<double, 2> yaw_rate = back < k - 1 ? YawRates(back, k - 1) : std::array<double, 2>{};
    SetTruckMotion(chain_.epoch(k - 1).x, yaw_rate, AlongPsd(epoch.t_sec, /*centred=*/false), &sigmas_);
    // The fixed lag stands where the last second stood (the batch decides in Finish(), centred).
    TransitionSigmas sigmas = sigmas_;
    sigmas.mean_displacement_sigma_mps = HeldDisplacementSigmas(record.standing);
    report_.standing_transitions += record.standing;
    chain_.SetTransition(k - 1, std::make_shared<TransitionCost>(dt, sigmas));
  }
  if (first) {
    ChainUnary prior;
    prior.prior = std::make_shared<StatePriorCost>(smoother_.initial_velocity_sigma_mps, sigmas_);
    chain_.AddUnary(k, prior);
  }

  for (int section = 0; section < 2; ++section) {
    if (!nonholonomic_[section]) continue;
    ChainUnary u;
    const bool rear = section == 1;
    u.motion = smoother_.crab_window_sec > 0.0
                   ? std::make_shared<NonholonomicCost>(layout_, rear, AxlePoint(rear), smoother_.nonholonomic_sigma_mps,
                                                        slip_[section], EpochCrab(section, epoch.t_sec))
                   : nonholonomic_[section];
    chain_.AddUnary(k, u);
  }

  const double mb_scale = record.any_factor ? MovingBaseInformationScale(p, options_.moving_base_antenna_fraction) : 1.0;
  const Eigen::Vector3d shift = p.origin_W - origin_W_;
  for (int n = 0; record.any_factor && n < p.num_factors; ++n) {
    Factor f = p.factors[n];
    const bool clas = f.id.kind == FactorKind::kClas;
    if (f.id.kind == FactorKind::kMovingBase) f.sqrt_info *= mb_scale;
    if (clas || f.id.kind == FactorKind::kRtk) f.z += shift;
    if (clas) {
      // The CLAS factor keeps only the white part of the reported covariance: the rest is the
      // bias states' (never less than the white fraction of the reported variance).
      const Eigen::Matrix3d r = epoch.clas[f.id.index].cov_W;
      Eigen::Matrix3d white = r;
      for (int axis = 0; axis < 3; ++axis) {
        const double biases = sigmas_.common_sigma(axis) * sigmas_.common_sigma(axis) +
                              sigmas_.antenna_sigma[f.id.index](axis) * sigmas_.antenna_sigma[f.id.index](axis);
        white(axis, axis) = std::max(r(axis, axis) - biases, fractions.white(axis) * r(axis, axis));
      }
      Eigen::Matrix3d w;
      if (!Usable(SqrtInformation(white, options_, &w))) {
        w = fractions.white.cwiseProduct(r.diagonal()).cwiseSqrt().cwiseInverse().asDiagonal();
      }
      f.sqrt_info = w;
    }
    ChainUnary u;
    u.measurement = std::make_shared<EpochFactorCost>(f, clas);
    u.kernel = f.kernel;
    chain_.AddUnary(k, u);
  }
  records_.push_back(record);
}

bool Smoother::RollModelOn() const {
  return smoother_.body_roll_gain_sigma_radpmps2 > 0.0 && options_.control_point_model == ControlPointModel::kYaw;
}

std::array<double, 2> Smoother::LateralAccelerations(int k) const {
  std::array<double, 2> a{};
  // kYawSpanSec centred on k where the chain reaches (the fixed lag's newest: the last span).
  const double t = chain_.epoch(k).t_sec;
  int lo = k, hi = k;
  while (lo > 0 && t - chain_.epoch(lo - 1).t_sec <= 0.5 * kYawSpanSec + 1e-9) --lo;
  while (hi + 1 < chain_.size() && chain_.epoch(hi + 1).t_sec - t <= 0.5 * kYawSpanSec + 1e-9) ++hi;
  while (lo > 0 && chain_.epoch(hi).t_sec - chain_.epoch(lo - 1).t_sec <= kYawSpanSec + 1e-9) --lo;
  if (hi == lo) return a;
  const std::array<double, 2> omega = YawRates(lo, hi);
  const SmootherState& x = chain_.epoch(k).x;
  for (int section = 0; section < 2; ++section) {
    const int i = 2 * section;
    const Eigen::Vector2d v = 0.5 * (x.segment<2>(kVelOffset + 3 * i) + x.segment<2>(kVelOffset + 3 * i + 3));
    const double psi = SectionHeading(x, section);
    const double u = v.x() * std::cos(psi) + v.y() * std::sin(psi);
    a[section] = std::isfinite(u * omega[section]) ? u * omega[section] : 0.0;
  }
  return a;
}

void Smoother::LearnRoll(int k, const PositionCovariance& cov, const EpochRecord& record,
                         const std::array<double, 2>& a) {
  if (!RollModelOn() || !cov.allFinite() || !record.baselines_tie_all) return;
  std::array<Eigen::Vector3d, kNumAntennas> p_A;
  for (int i = 0; i < kNumAntennas; ++i) p_A[i] = chain_.epoch(k).x.segment<3>(kPosOffset + 3 * i);
  const adt::TruckState att =
      adt::TruckStateFromAntennas(p_A, layout_, adt::ControlPointRotation::kAttitude, nullptr, AttitudeOptionsOf(options_, &cov));
  const double w = att.roll_observability_m_per_rad * att.roll_observability_m_per_rad;
  if (!att.front_valid || !att.rear_valid || !(w > 0.0)) return;
  const std::array<double, 2> roll = {std::atan2(att.R_WF(2, 1), att.R_WF(2, 2)),
                                      std::atan2(att.R_WR(2, 1), att.R_WR(2, 2))};
  // The prior: one sample's roll noise (the joint's ~5 mm per epoch over the observability) against
  // the gain's sigma.
  constexpr double kJointNoiseM = 0.005;
  const double prior = std::pow(kJointNoiseM / smoother_.body_roll_gain_sigma_radpmps2, 2);
  for (int section = 0; section < 2; ++section) {
    if (!std::isfinite(roll[section]) || std::abs(roll[section]) > 0.2) continue;  // a roll solve gone astray
    roll_aa_[section] += w * a[section] * a[section];
    roll_ap_[section] += w * a[section] * roll[section];
    roll_pp_[section] += w * roll[section] * roll[section];
    ++roll_samples_[section];
    const double gain_radpmps2 = roll_ap_[section] / (roll_aa_[section] + prior);
    // Sum of w (r - k a)^2 (m^2: w is the observability squared), per degree of freedom (one
    // gain fitted), against the noise model's kJointNoiseM^2; undefined with one sample.
    const double residual_m2 = roll_pp_[section] - 2.0 * gain_radpmps2 * roll_ap_[section] +
                               gain_radpmps2 * gain_radpmps2 * roll_aa_[section];
    roll_gain_[section] = gain_radpmps2;
    roll_ratio_[section] = roll_samples_[section] < 2 ? kNaN
                                                      : std::max(residual_m2, 0.0) /
                                                            ((roll_samples_[section] - 1) * kJointNoiseM * kJointNoiseM);
    roll_passes_[section] = roll_ratio_[section] <= smoother_.body_roll_max_residual_ratio;
  }
}

bool Smoother::StandingPitchAt(bool standing) const {
  return smoother_.standing_pitch && standing && options_.control_point_model == ControlPointModel::kYaw;
}

bool Smoother::RollCorrectionAt(bool standing) const { return RollModelOn() && !StandingPitchAt(standing); }

void Smoother::CountControlPoint(const adt::StateEstimate& est, bool standing) {
  if (!est.control_point_valid) return;
  ++report_.control_point_epochs;
  if (!RollCorrectionAt(standing)) return;
  for (int section = 0; section < 2; ++section) report_.roll_applied_epochs[section] += roll_passes_[section];
}

double Smoother::MovingBaseTimeInflation(int k, double epoch_var, double smoothed_var) const {
  const double c = smoother_.moving_base_correlated_fraction;
  if (!(c > 0.0) || !std::isfinite(epoch_var) || !(smoothed_var > 0.0) || chain_.size() < 2) return 1.0;
  // The epoch interval around k: the spacing of the samples the average runs over.
  const int a = k > 0 ? k - 1 : 0, b = k > 0 ? k : 1;
  const double dt = chain_.epoch(b).t_sec - chain_.epoch(a).t_sec;
  if (!(dt > 0.0)) return 1.0;
  return CorrelatedAverageInflation(epoch_var / smoothed_var, std::exp(-dt / smoother_.moving_base_tau_sec), c);
}

adt::StateEstimate Smoother::Output(int k, const PositionCovariance& cov, const EpochRecord& record,
                                   const std::array<double, 2>& a, bool standing) const {
  adt::StateEstimate est = record.verdicts;
  const ChainEpoch& e = chain_.epoch(k);
  est.t_sec = e.t_sec;
  // Verdicts at the smoothed state: down-weighted where the kernel is active.
  for (const ChainUnary& u : e.unary) {
    if (!u.measurement) continue;
    double r[kMaxFactorDim];
    const double* params[1] = {e.x.data()};
    u.measurement->Evaluate(params, r, nullptr);
    double s = 0.0;
    for (int i = 0; i < u.measurement->num_residuals(); ++i) s += r[i] * r[i];
    const FactorId id = u.measurement->factor().id;
    if (u.kernel.IsDownWeighting(s)) {
      VerdictOf(&est, id) = FactorVerdict::kDownWeighted;
      ReasonOf(&est, id) = FactorReason::kKernel;
    }
  }
  if (!cov.allFinite()) {
    InvalidateOutputs(&est);
    return est;
  }
  std::array<Eigen::Vector3d, kNumAntennas> p_A;
  for (int i = 0; i < kNumAntennas; ++i) {
    p_A[i] = e.x.segment<3>(kPosOffset + 3 * i);
    est.antenna_valid[i] = true;
    est.p_WA_W[i] = p_A[i] + origin_W_;
  }
  // Standing: the yaw_pitch formula's control point (smoother_options.h, standing_pitch). Its
  // angles are the yaw formula's to the bit (TruckStateFromAntennas takes both from the pairs'
  // azimuths), so one state serves both.
  const bool standing_pitch = StandingPitchAt(standing);
  const ControlPointModel cp_model = standing_pitch ? ControlPointModel::kYawPitch : options_.control_point_model;
  adt::TruckStateJacobian jac;
  const adt::TruckState state =
      adt::TruckStateFromAntennas(p_A, layout_, RotationOf(cp_model), &jac, AttitudeOptionsOf(options_, &cov));
  est.heading_valid = state.front_valid;
  est.heading_rad = state.front_valid ? state.heading_rad : kNaN;
  // The smoothed angles average the baselines of neighbouring epochs as if their errors were
  // white; the multipath they carry is not (MovingBaseTimeInflation).
  est.heading_var_rad2 = kNaN;
  if (state.front_valid) {
    const double v = (jac.heading * cov * jac.heading.transpose())(0, 0);
    est.heading_var_rad2 = v * MovingBaseTimeInflation(k, record.epoch_heading_var_rad2, v);
  }
  est.antenna_azimuth_12_rad = state.front_valid ? state.antenna_azimuth_12_rad : kNaN;
  est.articulation_valid = state.front_valid && state.rear_valid;
  est.articulation_rad = est.articulation_valid ? state.articulation_rad : kNaN;
  est.articulation_var_rad2 = kNaN;
  if (est.articulation_valid) {
    const double v = (jac.articulation * cov * jac.articulation.transpose())(0, 0);
    est.articulation_var_rad2 = v * MovingBaseTimeInflation(k, record.epoch_articulation_var_rad2, v);
  }
  est.antenna_azimuth_diff_rad = est.articulation_valid ? state.antenna_azimuth_diff_rad : kNaN;
  est.control_point_valid = est.articulation_valid;
  est.p_WC_W = est.control_point_valid ? Eigen::Vector3d(state.p_WC_W + origin_W_) : Eigen::Vector3d::Constant(kNaN);
  // Propagated antenna errors plus the attitude the control-point model ignores, as the
  // per-epoch methods report it (EpochEstimator::Evaluate: ControlPointModelCovarianceAt).
  SectionTiltSigmas tilt = TiltSigmasAt(options_, record.speed_mps);
  if (est.control_point_valid && RollCorrectionAt(standing)) {
    // The body roll of the turn (the identified gains times the lateral accelerations): the yaw
    // model's control point moved by it, and only the roll it leaves in the model error.
    // A section whose gain fails the self-check keeps the level formula and the full roll sigma.
    std::array<double, 2> roll{};
    for (int s = 0; s < 2; ++s) roll[s] = roll_passes_[s] ? roll_gain_[s] * a[s] : 0.0;
    est.p_WC_W += ControlPointRollCorrection(layout_, state.heading_rad, state.heading_rear_rad, roll);
    if (roll_passes_[0]) tilt[0] = std::min(tilt[0], smoother_.body_roll_residual_sigma_rad);
    if (roll_passes_[1]) tilt[2] = std::min(tilt[2], smoother_.body_roll_residual_sigma_rad);
  }
  est.cov_WC_W = est.control_point_valid
                     ? Eigen::Matrix3d(jac.control_point * cov * jac.control_point.transpose() +
                                       ControlPointModelCovariance(cp_model, layout_,
                                                                   state.heading_rad, state.heading_rear_rad, tilt,
                                                                   options_.control_point_tilt_correlation))
                     : Eigen::Matrix3d::Constant(kNaN);
  return est;
}

adt::StateEstimate Smoother::Push(const adt::GnssEpoch& epoch) {
  const auto wall = std::chrono::steady_clock::now();
  const auto cpu = ThreadCpuClock::now();
  const int before = chain_.size();
  AddEpoch(epoch);
  ++report_.epochs;
  adt::StateEstimate out;
  if (kind_ == SmootherKind::kBatch || chain_.size() == before) {
    out = records_.back().verdicts;
    InvalidateOutputs(&out);
    if (kind_ == SmootherKind::kFixedLag) records_.pop_back();
    return out;
  }
  // Gauss-Newton on the rho'-weighted information: the last iteration's S_N^-1 is the newest
  // state's marginal (at the linearisation point before the last, small, step).
  SmootherMatrix cov;
  const ChainSolveReport r = chain_.Solve(smoother_.fixed_lag_iterations, smoother_.step_tolerance_m, false, &cov,
                                          /*line_search=*/false);
  report_.iterations += r.iterations;
  report_.failed = report_.failed || r.failed;
  const bool cov_ok = !r.failed && r.iterations > 0;
  const PositionCovariance pos =
      cov_ok ? PositionCovariance(cov.topLeftCorner<12, 12>()) : PositionCovariance::Constant(kNaN);
  const int newest = chain_.size() - 1;
  const std::array<double, 2> accel = RollModelOn() ? LateralAccelerations(newest) : std::array<double, 2>{};
  LearnRoll(newest, pos, records_.back(), accel);
  out = Output(newest, pos, records_.back(), accel, records_.back().standing);
  CountControlPoint(out, records_.back().standing);
  out.report.iterations = r.iterations;
  out.report.initial_cost = r.initial_cost;
  out.report.final_cost = r.final_cost;
  out.report.termination = r.failed ? SolveTermination::kFailed
                           : r.converged ? SolveTermination::kConverged
                                         : SolveTermination::kMaxIterations;
  // Keep the window: marginalise states older than window_sec before the newest.
  while (chain_.size() > 2 && chain_.epoch(chain_.size() - 1).t_sec - chain_.epoch(0).t_sec > smoother_.window_sec + 1e-9) {
    if (!chain_.MarginalizeFront()) break;
    records_.pop_front();
  }
  while (static_cast<int>(records_.size()) > chain_.size()) records_.pop_front();
  report_.solve_sec += std::chrono::duration<double>(ThreadCpuClock::now() - cpu).count();
  out.report.solve_time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - wall).count();
  return out;
}

std::vector<adt::StateEstimate> Smoother::Finish() {
  std::vector<adt::StateEstimate> out;
  if (kind_ != SmootherKind::kBatch) return out;
  const auto cpu = ThreadCpuClock::now();
  // The transitions, each with the heading and yaw rate of the state it starts from and the
  // acceleration around it: first the guesses', then (truck motion) the solution's, which the
  // baselines keep right where the guesses are extrapolations (a CLAS outage).
  auto build_transitions = [&](bool from_guesses) {
    int lo = 0, hi = 0;  // the epochs kYawSpanSec / 2 before and after k (centred yaw rate)
    for (std::size_t k = 0; k < pending_.size(); ++k) {
      PendingTransition& p = pending_[k];
      const ChainEpoch& from = chain_.epoch(static_cast<int>(k));
      while (from.t_sec - chain_.epoch(lo).t_sec > 0.5 * kYawSpanSec) ++lo;
      while (hi + 1 < chain_.size() && chain_.epoch(hi).t_sec - from.t_sec < 0.5 * kYawSpanSec) ++hi;
      hi = std::max(hi, static_cast<int>(k) + 1);
      // The guesses' positions are extrapolations where the per-epoch solution is missing (their
      // pair headings then mean nothing); their velocities carry the last yaw rates on.
      SetTruckMotion(from.x, from_guesses ? VelocityYawRates(from.x) : YawRates(lo, hi), AlongPsd(from.t_sec, true),
                     &p.sigmas);
      chain_.SetTransition(static_cast<int>(k), std::make_shared<TransitionCost>(p.dt_sec, p.sigmas));
    }
  };
  // Standstill, centred: an epoch stands where every per-epoch verdict over the next
  // speed_window_sec (each looking one window back) does; a transition where both its ends do.
  const int leading = static_cast<int>(records_.size()) - chain_.size();
  std::vector<bool> stands(chain_.size(), false);
  if (smoother_.standstill_speed_mps > 0.0) {
    int until = 0;  // the first epoch from k on that does not stand or is beyond k's window
    for (int k = 0; k < chain_.size(); ++k) {
      until = std::max(until, k);
      while (until < chain_.size() && records_[leading + until].standing &&
             chain_.epoch(until).t_sec - chain_.epoch(k).t_sec <= smoother_.speed_window_sec + 1e-9) {
        ++until;
      }
      stands[k] = records_[leading + k].standing &&
                  (until == chain_.size() ||
                   chain_.epoch(until).t_sec - chain_.epoch(k).t_sec > smoother_.speed_window_sec + 1e-9);
    }
  }
  for (std::size_t k = 0; k < pending_.size(); ++k) {
    const bool standing = stands[k] && stands[k + 1];
    pending_[k].sigmas.mean_displacement_sigma_mps = HeldDisplacementSigmas(standing);
    report_.standing_transitions += standing;
  }
  // Each epoch's crab from the window centred on it (the slip gain is the whole run's by now).
  for (int section = 0; section < 2; ++section) {
    for (std::size_t k = 0; k < batch_crabs_[section].size(); ++k) {
      const double t = chain_.epoch(static_cast<int>(k)).t_sec, half = 0.5 * smoother_.crab_window_sec;
      *batch_crabs_[section][k] = CrabOver(section, t - half, t + half, batch_crab_displacement_sigma_m_[section][k]);
      NoteCrab(section, *batch_crabs_[section][k]);
    }
  }
  build_transitions(/*from_guesses=*/true);
  ChainSolveReport r = chain_.Solve(smoother_.max_iterations, smoother_.step_tolerance_m, false);
  int iterations = r.iterations;
  const int passes = smoother_.accel_psd_along_m2ps3 > 0.0 ? smoother_.motion_relinearisations : 0;
  for (int pass = 0; pass < passes && !r.failed; ++pass) {
    build_transitions(/*from_guesses=*/false);
    r = chain_.Solve(smoother_.max_iterations, smoother_.step_tolerance_m, false);
    iterations += r.iterations;
  }
  pending_ = {};
  r.iterations = iterations;
  report_.iterations = r.iterations;
  report_.converged = r.converged;
  report_.failed = r.failed;
  std::vector<PositionCovariance> cov;
  if (r.failed || !chain_.PositionMarginals(&cov)) cov.assign(chain_.size(), PositionCovariance::Constant(kNaN));
  out.reserve(records_.size());
  for (int k = 0; k < leading; ++k) {
    out.push_back(records_[k].verdicts);
    InvalidateOutputs(&out.back());
  }
  // The body-roll gains of the whole run first, then every output with them.
  std::vector<std::array<double, 2>> accel(chain_.size());
  for (int k = 0; k < chain_.size() && RollModelOn(); ++k) {
    accel[k] = LateralAccelerations(k);
    LearnRoll(k, cov[k], records_[leading + k], accel[k]);
  }
  for (int k = 0; k < chain_.size(); ++k) {
    out.push_back(Output(k, cov[k], records_[leading + k], accel[k], stands[k]));
    CountControlPoint(out.back(), stands[k]);
    out.back().report.iterations = r.iterations;
    out.back().report.final_cost = r.final_cost;
    out.back().report.termination = r.failed      ? SolveTermination::kFailed
                                    : r.converged ? SolveTermination::kConverged
                                                  : SolveTermination::kMaxIterations;
  }
  report_.solve_sec += std::chrono::duration<double>(ThreadCpuClock::now() - cpu).count();
  return out;
}

}  // namespace adt::est

#include "sim/gnss/fault_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "sim/gnss/fix_state_machine.h"
#include "sim/gnss/wrong_fix_geometry.h"

namespace adt::gnss {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
Eigen::Vector3d ToVector(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
}  // namespace

Eigen::Vector3d GeometrySource::WrongFixOffset(double t_sec, double wavelength_m, int skip) const {
  std::vector<SatelliteLook> looks;
  sky_->Visible(t_sec, &looks);
  const auto ranked = RankWrongFixCandidates(BuildDdGeometry(looks), wavelength_m);
  return PickWrongFixOffset(ranked, faults_.geometry_offset_min_m, faults_.geometry_offset_max_m, skip);
}

Eigen::Vector3d GeometrySource::SlipOffset(double t_sec, double wavelength_m, int cycles) const {
  std::vector<SatelliteLook> looks;
  sky_->Visible(t_sec, &looks);
  const DdGeometry g = BuildDdGeometry(looks);
  if (!g.valid) return Eigen::Vector3d::Zero();
  // Rows follow `looks` without the reference (the highest); the lowest satellite is never it.
  int ref = 0, low = 0;
  for (int s = 1; s < static_cast<int>(looks.size()); ++s) {
    if (looks[s].elevation_rad > looks[ref].elevation_rad) ref = s;
    if (looks[s].elevation_rad < looks[low].elevation_rad) low = s;
  }
  Eigen::VectorXd y = Eigen::VectorXd::Zero(g.G.rows());
  y[low < ref ? low : low - 1] = cycles * wavelength_m;
  return WlsOffset(g, y);
}

FaultWindow FaultWindow::Scheduled(double start_sec, double duration_sec, std::uint32_t id) {
  FaultWindow w;
  w.start_sec_ = start_sec;
  w.end_sec_ = start_sec + duration_sec;
  w.id_ = id;
  return w;
}

FaultWindow FaultWindow::Random(double rate_per_hour, double mean_duration_sec, RandomStream stream, FaultIds* ids) {
  FaultWindow w;
  w.random_ = true;
  w.rate_per_sec_ = rate_per_hour / 3600.0;
  w.mean_duration_sec_ = mean_duration_sec;
  w.stream_ = stream;
  w.ids_ = ids;
  return w;
}

std::uint32_t FaultWindow::Update(double t_sec) {
  const std::uint32_t before = active_id_;
  if (!random_) {
    active_id_ = (t_sec >= start_sec_ && t_sec < end_sec_) ? id_ : 0;
    began_ = active_id_ != 0 && before == 0;
    return active_id_;
  }
  if (!started_) {
    started_ = true;
    if (rate_per_sec_ > 0.0) {
      start_sec_ = t_sec + stream_.Exponential(1.0 / rate_per_sec_);
      end_sec_ = start_sec_ + stream_.Exponential(mean_duration_sec_);
    } else {
      start_sec_ = end_sec_ = kInf;
    }
  }
  bool ended = false;
  while (t_sec >= end_sec_) {
    ended = true;
    start_sec_ = end_sec_ + stream_.Exponential(1.0 / rate_per_sec_);
    end_sec_ = start_sec_ + stream_.Exponential(mean_duration_sec_);
  }
  const bool active = t_sec >= start_sec_;
  if (!active) {
    active_id_ = 0;
  } else if (before == 0 || ended) {
    active_id_ = ids_->Next();
  }
  began_ = active && (before == 0 || ended);
  return active_id_;
}

void Stamp(InjectedError* e, std::uint32_t id, FaultKind kind) {
  e->fault_id = id;
  e->fault_kind = kind;
}

void ApplyClasOffset(const FaultContext& ctx, int i, const Eigen::Vector3d& offset_W, bool wrong_fix,
                     std::uint32_t id, FaultKind kind, GnssEpoch* epoch, GnssErrorTruth* errors) {
  PositionSolution& out = epoch->clas[i];
  InjectedError& e = errors->clas[i];
  e.fault += offset_W;
  if (out.status == FixStatus::kNone) return;
  if (wrong_fix) {
    // Reported as fix: the float / single error goes with the status.
    out.status = FixStatus::kFix;
    out.cov_W = ctx.clas_fix_cov_W[i];
    out.p_W = e.true_value + e.common + e.independent + e.white + e.fault;
    e.is_wrong_fix = true;
  } else {
    out.p_W += offset_W;
  }
  e.total = out.p_W - e.true_value;
  Stamp(&e, id, kind);
}

bool ApplyBaselineOffset(const FaultContext& ctx, int m, const Eigen::Vector3d& offset_W, bool force_fix,
                         bool only_if_fixed, bool wrong_fix, std::uint32_t id, FaultKind kind, GnssEpoch* epoch,
                         GnssErrorTruth* errors) {
  BaselineSolution& out = epoch->moving_base[m];
  InjectedError& e = errors->moving_base[m];
  if (out.status == FixStatus::kNone) return false;
  if (only_if_fixed && out.status != FixStatus::kFix) return false;
  e.fault += offset_W;
  if (force_fix && out.status != FixStatus::kFix) {
    out.status = FixStatus::kFix;
    out.cov_W = ctx.mb_fix_cov_W[m];
    out.b_W = e.true_value + e.independent + e.white + e.fault;
  } else {
    out.b_W += offset_W;
  }
  e.is_wrong_fix = e.is_wrong_fix || wrong_fix;
  e.total = out.b_W - e.true_value;
  Stamp(&e, id, kind);
  return true;
}

Eigen::Vector3d ScheduledOffset(const ScheduledFault& f, const FaultContext& ctx, RandomStream* stream, bool slip) {
  const Eigen::Vector3d explicit_W = ToVector(f.offset_W_m);
  if (explicit_W.norm() > 0.0) return explicit_W;
  if (f.geometry && ctx.geometry != nullptr) {
    const double sign = f.cycles < 0 ? -1.0 : 1.0;
    const Eigen::Vector3d g = slip ? ctx.geometry->SlipOffset(ctx.t_sec, f.wavelength_m, f.cycles)
                                   : sign * ctx.geometry->WrongFixOffset(ctx.t_sec, f.wavelength_m, 0);
    if (g.norm() > 0.0) return g;  // fewer than 5 satellites: no geometry, fall back to a line of sight
  }
  Eigen::Vector3d direction = ToVector(f.direction_W);
  if (direction.norm() == 0.0) direction = RandomLineOfSight(stream);
  return f.cycles * f.wavelength_m * direction.normalized();
}

double WrongFixRatio(double threshold, double mean_extra, RandomStream* stream) {
  return threshold + stream->Exponential(mean_extra);
}

std::vector<std::unique_ptr<FaultModel>> MakeFaultModels(const GnssOptions& options, std::uint64_t seed,
                                                         FaultIds* ids) {
  const FaultOptions& f = options.faults;
  std::vector<std::unique_ptr<FaultModel>> models;
  // Re-fix biases first: they belong to the nominal solution the other faults then act on.
  const Eigen::Vector3d refix_sigma_W(options.clas.refix_bias_sigma_h_m, options.clas.refix_bias_sigma_h_m,
                                      options.clas.refix_bias_sigma_v_m);
  if (options.noise_scale > 0.0 && refix_sigma_W.norm() > 0.0) {
    for (int i = 0; i < kNumAntennas; ++i) {
      const std::string a = "antenna" + std::to_string(i + 1);
      FaultSpec spec{.target = i,
                     .scheduled = nullptr,
                     .window = FaultWindow(),
                     .stream = RandomStream(seed, "gnss/clas/" + a + "/refix_bias"),
                     .faults = &f,
                     .target_is_pair = false,
                     .ids = ids};
      models.push_back(MakeClasRefixBias(spec, options.noise_scale * refix_sigma_W));
    }
  }
  for (std::size_t k = 0; k < f.scheduled.size(); ++k) {
    const ScheduledFault& s = f.scheduled[k];
    FaultSpec spec{.target = -1,
                   .scheduled = &s,
                   .window = FaultWindow::Scheduled(s.start_sec, s.duration_sec, static_cast<std::uint32_t>(k + 1)),
                   .stream = RandomStream(seed, "gnss/faults/scheduled" + std::to_string(k)),
                   .faults = &f};
    switch (s.kind) {
      case FaultKind::kClasWrongFix:
        spec.target = ParseAntennaTarget(s.target);
        models.push_back(MakeClasWrongFix(spec));
        break;
      case FaultKind::kPairWrongFix:
        spec.target = ParsePairTarget(s.target);
        models.push_back(MakePairWrongFix(spec));
        break;
      case FaultKind::kAntennaWrongFix:
        spec.target = ParseAntennaTarget(s.target);
        models.push_back(MakeAntennaWrongFix(spec));
        break;
      case FaultKind::kAntennaSlip:
        spec.target = ParseAntennaTarget(s.target);
        models.push_back(MakeAntennaSlip(spec));
        break;
      case FaultKind::kStaleBase:
        spec.target = ParseAntennaTarget(s.target);
        models.push_back(MakeStaleBase(spec));
        break;
      case FaultKind::kClasJumpCommon:
        models.push_back(MakeClasJumpCommon(spec));
        break;
      case FaultKind::kDropout:
        if (ParsePairTarget(s.target) >= 0) {
          spec.target = ParsePairTarget(s.target);
          spec.target_is_pair = true;
        } else {
          spec.target = ParseAntennaTarget(s.target);  // -1 for "all"
        }
        models.push_back(MakeDropout(spec));
        break;
      case FaultKind::kStuck:
        spec.target = ParseAntennaTarget(s.target);
        models.push_back(MakeStuck(spec));
        break;
      case FaultKind::kLatency:
        spec.target = ParseAntennaTarget(s.target);
        models.push_back(MakeLatency(spec));
        break;
      default:
        ADT_CHECK(false && "kind not schedulable (IsValid)");
    }
  }
  // Random faults by rate: one model per target, each with its own window and draw streams.
  const double ns = options.noise_scale;
  auto random = [&](const std::string& name, double rate, double mean_sec, int target) {
    FaultSpec spec{.target = target,
                   .scheduled = nullptr,
                   .window = FaultWindow::Random(ns > 0.0 ? rate : 0.0, mean_sec,
                                                 RandomStream(seed, "gnss/faults/" + name + "/window"), ids),
                   .stream = RandomStream(seed, "gnss/faults/" + name),
                   .faults = &f};
    return spec;
  };
  for (int i = 0; i < kNumAntennas; ++i) {
    const std::string a = "antenna" + std::to_string(i + 1);
    if (f.antenna_wrong_fix_rate_per_hour > 0.0) {
      models.push_back(MakeAntennaWrongFix(
          random("antenna_wrong_fix/" + a, f.antenna_wrong_fix_rate_per_hour, f.antenna_fault_mean_duration_sec, i)));
    }
    if (f.antenna_slip_rate_per_hour > 0.0) {
      models.push_back(MakeAntennaSlip(
          random("antenna_slip/" + a, f.antenna_slip_rate_per_hour, f.antenna_fault_mean_duration_sec, i)));
    }
    if (f.stale_base_rate_per_hour > 0.0 && i < kNumAntennas - 1) {
      models.push_back(
          MakeStaleBase(random("stale_base/" + a, f.stale_base_rate_per_hour, f.stale_base_mean_duration_sec, i)));
    }
  }
  std::stable_sort(models.begin(), models.end(),
                   [](const auto& a, const auto& b) { return a->phase() < b->phase(); });
  return models;
}

}  // namespace adt::gnss

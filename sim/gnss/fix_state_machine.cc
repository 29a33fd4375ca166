#include "sim/gnss/fix_state_machine.h"

#include <cmath>
#include <limits>

#include "core/angles.h"
#include "core/error.h"

namespace adt::gnss {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinElevationRad = DegToRad(15.0);
}  // namespace

Eigen::Vector3d RandomLineOfSight(RandomStream* stream) {
  const double azimuth = stream->Uniform(0.0, 2.0 * kPi);
  const double sin_el = stream->Uniform(std::sin(kMinElevationRad), 1.0);
  const double cos_el = std::sqrt(1.0 - sin_el * sin_el);
  return {cos_el * std::cos(azimuth), cos_el * std::sin(azimuth), sin_el};
}

Eigen::Vector3d RandomWrongFixOffset(const std::vector<double>& wavelengths_m, RandomStream* stream) {
  ADT_CHECK(!wavelengths_m.empty());
  const double lambda = wavelengths_m[stream->UniformInt(wavelengths_m.size())];
  const double cycles = stream->Bernoulli(0.5) ? 1.0 : -1.0;
  return cycles * lambda * RandomLineOfSight(stream);
}

FixStateMachine::FixStateMachine(const FixStateOptions& options, double timing_scale, bool has_single,
                                 WrongFixParams wrong, RandomStream stream)
    : options_(options), timing_scale_(timing_scale), has_single_(has_single), wrong_params_(std::move(wrong)),
      stream_(stream) {}

double FixStateMachine::RefixDelay(double outage_sec) {
  const double mean =
      outage_sec <= options_.long_outage_threshold_sec ? options_.refix_short_outage_sec : options_.refix_long_outage_sec;
  const double u = stream_.Uniform(-1.0, 1.0);
  return timing_scale_ * mean * (1.0 + options_.refix_spread_fraction * u);
}

void FixStateMachine::Restart(double t_sec, double fix_delay_sec) {
  mode_ = Mode::kAcquire;
  reinit_sec_ = t_sec;
  single_until_sec_ = t_sec + (has_single_ ? timing_scale_ * options_.acquire_single_sec : 0.0);
  // The first fix cannot come before the single phase is over.
  fix_at_sec_ = std::max(t_sec + fix_delay_sec, single_until_sec_);
}

void FixStateMachine::FixEvent(double t_sec) {
  mode_ = Mode::kFixed;
  const double rate_per_sec = options_.float_episode_rate_per_hour / 3600.0;
  episode_at_sec_ = (timing_scale_ > 0.0 && rate_per_sec > 0.0) ? t_sec + stream_.Exponential(1.0 / rate_per_sec) : kInf;
  const bool in_burst = t_sec - reinit_sec_ <= wrong_params_.burst_window_sec;
  const double p = in_burst ? std::max(wrong_params_.burst_probability, wrong_params_.probability)
                            : wrong_params_.probability;
  if (timing_scale_ > 0.0 && p > 0.0 && stream_.Bernoulli(p)) {
    wrong_ = true;
    ++wrong_events_;
    wrong_offset_W_ = RandomWrongFixOffset(wrong_params_.wavelengths_m, &stream_);
    wrong_until_sec_ = t_sec + stream_.Exponential(wrong_params_.mean_duration_sec);
  }
}

FixStatus FixStateMachine::Update(double t_sec, bool sky_visible) {
  if (!started_) {
    started_ = true;
    Restart(t_sec, timing_scale_ * (options_.ttff_min_sec + (options_.ttff_mean_extra_sec > 0.0
                                                                 ? stream_.Exponential(options_.ttff_mean_extra_sec)
                                                                 : 0.0)));
  }
  if (!sky_visible) {
    if (mode_ != Mode::kBlocked) {
      mode_ = Mode::kBlocked;
      blocked_since_sec_ = t_sec;
      wrong_ = false;
    }
    return FixStatus::kNone;
  }
  if (mode_ == Mode::kBlocked) Restart(t_sec, RefixDelay(t_sec - blocked_since_sec_));
  if (mode_ == Mode::kAcquire && t_sec >= single_until_sec_) mode_ = Mode::kConverge;
  if (mode_ == Mode::kConverge && t_sec >= fix_at_sec_) FixEvent(t_sec);
  if (mode_ == Mode::kFixed && wrong_ && t_sec >= wrong_until_sec_) {
    // The receiver noticed: ambiguities reset, float until re-fixed.
    wrong_ = false;
    Restart(t_sec, RefixDelay(0.0));
    mode_ = Mode::kConverge;
  }
  if (mode_ == Mode::kFixed && t_sec >= episode_at_sec_) {
    mode_ = Mode::kEpisode;
    wrong_ = false;
    episode_end_sec_ = t_sec + stream_.Exponential(options_.float_episode_mean_sec);
  }
  if (mode_ == Mode::kEpisode && t_sec >= episode_end_sec_) FixEvent(t_sec);

  switch (mode_) {
    case Mode::kAcquire:
      return has_single_ ? FixStatus::kSingle : FixStatus::kFloat;
    case Mode::kConverge:
    case Mode::kEpisode:
      return FixStatus::kFloat;
    case Mode::kFixed:
      return FixStatus::kFix;
    case Mode::kBlocked:
      break;
  }
  return FixStatus::kNone;
}

}  // namespace adt::gnss

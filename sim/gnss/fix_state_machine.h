// Status of one receiver solution over time: start-up (single, then float until the first fix),
// random float episodes while fixed, loss of sky (none) and re-fix after it, and random wrong
// fixes at fix events (held until reset). One instance per CLAS antenna, per moving-base pair and
// per RTK antenna, each drawing from its own named RandomStream. See FixStateOptions for the
// timing model.
//
// Usage:
//   FixStateMachine clas1(options.clas.status, timing_scale, /*has_single=*/true, wrong,
//                         adt::RandomStream(seed, "gnss/clas/state/antenna1"));
//   adt::FixStatus s = clas1.Update(truth.t_sec, sky_visible);   // once per epoch, t increasing
//   if (clas1.wrong_fix()) offset_W += clas1.wrong_fix_offset_W();
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rng.h"
#include "core/types.h"
#include "sim/gnss/gnss_options.h"

namespace adt::gnss {

struct WrongFixParams {
  double probability = 0.0;        // per fix event
  double burst_probability = 0.0;  // per fix event within burst_window_sec of (re)initialisation
  double burst_window_sec = 10.0;
  double mean_duration_sec = 60.0;  // then the receiver resets (float, re-fix)
  std::vector<double> wavelengths_m;
};

// A random whole-wavelength offset: cycles in {-1, +1} times a wavelength picked from the list,
// along a line of sight with elevation in [15, 90] deg (sin(elevation) uniform).
Eigen::Vector3d RandomWrongFixOffset(const std::vector<double>& wavelengths_m, RandomStream* stream);
// A random unit line-of-sight vector in W (ENU) with elevation in [15, 90] deg.
Eigen::Vector3d RandomLineOfSight(RandomStream* stream);

class FixStateMachine {
 public:
  // timing_scale = 0 removes every random delay and episode (noise_scale = 0): always fix while
  // the sky is visible. has_single: absolute solutions pass through single; baselines do not.
  FixStateMachine(const FixStateOptions& options, double timing_scale, bool has_single, WrongFixParams wrong,
                  RandomStream stream);

  FixStatus Update(double t_sec, bool sky_visible);
  bool wrong_fix() const { return wrong_; }
  const Eigen::Vector3d& wrong_fix_offset_W() const { return wrong_offset_W_; }
  // Number of wrong-fix events so far (a new value = a new wrong fix, for the fault id).
  int wrong_fix_events() const { return wrong_events_; }
  // Replaces the offset of the current wrong fix (e.g. by one from the sky geometry).
  void set_wrong_fix_offset_W(const Eigen::Vector3d& offset_W) { wrong_offset_W_ = offset_W; }

 private:
  enum class Mode { kAcquire, kConverge, kFixed, kEpisode, kBlocked };
  void Restart(double t_sec, double fix_delay_sec);
  void FixEvent(double t_sec);
  double RefixDelay(double outage_sec);

  FixStateOptions options_;
  double timing_scale_;
  bool has_single_;
  WrongFixParams wrong_params_;
  RandomStream stream_;
  bool started_ = false;
  Mode mode_ = Mode::kAcquire;
  double single_until_sec_ = 0.0;
  double fix_at_sec_ = 0.0;
  double episode_at_sec_ = 0.0;
  double episode_end_sec_ = 0.0;
  double blocked_since_sec_ = 0.0;
  double reinit_sec_ = 0.0;
  bool wrong_ = false;
  double wrong_until_sec_ = 0.0;
  Eigen::Vector3d wrong_offset_W_ = Eigen::Vector3d::Zero();
  int wrong_events_ = 0;
};

}  // namespace adt::gnss

// Solution-level GNSS emulator: turns the truck's truth into what four receivers would report at
// one epoch (GnssEpoch: CLAS per antenna, moving-base RTK for the six pairs, reference-station
// RTK per antenna) and records every injected error in a side stream (GnssErrorTruth) that only
// evaluation may read. No observation-level simulation: the error processes, status machines
// and faults of GnssOptions act directly on positions and baselines.
//
// Semantics of the output (see also core/types.h and io/GNSS_CSV.md):
// - Status none: the receiver output nothing; p_W / b_W and cov_W are NaN, ratio 0.
// - Baselines b_W = p_W(rover) - p_W(base), pairs in kPairs order.
// - cov_W is the covariance the receiver reports: the model variance of its current status times
//   reported_cov_scale_*^2, never below reported_sigma_floor_m^2. A wrong fix reports as fix.
// - InjectedError: total = measured - true; common + independent + white + status error +
//   fault = total (the status error, float/single, is total minus the other four).
// - Every random process owns a RandomStream named after it ("gnss/clas/common",
//   "gnss/clas/antenna3", "gnss/clas/state/antenna1", "gnss/mb/antenna2", "gnss/mb/pair1-2/state",
//   "gnss/rtk/antenna4", "gnss/sky/common", ...) seeded from scenario_seed, and draws a fixed
//   number of values per epoch for noise, so one antenna's options or faults never change
//   another antenna's noise.
// - Faults: one FaultModel per kind (sim/gnss/fault_model.h) acts on the nominal epoch; every
//   faulty measurement carries its fault id and kind in the side stream (scheduled fault k has id
//   k + 1; random faults, including the status machines' random wrong fixes, get fresh ids).
//
// Usage:
//   adt::gnss::GnssEmulator gnss(options, scenario_seed);
//   for (const adt::TruthSample& truth : samples_at_rate_hz) {   // t_sec strictly increasing
//     adt::GnssEpoch epoch;
//     adt::GnssErrorTruth errors;
//     gnss.Measure(truth, &epoch, &errors);
//   }
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/types.h"
#include "sim/gnss/fault_model.h"
#include "sim/gnss/fix_state_machine.h"
#include "sim/gnss/gauss_markov.h"
#include "sim/gnss/gnss_options.h"
#include "sim/gnss/sky_model.h"

namespace adt::gnss {

class GnssEmulator {
 public:
  // options must be valid (IsValid); checked with ADT_CHECK.
  GnssEmulator(const GnssOptions& options, std::uint64_t scenario_seed);

  // One epoch. truth.t_sec must increase strictly from call to call. errors may be null.
  void Measure(const TruthSample& truth, GnssEpoch* epoch, GnssErrorTruth* errors);

  const GnssOptions& options() const { return options_; }

 private:
  struct ClasAntenna {
    GaussMarkov3 independent, white, float_error, single_error;
    FixStateMachine state;
    int wrong_events_seen = 0;
    std::uint32_t wrong_fix_id = 0;
  };
  struct RtkAntenna {
    GaussMarkov3 independent, white, float_error, single_error;
    FixStateMachine state;
  };
  struct MbAntenna {
    GaussMarkov3 correlated, white;
  };
  struct MbPair {
    GaussMarkov3 float_error;
    FixStateMachine state;
    RandomStream ratio_stream;
    GaussMarkov3 noise;           // per-pair white noise
    RandomStream wrong_stream;  // geometry offset and ratio of random wrong fixes
    int wrong_events_seen = 0;
    std::uint32_t wrong_fix_id = 0;
    double wrong_ratio = 0.0;
  };

  bool SkyVisible(int antenna, const TruthSample& truth, double t_sec) const;
  void UpdateBlockage(double t_sec);

  GnssOptions options_;
  double timing_scale_;
  EnvironmentParams environment_;
  // The fault models point at the options, the sky and the id source: all on the heap, so the
  // emulator can be moved (the addresses stay).
  struct FaultState {
    FaultState(const GnssOptions& options, std::uint64_t seed);
    GnssOptions options;
    SimpleSkyModel sky;
    GeometrySource geometry;
    FaultIds ids;
    std::vector<std::unique_ptr<FaultModel>> models;
  };
  std::unique_ptr<FaultState> faults_;
  GaussMarkov3 clas_common_;
  GaussMarkov3 rtk_common_;
  std::vector<ClasAntenna> clas_;
  std::vector<RtkAntenna> rtk_;
  std::vector<MbAntenna> mb_antenna_;
  std::vector<MbPair> mb_pair_;
  RandomStream sky_stream_;
  double block_start_sec_ = 0.0;
  double block_end_sec_ = 0.0;
  bool started_ = false;
  double last_t_sec_ = 0.0;
};

}  // namespace adt::gnss

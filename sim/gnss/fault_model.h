// One fault model per kind, behind one interface. The emulator forms each epoch's nominal output
// (error processes and status machines), then hands it to every FaultModel in phase order:
// content faults (what the receiver computes: wrong fixes, slips, stale base, jumps), then output
// faults (what it emits: stuck, latency), then dropouts. A model changes the output and the
// injected-error side stream consistently (InjectedError::fault and total) and stamps its fault
// id and kind on every measurement it affects at that epoch, so evaluation reads fault spans
// instead of inferring them. A measurement under two faults carries the stamp of the later one.
//
// Adding a kind: one file `<kind>.cc` implementing FaultModel, one Make* factory below, and its
// test; the emulator builds models from ScheduledFault / FaultOptions in MakeFaultModels.
//
// Usage (inside GnssEmulator::Measure):
//   FaultContext ctx{t_sec, dt_sec, truth, fix_cov, &geometry};
//   for (auto& m : models) m->Apply(ctx, &epoch, &errors);     // every epoch, active or not
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/rng.h"
#include "core/types.h"
#include "sim/gnss/gnss_options.h"
#include "sim/gnss/sky_model.h"

namespace adt::gnss {

// Hands out fault ids: 1..N for the scheduled faults (their position in the list), then one
// fresh id per random occurrence, in the deterministic order the occurrences start.
class FaultIds {
 public:
  explicit FaultIds(std::uint32_t first_random) : next_(first_random) {}
  std::uint32_t Next() { return next_++; }

 private:
  std::uint32_t next_;
};

// Wrong-fix offsets from the sky: the ranked candidates of the geometry at one instant.
class GeometrySource {
 public:
  GeometrySource(const SkyModel* sky, const FaultOptions& faults) : sky_(sky), faults_(faults) {}
  // Offset of the skip-th ranked integer candidate in the configured magnitude band at t_sec.
  Eigen::Vector3d WrongFixOffset(double t_sec, double wavelength_m, int skip) const;
  // Offset of `cycles` on the lowest satellite (one satellite's slip, the WLS projection).
  Eigen::Vector3d SlipOffset(double t_sec, double wavelength_m, int cycles) const;
  const FaultOptions& faults() const { return faults_; }

 private:
  const SkyModel* sky_;
  const FaultOptions& faults_;
};

// What a model may read at one epoch besides the output it changes.
struct FaultContext {
  double t_sec = 0.0;
  const TruthSample* truth = nullptr;
  // Covariance each measurement reports when fixed (for faults that report a float as fix).
  std::array<Eigen::Matrix3d, kNumAntennas> clas_fix_cov_W;
  std::array<Eigen::Matrix3d, kNumPairs> mb_fix_cov_W;
  double ratio_threshold = 3.0;
  const GeometrySource* geometry = nullptr;
};

// When a fault is active: a scheduled window [start, start + duration) with a fixed id, or a
// Poisson process (rate, exponential hold) drawing from its own stream with fresh ids.
class FaultWindow {
 public:
  static FaultWindow Scheduled(double start_sec, double duration_sec, std::uint32_t id);
  static FaultWindow Random(double rate_per_hour, double mean_duration_sec, RandomStream stream, FaultIds* ids);
  // Advances to t_sec (non-decreasing); the id of the active occurrence or 0.
  std::uint32_t Update(double t_sec);
  // True at the first epoch of an occurrence (after Update).
  bool began() const { return began_; }
  RandomStream* stream() { return &stream_; }
  bool random() const { return random_; }

  FaultWindow() : stream_(0) {}  // never active

 private:
  bool random_ = false;
  double start_sec_ = 0.0, end_sec_ = -1.0;
  double rate_per_sec_ = 0.0, mean_duration_sec_ = 0.0;
  bool started_ = false;
  RandomStream stream_;
  FaultIds* ids_ = nullptr;
  std::uint32_t id_ = 0, active_id_ = 0;
  bool began_ = false;
};

class FaultModel {
 public:
  enum class Phase { kContent = 0, kOutput = 1, kDropout = 2 };
  virtual ~FaultModel() = default;
  virtual Phase phase() const { return Phase::kContent; }
  virtual FaultKind kind() const = 0;
  // Called at every epoch in time order, active or not (models keep their own history).
  virtual void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) = 0;
};

// Helpers shared by the models.
void Stamp(InjectedError* e, std::uint32_t id, FaultKind kind);
// Adds offset_W to a CLAS solution's content and reports it as fix (if it is not none).
void ApplyClasOffset(const FaultContext& ctx, int antenna, const Eigen::Vector3d& offset_W, bool wrong_fix,
                     std::uint32_t id, FaultKind kind, GnssEpoch* epoch, GnssErrorTruth* errors);
// Adds offset_W to a baseline; force_fix reports a float as fix (the float error goes, the fixed
// covariance is reported); a none baseline stays none. Returns false if nothing was changed.
bool ApplyBaselineOffset(const FaultContext& ctx, int pair, const Eigen::Vector3d& offset_W, bool force_fix,
                         bool only_if_fixed, bool wrong_fix, std::uint32_t id, FaultKind kind, GnssEpoch* epoch,
                         GnssErrorTruth* errors);
// The offset of a scheduled wrong fix / slip: explicit, geometry or cycles x wavelength.
Eigen::Vector3d ScheduledOffset(const ScheduledFault& f, const FaultContext& ctx, RandomStream* stream, bool slip);
// Ratio a wrong fix reports: threshold + Exponential(mean_extra).
double WrongFixRatio(double threshold, double mean_extra, RandomStream* stream);

// What a factory gets: the target (antenna 0..3 or pair 0..5; -1 = all), the scheduled entry
// (null for a random fault), its window, its own stream and the fault options.
struct FaultSpec {
  int target = -1;
  const ScheduledFault* scheduled = nullptr;
  FaultWindow window;
  RandomStream stream;
  const FaultOptions* faults = nullptr;
  bool target_is_pair = false;  // dropout only
  FaultIds* ids = nullptr;      // for kinds whose occurrences the model finds itself (re-fix bias)
};

// Factories, one per kind (each defined in its own file).
std::unique_ptr<FaultModel> MakeClasWrongFix(FaultSpec spec);
std::unique_ptr<FaultModel> MakePairWrongFix(FaultSpec spec);
std::unique_ptr<FaultModel> MakeAntennaWrongFix(FaultSpec spec);
std::unique_ptr<FaultModel> MakeAntennaSlip(FaultSpec spec);
std::unique_ptr<FaultModel> MakeStaleBase(FaultSpec spec);
std::unique_ptr<FaultModel> MakeClasJumpCommon(FaultSpec spec);
std::unique_ptr<FaultModel> MakeDropout(FaultSpec spec);
std::unique_ptr<FaultModel> MakeStuck(FaultSpec spec);
std::unique_ptr<FaultModel> MakeLatency(FaultSpec spec);
// clas_refix_bias: spec.target antenna, sigma per axis (E, N, U) of the fresh bias.
std::unique_ptr<FaultModel> MakeClasRefixBias(FaultSpec spec, const Eigen::Vector3d& sigma_W_m);

// Every model of the options: scheduled faults in list order, then the random ones; stable-sorted
// by phase.
std::vector<std::unique_ptr<FaultModel>> MakeFaultModels(const GnssOptions& options, std::uint64_t seed,
                                                         FaultIds* ids);

}  // namespace adt::gnss

// antenna_wrong_fix: one antenna's carrier error (wrong integers common to its receiver, multipath,
// shading) moves that antenna's phase centre as the moving-base engines see it by one offset d:
// all three of its baselines change by +d where it is the rover and -d where it is the base, so
// every triangle still closes. Reported as fix, ratio from the wrong-fix distribution.
#include "sim/gnss/fault_model.h"

#include "sim/gnss/fix_state_machine.h"

namespace adt::gnss {
namespace {

class AntennaWrongFix final : public FaultModel {
 public:
  explicit AntennaWrongFix(FaultSpec spec) : spec_(std::move(spec)) {}
  FaultKind kind() const override { return FaultKind::kAntennaWrongFix; }
  void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) override {
    const std::uint32_t id = spec_.window.Update(ctx.t_sec);
    if (id == 0) return;
    if (spec_.window.began()) {
      const FaultOptions& f = *spec_.faults;
      if (spec_.scheduled != nullptr) {
        offset_W_ = ScheduledOffset(*spec_.scheduled, ctx, &spec_.stream, false);
      } else if (f.geometry_offsets && ctx.geometry != nullptr && !f.wrong_fix_wavelengths_m.empty()) {
        const double lambda = f.wrong_fix_wavelengths_m[spec_.stream.UniformInt(f.wrong_fix_wavelengths_m.size())];
        const int skip = static_cast<int>(spec_.stream.UniformInt(static_cast<std::uint64_t>(f.geometry_candidates)));
        offset_W_ = (spec_.stream.Bernoulli(0.5) ? 1.0 : -1.0) * ctx.geometry->WrongFixOffset(ctx.t_sec, lambda, skip);
      } else {
        offset_W_ = RandomWrongFixOffset(f.wrong_fix_wavelengths_m, &spec_.stream);
      }
      ratio_ = WrongFixRatio(ctx.ratio_threshold, f.wrong_fix_ratio_mean_extra, &spec_.stream);
    }
    const int a = spec_.target;
    for (int m = 0; m < kNumPairs; ++m) {
      const double sign = kPairs[m].rover == a ? 1.0 : (kPairs[m].base == a ? -1.0 : 0.0);
      if (sign == 0.0) continue;
      if (ApplyBaselineOffset(ctx, m, sign * offset_W_, true, false, true, id, kind(), epoch, errors)) {
        epoch->moving_base[m].ratio = ratio_;
      }
    }
  }

 private:
  FaultSpec spec_;
  Eigen::Vector3d offset_W_ = Eigen::Vector3d::Zero();
  double ratio_ = 0.0;
};

}  // namespace

std::unique_ptr<FaultModel> MakeAntennaWrongFix(FaultSpec spec) {
  return std::make_unique<AntennaWrongFix>(std::move(spec));
}

}  // namespace adt::gnss

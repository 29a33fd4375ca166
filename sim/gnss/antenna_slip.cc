// antenna_slip: an undetected cycle slip (or half cycle) on one satellite at one antenna. The
// fixed baselines of that antenna keep their status and ratio but move by the WLS projection of
// the slip (+ as rover, - as base); float baselines absorb it in their float error.
#include "sim/gnss/fault_model.h"

#include "sim/gnss/fix_state_machine.h"

namespace adt::gnss {
namespace {

class AntennaSlip final : public FaultModel {
 public:
  explicit AntennaSlip(FaultSpec spec) : spec_(std::move(spec)) {}
  FaultKind kind() const override { return FaultKind::kAntennaSlip; }
  void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) override {
    const std::uint32_t id = spec_.window.Update(ctx.t_sec);
    if (id == 0) return;
    if (spec_.window.began()) {
      const FaultOptions& f = *spec_.faults;
      if (spec_.scheduled != nullptr) {
        offset_W_ = ScheduledOffset(*spec_.scheduled, ctx, &spec_.stream, true);
      } else if (f.geometry_offsets && ctx.geometry != nullptr && !f.wrong_fix_wavelengths_m.empty()) {
        const double lambda = f.wrong_fix_wavelengths_m[spec_.stream.UniformInt(f.wrong_fix_wavelengths_m.size())];
        offset_W_ = ctx.geometry->SlipOffset(ctx.t_sec, lambda, spec_.stream.Bernoulli(0.5) ? 1 : -1);
      } else {
        offset_W_ = RandomWrongFixOffset(f.wrong_fix_wavelengths_m, &spec_.stream);
      }
    }
    const int a = spec_.target;
    for (int m = 0; m < kNumPairs; ++m) {
      const double sign = kPairs[m].rover == a ? 1.0 : (kPairs[m].base == a ? -1.0 : 0.0);
      if (sign == 0.0) continue;
      ApplyBaselineOffset(ctx, m, sign * offset_W_, false, true, true, id, kind(), epoch, errors);
    }
  }

 private:
  FaultSpec spec_;
  Eigen::Vector3d offset_W_ = Eigen::Vector3d::Zero();
};

}  // namespace

std::unique_ptr<FaultModel> MakeAntennaSlip(FaultSpec spec) { return std::make_unique<AntennaSlip>(std::move(spec)); }

}  // namespace adt::gnss

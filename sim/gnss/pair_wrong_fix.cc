// pair_wrong_fix: one moving-base pair fixed to wrong integers (scheduled; random pair wrong fixes
// come from the pair's status machine). Reported as fix with a ratio from the wrong-fix
// distribution (barely above the threshold).
#include "sim/gnss/fault_model.h"

namespace adt::gnss {
namespace {

class PairWrongFix final : public FaultModel {
 public:
  explicit PairWrongFix(FaultSpec spec) : spec_(std::move(spec)) {}
  FaultKind kind() const override { return FaultKind::kPairWrongFix; }
  void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) override {
    const std::uint32_t id = spec_.window.Update(ctx.t_sec);
    if (id == 0) return;
    if (!have_offset_) {
      offset_W_ = ScheduledOffset(*spec_.scheduled, ctx, &spec_.stream, false);
      have_offset_ = true;
    }
    if (spec_.window.began()) {
      ratio_ = WrongFixRatio(ctx.ratio_threshold, spec_.faults->wrong_fix_ratio_mean_extra, &spec_.stream);
    }
    if (ApplyBaselineOffset(ctx, spec_.target, offset_W_, true, false, true, id, kind(), epoch, errors)) {
      epoch->moving_base[spec_.target].ratio = ratio_;
    }
  }

 private:
  FaultSpec spec_;
  bool have_offset_ = false;
  Eigen::Vector3d offset_W_ = Eigen::Vector3d::Zero();
  double ratio_ = 0.0;
};

}  // namespace

std::unique_ptr<FaultModel> MakePairWrongFix(FaultSpec spec) { return std::make_unique<PairWrongFix>(std::move(spec)); }

}  // namespace adt::gnss

// clas_wrong_fix: one CLAS antenna reports fix with a wrong solution (scheduled; random CLAS wrong
// fixes come from the status machine at fix events).
#include "sim/gnss/fault_model.h"

namespace adt::gnss {
namespace {

class ClasWrongFix final : public FaultModel {
 public:
  explicit ClasWrongFix(FaultSpec spec) : spec_(std::move(spec)) {}
  FaultKind kind() const override { return FaultKind::kClasWrongFix; }
  void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) override {
    const std::uint32_t id = spec_.window.Update(ctx.t_sec);
    if (id == 0) return;
    if (!have_offset_) {
      offset_W_ = ScheduledOffset(*spec_.scheduled, ctx, &spec_.stream, false);
      have_offset_ = true;
    }
    ApplyClasOffset(ctx, spec_.target, offset_W_, true, id, kind(), epoch, errors);
  }

 private:
  FaultSpec spec_;
  bool have_offset_ = false;
  Eigen::Vector3d offset_W_ = Eigen::Vector3d::Zero();
};

}  // namespace

std::unique_ptr<FaultModel> MakeClasWrongFix(FaultSpec spec) { return std::make_unique<ClasWrongFix>(std::move(spec)); }

}  // namespace adt::gnss

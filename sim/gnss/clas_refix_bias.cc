// clas_refix_bias: after re-initialisation a CLAS receiver converges to a different solution, so
// every re-fix (a fix after a spell of float, single or none, not the first fix) brings a fresh
// bias N(0, sigma) per axis, held while the receiver stays fixed. Each re-fix is one occurrence
// with its own fault id.
#include "sim/gnss/fault_model.h"

namespace adt::gnss {
namespace {

class ClasRefixBias final : public FaultModel {
 public:
  ClasRefixBias(FaultSpec spec, const Eigen::Vector3d& sigma_W_m) : spec_(std::move(spec)), sigma_W_m_(sigma_W_m) {}
  FaultKind kind() const override { return FaultKind::kClasRefixBias; }
  void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) override {
    const int i = spec_.target;
    const bool fixed = epoch->clas[i].status == FixStatus::kFix;
    if (fixed && !was_fixed_) {
      if (fixed_before_) {
        id_ = spec_.ids->Next();
        for (int k = 0; k < 3; ++k) bias_W_[k] = sigma_W_m_[k] * spec_.stream.Normal();
      }
      fixed_before_ = true;
    }
    if (!fixed) id_ = 0;
    was_fixed_ = fixed;
    if (id_ != 0) ApplyClasOffset(ctx, i, bias_W_, false, id_, kind(), epoch, errors);
  }

 private:
  FaultSpec spec_;
  Eigen::Vector3d sigma_W_m_;
  bool was_fixed_ = false, fixed_before_ = false;
  std::uint32_t id_ = 0;
  Eigen::Vector3d bias_W_ = Eigen::Vector3d::Zero();
};

}  // namespace

std::unique_ptr<FaultModel> MakeClasRefixBias(FaultSpec spec, const Eigen::Vector3d& sigma_W_m) {
  return std::make_unique<ClasRefixBias>(std::move(spec), sigma_W_m);
}

}  // namespace adt::gnss

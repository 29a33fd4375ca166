// clas_jump_common: every CLAS antenna jumps by one offset (a correction-stream jump). Status and
// covariance stay; the antennas that output something carry the stamp.
#include "sim/gnss/fault_model.h"

namespace adt::gnss {
namespace {

class ClasJumpCommon final : public FaultModel {
 public:
  explicit ClasJumpCommon(FaultSpec spec)
      : spec_(std::move(spec)),
        offset_W_(spec_.scheduled->offset_W_m[0], spec_.scheduled->offset_W_m[1], spec_.scheduled->offset_W_m[2]) {}
  FaultKind kind() const override { return FaultKind::kClasJumpCommon; }
  void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) override {
    const std::uint32_t id = spec_.window.Update(ctx.t_sec);
    if (id == 0) return;
    for (int i = 0; i < kNumAntennas; ++i) ApplyClasOffset(ctx, i, offset_W_, false, id, kind(), epoch, errors);
  }

 private:
  FaultSpec spec_;
  Eigen::Vector3d offset_W_;
};

}  // namespace

std::unique_ptr<FaultModel> MakeClasJumpCommon(FaultSpec spec) {
  return std::make_unique<ClasJumpCommon>(std::move(spec));
}

}  // namespace adt::gnss

// stuck: a CLAS receiver repeats its last solution from before the fault; the age grows.
#include "sim/gnss/fault_model.h"
#include "sim/gnss/output_history.h"

namespace adt::gnss {
namespace {

class Stuck final : public FaultModel {
 public:
  explicit Stuck(FaultSpec spec) : spec_(std::move(spec)) {}
  Phase phase() const override { return Phase::kOutput; }
  FaultKind kind() const override { return FaultKind::kStuck; }
  void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) override {
    const int i = spec_.target;
    const EmittedClas fresh{ctx.t_sec, epoch->clas[i]};
    const std::uint32_t id = spec_.window.Update(ctx.t_sec);
    if (id != 0) {
      if (spec_.window.began()) frozen_ = have_last_ ? last_ : fresh;
      ReplaceClasOutput(ctx.t_sec, i, frozen_, id, kind(), epoch, errors);
    }
    last_ = fresh;
    have_last_ = true;
  }

 private:
  FaultSpec spec_;
  bool have_last_ = false;
  EmittedClas last_, frozen_;
};

}  // namespace

std::unique_ptr<FaultModel> MakeStuck(FaultSpec spec) { return std::make_unique<Stuck>(std::move(spec)); }

}  // namespace adt::gnss

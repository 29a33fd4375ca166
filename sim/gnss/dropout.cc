// dropout: no output. Target antenna: its CLAS, its reference RTK and its three baselines; target
// pair: that baseline; "all": everything. Applied after every other fault, so it hides them.
#include <limits>

#include "sim/gnss/fault_model.h"

namespace adt::gnss {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void DropPosition(PositionSolution* s, InjectedError* e, std::uint32_t id) {
  s->p_W.setConstant(kNaN);
  s->cov_W.setConstant(kNaN);
  s->status = FixStatus::kNone;
  e->total.setConstant(kNaN);
  e->is_wrong_fix = false;
  Stamp(e, id, FaultKind::kDropout);
}

void DropBaseline(BaselineSolution* b, InjectedError* e, std::uint32_t id) {
  b->b_W.setConstant(kNaN);
  b->cov_W.setConstant(kNaN);
  b->status = FixStatus::kNone;
  b->ratio = 0.0;
  e->total.setConstant(kNaN);
  e->is_wrong_fix = false;
  Stamp(e, id, FaultKind::kDropout);
}

class Dropout final : public FaultModel {
 public:
  explicit Dropout(FaultSpec spec) : spec_(std::move(spec)) {}
  Phase phase() const override { return Phase::kDropout; }
  FaultKind kind() const override { return FaultKind::kDropout; }
  void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) override {
    const std::uint32_t id = spec_.window.Update(ctx.t_sec);
    if (id == 0) return;
    const int target = spec_.target;
    if (spec_.target_is_pair) {
      DropBaseline(&epoch->moving_base[target], &errors->moving_base[target], id);
      return;
    }
    for (int i = 0; i < kNumAntennas; ++i) {
      if (target >= 0 && i != target) continue;
      DropPosition(&epoch->clas[i], &errors->clas[i], id);
      DropPosition(&epoch->rtk[i], &errors->rtk[i], id);
    }
    for (int m = 0; m < kNumPairs; ++m) {
      if (target >= 0 && kPairs[m].base != target && kPairs[m].rover != target) continue;
      DropBaseline(&epoch->moving_base[m], &errors->moving_base[m], id);
    }
  }

 private:
  FaultSpec spec_;
};

}  // namespace

std::unique_ptr<FaultModel> MakeDropout(FaultSpec spec) { return std::make_unique<Dropout>(std::move(spec)); }

}  // namespace adt::gnss

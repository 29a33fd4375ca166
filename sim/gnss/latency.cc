// latency: a CLAS receiver's output is latency_sec old. The history keeps as much as the latency
// needs (any latency is honoured); before anything that old was emitted the output is none. An
// epoch matches if it is no later than t - latency within 1 microsecond, so float rounding of
// t - latency never adds an epoch of delay.
#include <deque>
#include <limits>

#include "sim/gnss/fault_model.h"
#include "sim/gnss/output_history.h"

namespace adt::gnss {
namespace {

constexpr double kTimeTolSec = 1e-6;

class Latency final : public FaultModel {
 public:
  explicit Latency(FaultSpec spec) : spec_(std::move(spec)), latency_sec_(spec_.scheduled->latency_sec) {}
  Phase phase() const override { return Phase::kOutput; }
  FaultKind kind() const override { return FaultKind::kLatency; }
  void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) override {
    const double t = ctx.t_sec;
    const int i = spec_.target;
    history_.push_back({t, epoch->clas[i]});
    const double wanted = t - latency_sec_ + kTimeTolSec;
    // Keep the newest entry at or before `wanted` and everything after it.
    while (history_.size() > 1 && history_[1].t_sec <= wanted) history_.pop_front();
    const std::uint32_t id = spec_.window.Update(t);
    if (id == 0) return;
    if (history_.front().t_sec <= wanted) {
      ReplaceClasOutput(t, i, history_.front(), id, kind(), epoch, errors);
    } else {
      EmittedClas none{t, epoch->clas[i]};
      none.solution.status = FixStatus::kNone;
      none.solution.p_W.setConstant(std::numeric_limits<double>::quiet_NaN());
      none.solution.cov_W.setConstant(std::numeric_limits<double>::quiet_NaN());
      ReplaceClasOutput(t, i, none, id, kind(), epoch, errors);
    }
  }

 private:
  FaultSpec spec_;
  double latency_sec_;
  std::deque<EmittedClas> history_;
};

}  // namespace

std::unique_ptr<FaultModel> MakeLatency(FaultSpec spec) { return std::make_unique<Latency>(std::move(spec)); }

}  // namespace adt::gnss

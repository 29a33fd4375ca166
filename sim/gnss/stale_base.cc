// stale_base: a moving-base engine keeps Q=1 while the base observations it uses are age_sec old
// (late or missing base data). Every pair with that base is computed against where the base was:
// offset = p_base(t - age) subtracted instead of p_base(t), i.e. + the base's displacement over the
// age (~ base velocity x age), on all those pairs at once. Reported as fix with age_sec = age
// (NaN if the receiver does not report the age, FaultOptions::mb_reports_age).
#include <deque>

#include "sim/gnss/fault_model.h"

namespace adt::gnss {
namespace {

class StaleBase final : public FaultModel {
 public:
  explicit StaleBase(FaultSpec spec) : spec_(std::move(spec)) {
    const FaultOptions& f = *spec_.faults;
    const double fixed = spec_.scheduled != nullptr ? spec_.scheduled->age_sec : 0.0;
    keep_sec_ = std::max(fixed, f.stale_base_age_max_sec) + 1.0;
  }
  FaultKind kind() const override { return FaultKind::kStaleBase; }
  void Apply(const FaultContext& ctx, GnssEpoch* epoch, GnssErrorTruth* errors) override {
    const double t = ctx.t_sec;
    const int base = spec_.target;
    history_.push_back({t, ctx.truth->p_WA_W[base]});
    while (history_.size() > 2 && history_[1].t_sec < t - keep_sec_) history_.pop_front();
    const std::uint32_t id = spec_.window.Update(t);
    if (id == 0) return;
    const FaultOptions& f = *spec_.faults;
    if (spec_.window.began()) {
      const double fixed = spec_.scheduled != nullptr ? spec_.scheduled->age_sec : 0.0;
      age_sec_ = fixed > 0.0 ? fixed : spec_.stream.Uniform(f.stale_base_age_min_sec, f.stale_base_age_max_sec);
      ratio_ = WrongFixRatio(ctx.ratio_threshold, f.wrong_fix_ratio_mean_extra, &spec_.stream);
    }
    const Eigen::Vector3d offset_W = ctx.truth->p_WA_W[base] - BaseAt(t - age_sec_);
    for (int m = 0; m < kNumPairs; ++m) {
      if (kPairs[m].base != base) continue;
      BaselineSolution& out = epoch->moving_base[m];
      const bool was_fix = out.status == FixStatus::kFix;
      if (!ApplyBaselineOffset(ctx, m, offset_W, true, false, true, id, kind(), epoch, errors)) continue;
      out.age_sec = f.mb_reports_age ? age_sec_ : std::numeric_limits<double>::quiet_NaN();
      if (!was_fix) out.ratio = ratio_;
    }
  }

 private:
  struct Past {
    double t_sec;
    Eigen::Vector3d p_W;
  };
  // The base position at t_sec, linear between epochs (the oldest kept if earlier).
  Eigen::Vector3d BaseAt(double t_sec) const {
    if (t_sec <= history_.front().t_sec) return history_.front().p_W;
    for (std::size_t k = history_.size() - 1; k > 0; --k) {
      const Past& a = history_[k - 1];
      const Past& b = history_[k];
      if (a.t_sec <= t_sec) {
        const double u = (t_sec - a.t_sec) / (b.t_sec - a.t_sec);
        return a.p_W + u * (b.p_W - a.p_W);
      }
    }
    return history_.front().p_W;
  }

  FaultSpec spec_;
  double keep_sec_ = 2.0;
  std::deque<Past> history_;
  double age_sec_ = 0.0;
  double ratio_ = 0.0;
};

}  // namespace

std::unique_ptr<FaultModel> MakeStaleBase(FaultSpec spec) { return std::make_unique<StaleBase>(std::move(spec)); }

}  // namespace adt::gnss

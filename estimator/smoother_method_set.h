// Every method of a scenario behind one call per epoch: per-epoch methods (EpochEstimator) and
// smoothers (smoother.h), chosen by the method's name. A batch smoother needs every epoch
// before it can estimate any: its Solve slot holds a placeholder (nothing valid) and Finish()
// returns its estimates in epoch order, so a caller that streams epochs keeps what it needs
// (defers()) and consumes the epochs after Finish.
//
// Usage:
//   MethodSet methods(options, layout);
//   std::vector<adt::StateEstimate> row;
//   for (const auto& e : epochs) { methods.Solve(e, &row); if (!methods.defers()) use(row); else keep(row); }
//   for (auto& [m, estimates] : methods.Finish()) patch(m, estimates);   // estimates[k] = epoch k
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/antenna_layout.h"
#include "core/types.h"
#include "estimator/epoch_estimator.h"
#include "estimator/smoother.h"

namespace adt::est {

class MethodSet {
 public:
  MethodSet(const EstimatorOptions& options, const adt::AntennaLayout& layout);
  // One estimate per method, in the order of options.methods.
  void Solve(const adt::GnssEpoch& epoch, std::vector<adt::StateEstimate>* estimates);
  bool defers() const { return defers_; }
  // (method index, estimates of every epoch) of each batch method.
  std::vector<std::pair<std::size_t, std::vector<adt::StateEstimate>>> Finish();
  std::size_t size() const { return slots_.size(); }
  // One line per smoother: its name and SmootherReport::BriefReport (empty without smoothers).
  std::string SmootherReports() const;

 private:
  struct Slot {
    std::unique_ptr<EpochEstimator> epoch;
    std::unique_ptr<Smoother> smoother;
  };
  std::vector<Slot> slots_;
  bool defers_ = false;
};

}  // namespace adt::est

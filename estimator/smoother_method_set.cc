#include "estimator/smoother_method_set.h"

namespace adt::est {

MethodSet::MethodSet(const EstimatorOptions& options, const adt::AntennaLayout& layout) {
  for (const MethodOptions& m : options.methods) {
    Slot slot;
    const SmootherKind kind = SmootherKindOf(m.name);
    if (kind == SmootherKind::kNone) {
      slot.epoch = std::make_unique<EpochEstimator>(m, options, layout);
    } else {
      slot.smoother = std::make_unique<Smoother>(kind, m, options, options.smoother, layout);
      defers_ = defers_ || slot.smoother->buffers();
    }
    slots_.push_back(std::move(slot));
  }
}

void MethodSet::Solve(const adt::GnssEpoch& epoch, std::vector<adt::StateEstimate>* estimates) {
  estimates->resize(slots_.size());
  for (std::size_t m = 0; m < slots_.size(); ++m) {
    (*estimates)[m] = slots_[m].epoch ? slots_[m].epoch->Solve(epoch) : slots_[m].smoother->Push(epoch);
  }
}

std::vector<std::pair<std::size_t, std::vector<adt::StateEstimate>>> MethodSet::Finish() {
  std::vector<std::pair<std::size_t, std::vector<adt::StateEstimate>>> out;
  for (std::size_t m = 0; m < slots_.size(); ++m) {
    if (slots_[m].smoother && slots_[m].smoother->buffers()) out.emplace_back(m, slots_[m].smoother->Finish());
  }
  return out;
}

std::string MethodSet::SmootherReports() const {
  std::string out;
  for (const Slot& s : slots_) {
    if (s.smoother) out += s.smoother->name() + ": " + s.smoother->report().BriefReport() + "\n";
  }
  return out;
}

}  // namespace adt::est

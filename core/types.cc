#include "core/types.h"

#include <utility>

namespace adt {

int PairIndex(int a, int b) {
  for (int m = 0; m < kNumPairs; ++m) {
    if ((kPairs[m].base == a && kPairs[m].rover == b) || (kPairs[m].base == b && kPairs[m].rover == a)) {
      return m;
    }
  }
  return -1;
}

std::string_view PairLabel(int m) {
  static constexpr std::array<std::string_view, kNumPairs> kLabels = {"1-2", "1-3", "1-4",
                                                                      "2-3", "2-4", "3-4"};
  return (m >= 0 && m < kNumPairs) ? kLabels[m] : std::string_view("?");
}

std::string_view ToString(FixStatus status) {
  switch (status) {
    case FixStatus::kNone: return "none";
    case FixStatus::kSingle: return "single";
    case FixStatus::kFloat: return "float";
    case FixStatus::kFix: return "fix";
  }
  return "none";
}

bool ParseFixStatus(std::string_view text, FixStatus* status) {
  for (FixStatus s : {FixStatus::kNone, FixStatus::kSingle, FixStatus::kFloat, FixStatus::kFix}) {
    if (text == ToString(s)) {
      *status = s;
      return true;
    }
  }
  return false;
}

namespace {
constexpr std::array<std::pair<FaultKind, std::string_view>, 11> kFaultKindNames = {{
    {FaultKind::kNone, "none"},
    {FaultKind::kClasWrongFix, "clas_wrong_fix"},
    {FaultKind::kPairWrongFix, "pair_wrong_fix"},
    {FaultKind::kAntennaWrongFix, "antenna_wrong_fix"},
    {FaultKind::kAntennaSlip, "antenna_slip"},
    {FaultKind::kStaleBase, "stale_base"},
    {FaultKind::kClasJumpCommon, "clas_jump_common"},
    {FaultKind::kClasRefixBias, "clas_refix_bias"},
    {FaultKind::kDropout, "dropout"},
    {FaultKind::kStuck, "stuck"},
    {FaultKind::kLatency, "latency"},
}};
}  // namespace

std::string_view ToString(FaultKind kind) {
  for (const auto& [k, name] : kFaultKindNames) {
    if (k == kind) return name;
  }
  return "none";
}

bool ParseFaultKind(std::string_view text, FaultKind* kind) {
  for (const auto& [k, name] : kFaultKindNames) {
    if (text == name) {
      *kind = k;
      return true;
    }
  }
  return false;
}

std::string_view ToString(FactorVerdict verdict) {
  switch (verdict) {
    case FactorVerdict::kAbsent: return "absent";
    case FactorVerdict::kUsed: return "used";
    case FactorVerdict::kDownWeighted: return "down-weighted";
    case FactorVerdict::kRejected: return "rejected";
  }
  return "absent";
}

std::string_view ToString(FactorReason reason) {
  switch (reason) {
    case FactorReason::kNone: return "none";
    case FactorReason::kCaller: return "caller";
    case FactorReason::kBadData: return "bad_data";
    case FactorReason::kLength: return "length";
    case FactorReason::kLoopClosure: return "loop_closure";
    case FactorReason::kHinge: return "hinge";
    case FactorReason::kTemporal: return "temporal";
    case FactorReason::kGate: return "gate";
    case FactorReason::kSigmaFloor: return "sigma_floor";
    case FactorReason::kKernel: return "kernel";
    case FactorReason::kHypothesis: return "hypothesis";
    case FactorReason::kBaseAge: return "base_age";
    case FactorReason::kCorrelationShrunk: return "correlation_shrunk";
  }
  return "none";
}

bool ParseFactorReason(std::string_view text, FactorReason* reason) {
  for (int k = 0; k < kNumFactorReasons; ++k) {
    const auto candidate = static_cast<FactorReason>(k);
    if (text == ToString(candidate)) {
      *reason = candidate;
      return true;
    }
  }
  return false;
}

std::string_view ToString(SolveTermination termination) {
  switch (termination) {
    case SolveTermination::kConverged: return "converged";
    case SolveTermination::kMaxIterations: return "max_iterations";
    case SolveTermination::kFailed: return "failed";
    case SolveTermination::kNotRun: return "not_run";
  }
  return "not_run";
}

}  // namespace adt

#include "sim/gnss/output_history.h"

#include <limits>

#include "sim/gnss/fault_model.h"

namespace adt::gnss {

void ReplaceClasOutput(double t_sec, int i, const EmittedClas& older, std::uint32_t id, FaultKind kind,
                       GnssEpoch* epoch, GnssErrorTruth* errors) {
  PositionSolution& out = epoch->clas[i];
  InjectedError& e = errors->clas[i];
  // The float / single error of the current epoch, so fault = total - the other parts stays true.
  const Eigen::Vector3d status_error = out.status == FixStatus::kNone
                                           ? Eigen::Vector3d::Zero()
                                           : Eigen::Vector3d(e.total - e.common - e.independent - e.white - e.fault);
  out = older.solution;
  out.age_sec = t_sec - older.t_sec;
  if (out.status == FixStatus::kNone) {
    e.total.setConstant(std::numeric_limits<double>::quiet_NaN());
    e.is_wrong_fix = false;
  } else {
    e.total = out.p_W - e.true_value;
    e.fault = e.total - e.common - e.independent - e.white - status_error;
  }
  Stamp(&e, id, kind);
}

}  // namespace adt::gnss

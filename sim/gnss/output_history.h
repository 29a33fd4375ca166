// What one CLAS receiver emitted recently, for the output-side faults (stuck, latency), and the
// replacement of an epoch's output by an older one with the side stream kept consistent.
#pragma once

#include "core/types.h"

namespace adt::gnss {

struct EmittedClas {
  double t_sec = 0.0;
  PositionSolution solution;
};

// Replaces the CLAS output of antenna i by `older` (emitted at older.t_sec): age = t - then, the
// difference attributed to the fault part; stamped. A none output reads total NaN.
void ReplaceClasOutput(double t_sec, int i, const EmittedClas& older, std::uint32_t id, FaultKind kind,
                       GnssEpoch* epoch, GnssErrorTruth* errors);

}  // namespace adt::gnss

// Does a GNSS log fit the truck layout? Before estimating, the lengths of the fixed moving-base
// baselines are compared with the layout: pairs on one section (1-2, 3-4) must match its length;
// pairs across the joint must lie within the range the layout allows for articulations up to
// max_articulation_deg. The measured length of a pair is the median over its fix epochs.
//
// When some pair does not fit, every relabelling of the four antennas is tried; one that makes all
// pairs fit is reported as the likely cause ("antennas 3 and 4 swapped"), else the layout file.
//
//   LayoutCheck c = CheckLayout(log, scenario.truck.antennas, {});
//   if (!c.ok) throw InputError(c.Message("gnss.csv"));
#pragma once

#include <string>
#include <vector>

#include "core/antenna_layout.h"
#include "core/types.h"

namespace adt::bench {

struct LayoutCheckOptions {
  double tolerance_m = 0.05;
  double max_articulation_deg = 60.0;
  int min_fix_epochs = 5;  // pairs with fewer fix epochs are not checked
};

struct PairLengthCheck {
  int pair = 0;  // index into kPairs
  int fix_epochs = 0;
  double measured_m = 0.0;
  double expected_min_m = 0.0, expected_max_m = 0.0;
  bool ok = true;
};

struct LayoutCheck {
  std::vector<PairLengthCheck> pairs;  // the pairs that were checked
  bool ok = true;
  std::string likely_cause;
  // One sentence per mismatching pair plus the likely cause; `source` names the log.
  std::string Message(const std::string& source) const;
};

LayoutCheck CheckLayout(const std::vector<GnssEpoch>& log, const AntennaLayout& layout, const LayoutCheckOptions& options);

}  // namespace adt::bench

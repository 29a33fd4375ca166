// `adtbench import` (receiver logs -> gnss.csv, io/importer.h) and the checks `estimate` makes on
// a log before estimating: the layout check (bench/layout_check.h) and the methods whose inputs
// the log does not have.
#pragma once

#include <string>
#include <vector>

#include "bench/scenario.h"
#include "core/types.h"

namespace adt::bench {

struct ImportArgs {
  std::vector<std::string> clas;  // "1=FILE"
  std::vector<std::string> rtk;   // "1=FILE"
  std::vector<std::string> mb;    // "12=FILE"
  std::string origin = "first";   // "LAT,LON,H" or "first"
  double rate_hz = 0.0;           // 0: from the first file
  double tolerance_sec = 0.0;     // 0: a quarter of the grid period
  std::string out = "gnss.csv";
  std::string truck_yaml;         // layout for the check (default: built-in)
  bool force = false;             // layout mismatch is a warning, not an error
  bool quiet = false;
};
int CommandImport(const ImportArgs& args);

// Throws InputError with the layout check's message unless `force` (then prints it as a warning
// on stderr). `source` names the log in the message.
void CheckLogLayout(const std::vector<GnssEpoch>& log, const Scenario& scenario, bool force, const std::string& source);

// Share of epochs per status for every input the log has (Markdown table): what `estimate`
// writes as status.md, with or without a reference.
std::string StatusTableMarkdown(const std::vector<GnssEpoch>& log);

// Removes from scenario->estimator.methods those whose inputs (CLAS, RTK, moving base) never have
// a status other than none in the log; returns one line per skipped method.
std::vector<std::string> DropMethodsWithoutInputs(const std::vector<GnssEpoch>& log, Scenario* scenario);

}  // namespace adt::bench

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

// What `estimate --reference SPEC` compares the estimates with:
//   "rtk"        the log's own reference-station RTK groups (rtk1..rtk4: `import --rtk N=FILE`,
//                so they share the log's grid and origin by construction);
//   a gnss.csv   (header with t_sec and rtk<i>_ columns) its rtk1..rtk4 groups, on the log's t_sec
//                axis (write it with the same `import` call, or the same --origin and first epoch);
//   a truth.csv  anything else: the bench's truth format, t_sec on the log's axis.
// From RTK, an epoch is a reference only when all four antennas are RTK fix; heading,
// articulation and control point come from the four positions through core/truck_state
// (ReferenceFromRtk). Methods that use RTK are then dropped: they would be scored against their
// own input.
struct Reference {
  std::vector<TruthSample> samples;  // ascending t_sec
  bool from_rtk = false;
  std::string note;  // one line for stdout: source and how many epochs qualified
};
Reference LoadReference(const std::string& spec, const std::vector<GnssEpoch>& log, const Scenario& scenario);

// One reference sample per epoch whose four RTK solutions are all fix (`skipped` counts the
// others): p_WA_W the RTK positions; heading, rear heading, articulation, the paper's raw angles
// and the control point from TruckStateFromAntennas with the yaw-and-tilt rotation (the joint
// itself also on slopes); X_WF / X_WR rotated by the section headings about the control point;
// v_WF_W by central differences of the control point over neighbouring reference samples at most
// two epochs apart (zero otherwise).
std::vector<TruthSample> ReferenceFromRtk(const std::vector<GnssEpoch>& epochs, const AntennaLayout& layout,
                                          std::size_t* skipped = nullptr);

// With an RTK reference, removes the methods that use RTK; one line per skipped method.
std::vector<std::string> DropMethodsUsingTheReference(const Reference& reference, Scenario* scenario);

}  // namespace adt::bench

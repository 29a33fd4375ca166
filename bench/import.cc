#include "bench/import.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <sstream>
#include <iostream>

#include "bench/layout_check.h"
#include "core/error.h"
#include "io/gnss_csv.h"
#include "io/importer.h"

namespace adt::bench {

int CommandImport(const ImportArgs& args) {
  io::ImportOptions options;
  for (const std::string& a : args.clas) options.inputs.push_back(io::ParseImportArgument(io::LogRole::kClas, a));
  for (const std::string& a : args.rtk) options.inputs.push_back(io::ParseImportArgument(io::LogRole::kRtk, a));
  for (const std::string& a : args.mb) options.inputs.push_back(io::ParseImportArgument(io::LogRole::kMovingBase, a));
  options.origin_first = args.origin == "first";
  if (!options.origin_first) options.origin = io::ParseOrigin(args.origin);
  options.rate_hz = args.rate_hz;
  options.tolerance_sec = args.tolerance_sec;
  const io::ImportResult r = io::ImportLogs(options);
  const Scenario scenario = args.truck_yaml.empty() ? Scenario{} : LoadScenarioFile(args.truck_yaml);
  CheckLogLayout(r.epochs, scenario, args.force, args.out);
  io::GnssCsvWriter writer(args.out);
  for (const GnssEpoch& e : r.epochs) writer.Write(e);
  writer.Commit();
  if (!args.quiet) std::cout << r.report << "wrote " << args.out << "\n";
  return 0;
}

void CheckLogLayout(const std::vector<GnssEpoch>& log, const Scenario& scenario, bool force, const std::string& source) {
  const LayoutCheck check = CheckLayout(log, scenario.truck.antennas, LayoutCheckOptions{});
  if (check.ok) return;
  if (!force) throw InputError(check.Message(source) + " (--force goes on anyway)");
  std::fprintf(stderr, "adtbench: warning: %s\n", check.Message(source).c_str());
}

std::string StatusTableMarkdown(const std::vector<GnssEpoch>& log) {
  std::ostringstream s;
  s << "| input | fix % | float % | single % | none % |\n|---|---|---|---|---|\n";
  const double n = static_cast<double>(std::max<std::size_t>(log.size(), 1));
  auto row = [&](const std::string& name, auto status_of) {
    std::array<int, 4> count{};
    for (const GnssEpoch& e : log) ++count[static_cast<std::size_t>(status_of(e))];
    if (count[0] == static_cast<int>(log.size())) return;  // never reported: not in the table
    char buf[128];
    std::snprintf(buf, sizeof buf, "| %s | %.1f | %.1f | %.1f | %.1f |\n", name.c_str(), 100.0 * count[3] / n, 100.0 * count[2] / n,
                  100.0 * count[1] / n, 100.0 * count[0] / n);
    s << buf;
  };
  for (int a = 0; a < kNumAntennas; ++a) row("CLAS " + std::to_string(a + 1), [a](const GnssEpoch& e) { return e.clas[a].status; });
  for (int m = 0; m < kNumPairs; ++m) {
    row("moving base " + std::string(PairLabel(m)), [m](const GnssEpoch& e) { return e.moving_base[m].status; });
  }
  for (int a = 0; a < kNumAntennas; ++a) row("RTK " + std::to_string(a + 1), [a](const GnssEpoch& e) { return e.rtk[a].status; });
  return s.str();
}

std::vector<std::string> DropMethodsWithoutInputs(const std::vector<GnssEpoch>& log, Scenario* scenario) {
  bool clas = false, rtk = false, mb = false;
  for (const GnssEpoch& e : log) {
    for (const PositionSolution& p : e.clas) clas |= p.status != FixStatus::kNone;
    for (const PositionSolution& p : e.rtk) rtk |= p.status != FixStatus::kNone;
    for (const BaselineSolution& b : e.moving_base) mb |= b.status != FixStatus::kNone;
  }
  std::vector<std::string> lines;
  auto& methods = scenario->estimator.methods;
  for (auto it = methods.begin(); it != methods.end();) {
    std::string missing;
    if (it->use_clas && !clas) missing = "CLAS";
    if (it->use_rtk && !rtk) missing = "reference-station RTK";
    if (it->use_moving_base && !mb && !it->use_clas && !it->use_rtk) missing = "moving-base";
    if (missing.empty()) {
      ++it;
      continue;
    }
    lines.push_back("skipping method " + it->name + ": the log has no " + missing + " solutions");
    it = methods.erase(it);
  }
  return lines;
}

}  // namespace adt::bench

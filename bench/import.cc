#include "bench/import.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <iostream>

#include "bench/eval/run_files.h"
#include "bench/layout_check.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/truck_state.h"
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

std::vector<TruthSample> ReferenceFromRtk(const std::vector<GnssEpoch>& epochs, const AntennaLayout& layout,
                                          std::size_t* skipped) {
  std::vector<TruthSample> out;
  std::size_t not_fixed = 0;
  for (const GnssEpoch& e : epochs) {
    bool all_fix = true;
    std::array<Eigen::Vector3d, kNumAntennas> p;
    for (int a = 0; a < kNumAntennas; ++a) {
      all_fix &= e.rtk[a].status == FixStatus::kFix && e.rtk[a].p_W.allFinite();
      p[a] = e.rtk[a].p_W;
    }
    const TruckState s = all_fix ? TruckStateFromAntennas(p, layout, ControlPointRotation::kYawTilt) : TruckState{};
    if (!all_fix || !s.front_valid || !s.rear_valid || !s.p_WC_W.allFinite()) {
      ++not_fixed;
      continue;
    }
    TruthSample t;
    t.t_sec = e.t_sec;
    t.p_WA_W = p;
    t.heading_rad = s.heading_rad;
    t.heading_rear_rad = s.heading_rear_rad;
    t.articulation_rad = s.articulation_rad;
    t.antenna_azimuth_12_rad = s.antenna_azimuth_12_rad;
    t.antenna_azimuth_diff_rad = s.antenna_azimuth_diff_rad;
    t.p_WC_W = s.p_WC_W;
    t.X_WF.linear() = Eigen::AngleAxisd(s.heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.X_WF.translation() = s.p_WC_W;
    t.X_WR.linear() = Eigen::AngleAxisd(s.heading_rear_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.X_WR.translation() = s.p_WC_W;
    out.push_back(t);
  }
  // Velocity of the control point from the neighbours, when they are close in time (a gap of
  // unfixed epochs would turn a difference into a chord).
  const double period = epochs.size() > 1 ? (epochs.back().t_sec - epochs.front().t_sec) / (epochs.size() - 1) : 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < out.size() ? k + 1 : k;
    const double dt = out[b].t_sec - out[a].t_sec;
    if (b == a || !(dt > 0.0) || dt > 2.0 * period * (b - a) + 1e-9) continue;
    out[k].v_WF_W = (out[b].p_WC_W - out[a].p_WC_W) / dt;
    out[k].speed_mps = out[k].v_WF_W.dot(out[k].X_WF.linear().col(0));
  }
  if (skipped) *skipped = not_fixed;
  return out;
}

namespace {

// The header of a CSV file (first line that is neither empty nor a comment), split at commas.
std::vector<std::string> HeaderOf(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("--reference '" + path + "': cannot read the file");
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    std::vector<std::string> names;
    std::size_t pos = 0;
    while (true) {
      const std::size_t c = line.find(',', pos);
      names.push_back(line.substr(pos, c == std::string::npos ? std::string::npos : c - pos));
      if (c == std::string::npos) break;
      pos = c + 1;
    }
    return names;
  }
  throw InputError("--reference '" + path + "': the file has no header line");
}

}  // namespace

Reference LoadReference(const std::string& spec, const std::vector<GnssEpoch>& log, const Scenario& scenario) {
  Reference r;
  std::vector<GnssEpoch> other;
  const std::vector<GnssEpoch>* rtk_source = nullptr;
  std::string source;
  if (spec == "rtk") {
    rtk_source = &log;
    source = "the log's reference-station RTK (rtk1..rtk4)";
  } else {
    const std::vector<std::string> header = HeaderOf(spec);
    bool gnss_format = false;
    for (const std::string& h : header) gnss_format |= h.rfind("rtk", 0) == 0 || h.rfind("clas", 0) == 0 || h.rfind("mb", 0) == 0;
    if (gnss_format) {
      other = io::ReadGnssCsv(spec);
      rtk_source = &other;
      source = "the reference-station RTK of " + spec;
    }
  }
  if (rtk_source != nullptr) {
    std::size_t skipped = 0;
    r.samples = ReferenceFromRtk(*rtk_source, scenario.truck.antennas, &skipped);
    r.from_rtk = true;
    if (r.samples.empty()) {
      throw InputError("--reference " + spec + ": no epoch has all four antennas' reference-station RTK fixed (" +
                       (spec == "rtk" ? std::string("import them with --rtk 1=FILE .. --rtk 4=FILE") :
                                        "its rtk1_ .. rtk4_ groups are absent or never fix") + ")");
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, ": %zu epochs with all four antennas RTK fix are the reference, %zu without are not evaluated",
                  r.samples.size(), skipped);
    r.note = "reference: " + source + buf;
    return r;
  }
  r.samples = eval::ReadTruthCsv(spec);
  r.note = "reference: truth " + spec + " (" + std::to_string(r.samples.size()) + " rows)";
  return r;
}

std::vector<std::string> DropMethodsUsingTheReference(const Reference& reference, Scenario* scenario) {
  std::vector<std::string> lines;
  if (!reference.from_rtk) return lines;
  auto& methods = scenario->estimator.methods;
  for (auto it = methods.begin(); it != methods.end();) {
    if (!it->use_rtk) {
      ++it;
      continue;
    }
    lines.push_back("skipping method " + it->name + ": it uses reference-station RTK, which is the reference");
    it = methods.erase(it);
  }
  return lines;
}

}  // namespace adt::bench

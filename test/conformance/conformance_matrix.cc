// Runs the conformance matrix and prints its Markdown report (docs/CONFORMANCE.md).
//   conformance_matrix [--sampled] [--work DIR] [--filter SUBSTRING] > docs/CONFORMANCE.md
// Exit status 1 if any cell fails.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "test/conformance/conformance_cells.h"

namespace {

std::string Num(double x, int precision = 3) {
  if (std::isnan(x)) return "-";
  std::ostringstream os;
  os.precision(precision);
  os << x;
  return os.str();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace adt::conformance;
  bool sampled = false;
  std::string work = (std::filesystem::temp_directory_path() / "adt_conformance").string();
  std::string filter;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sampled") {
      sampled = true;
    } else if (a == "--work" && i + 1 < argc) {
      work = argv[++i];
    } else if (a == "--filter" && i + 1 < argc) {
      filter = argv[++i];
    } else {
      std::cerr << "usage: conformance_matrix [--sampled] [--work DIR] [--filter SUBSTRING]\n";
      return 2;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Cell> cells = sampled ? SampledMatrix() : FullMatrix();
  std::ostringstream rows;
  int pass = 0, stopped_ok = 0, fail = 0, run = 0;
  std::ostringstream failures;
  for (const Cell& cell : cells) {
    if (!filter.empty() && cell.Name().find(filter) == std::string::npos) continue;
    ++run;
    const std::string dir = (std::filesystem::path(work) / cell.Name()).string();
    std::filesystem::remove_all(dir);
    const CellResult r = RunCell(cell, dir);
    std::filesystem::remove_all(dir);
    const char* verdict = !r.ok() ? "FAIL" : (r.stopped ? "stopped (allowed)" : "pass");
    (!r.ok() ? fail : (r.stopped ? stopped_ok : pass))++;
    rows << "| " << cell.Name() << " | " << (ExpectationOf(cell) == Expectation::kHold ? "hold" : "hold or stop")
         << " | " << verdict << " | " << Num(r.max_speed_error_pct) << " | " << Num(r.max_joint_gap_m) << " | "
         << Num(r.max_abs_articulation_deg) << " | " << Num(r.max_estimate_error_m) << " | "
         << Num(r.max_metric_mismatch) << " | " << Num(r.wall_sec, 2) << " |\n";
    if (!r.ok() || r.stopped) {
      failures << "- `" << cell.Name() << "` (" << verdict << "):";
      if (r.stopped) failures << " " << r.run_error << ";";
      for (const auto& f : r.failures) failures << " " << f << ";";
      failures << "\n";
    }
    std::cerr << cell.Name() << ": " << verdict << "\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "Cells run: " << run << " (" << (sampled ? "sampled" : "full") << " matrix); pass " << pass
            << ", stopped with an allowed RunError " << stopped_ok << ", FAIL " << fail << "; wall " << Num(wall, 4)
            << " s.\n\n"
            << "| cell | expectation | verdict | max speed error % (settled) | max joint gap m | max abs "
               "articulation deg | max zero-noise estimate error m | max metric mismatch (rel.) | wall s |\n"
            << "|---|---|---|---|---|---|---|---|---|\n"
            << rows.str() << "\n";
  if (!failures.str().empty()) std::cout << "Failures and stops:\n\n" << failures.str();
  return fail > 0 ? 1 : 0;
}

// Regression inputs found by the fuzzers (fuzz/) and the absurd-scenario walk: each input that once
// crashed, hung, blew up memory or threw something other than adt::InputError is replayed here
// through the loader it broke, and must give a clean InputError (or load and resolve-reload).
// Inputs live in fuzz/regressions/<target>/ so the fuzzers also use them as seeds. Inputs that
// only break a *run* (the loader accepts them) are exercised by absurd_scenario_test.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench/scenario.h"
#include "bench/sweep.h"
#include "core/error.h"
#include "io/gnss_csv.h"
#include "io/nmea.h"
#include "io/rtklib_pos.h"
#include "io/ubx.h"

namespace adt {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = fs::path(ADT_SOURCE_DIR) / "fuzz" / "regressions";

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `body` on every file of fuzz/regressions/<target> and of the fuzzer's seed corpus
// fuzz/corpus/<target>; only InputError (or success) may come out. A target without any input
// is a failure, not a skip: a replay of nothing would pass whatever the loader does.
template <class F>
void ForEachInput(const std::string& target, F body) {
  std::size_t inputs = 0;
  for (const fs::path& dir : {kRegressions / target, fs::path(ADT_SOURCE_DIR) / "fuzz" / "corpus" / target}) {
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      SCOPED_TRACE(e.path().string());
      ++inputs;
      try {
        body(e.path());
      } catch (const InputError&) {
      } catch (const std::exception& ex) {
        ADD_FAILURE() << "unexpected exception: " << ex.what();
      }
    }
  }
  EXPECT_GT(inputs, 0u) << "no inputs for " << target;
}

TEST(FuzzRegression, ScenarioInputs) {
  ForEachInput("scenario", [](const fs::path& p) {
    const bench::Scenario s = bench::LoadScenarioText(Slurp(p), p.string());
    const std::string resolved = bench::ResolvedScenarioYaml(s);
    EXPECT_EQ(bench::ResolvedScenarioYaml(bench::LoadScenarioText(resolved, "resolved")), resolved);
  });
}

// Sweep inputs whose required keys are missing (draw without max, range without step, a parameter
// without key): YAML::InvalidNode once escaped instead of InputError (sweep_fuzzer finding).
TEST(FuzzRegression, SweepInputs) {
  ForEachInput("sweep", [](const fs::path& p) {
    (void)bench::LoadSweepFile(p.string());
  });
}

// fuzz/regressions/sweep/expansion_1e10_runs.yaml once allocated 1e10 SweepRuns (bad_alloc or the
// OOM killer); the expansion is now bounded at 1e6 runs.
TEST(FuzzRegression, SweepExpansionIsBounded) {
  EXPECT_THROW(bench::LoadSweepFile((kRegressions / "sweep" / "expansion_1e10_runs.yaml").string()), InputError);
}

TEST(FuzzRegression, GnssCsvInputs) {
  ForEachInput("gnss_csv", [](const fs::path& p) { (void)io::ReadGnssCsv(p.string()); });
}

TEST(FuzzRegression, ImporterInputs) {
  ForEachInput("rtklib_pos", [](const fs::path& p) { (void)io::ParseRtklibPos(Slurp(p), p.string()); });
  ForEachInput("nmea", [](const fs::path& p) { (void)io::ParseNmea(Slurp(p), p.string()); });
  ForEachInput("ubx", [](const fs::path& p) { (void)io::ParseUbx(Slurp(p), p.string()); });
}

// nmea_fuzzer found a GGA quality of 6.7e128 cast to int (undefined behaviour; UBSan aborts). It is
// an InputError naming the field.
TEST(FuzzRegression, NmeaHugeGgaQualityIsAnInputError) {
  const fs::path p = kRegressions / "nmea" / "gga_quality_6e128.nmea";
  try {
    (void)io::ParseNmea(Slurp(p), "q.nmea");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GGA quality"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adt

// Output-directory faults and interrupted runs, end to end through RunScenario: an unwritable
// output directory is a RunError before any simulation; a cancelled run leaves no run.json and no
// complete-looking output file, not even the ones of an older finished run in the same directory.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <unistd.h>

#include "bench/eval/json.h"
#include "bench/pipeline.h"
#include "bench/run_dir.h"
#include "bench/scenario.h"
#include "core/error.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) { return adt::test::FreshTempDir("adt-hardening-" + name); }

Scenario ShortScenario(double duration_sec, bool plots) {
  return LoadScenarioText("name: t\nroute: {kind: figure8}\n", "test.yaml",
                          {"duration_sec=" + std::to_string(duration_sec),
                           std::string("output.plots=") + (plots ? "true" : "false")});
}

// A day of simulated time: if any simulation happened before the directory check, this test would
// run for hours instead of failing fast (no wall-clock assertion needed).
TEST(RunFiles, OutputUnderARegularFileIsARunErrorBeforeAnyWork) {
  const fs::path dir = FreshDir("unwritable");
  std::ofstream(dir / "file") << "x";
  RunConfig config;
  config.out_dir = (dir / "file" / "run").string();
  const Scenario day = ShortScenario(86400.0, false);
  try {
    RunScenario(day, config);
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find(config.out_dir), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(RunFiles, OutputDirectoryThatIsAFileIsARunError) {
  const fs::path dir = FreshDir("isfile");
  std::ofstream(dir / "run") << "x";
  RunConfig config;
  config.out_dir = (dir / "run").string();
  EXPECT_THROW(RunScenario(ShortScenario(86400.0, false), config), RunError);
  fs::remove_all(dir);
}

// A cancel flag raised while the run is in its epoch loop: RunError, no run.json, none of the run's
// files (an older complete run in the same directory included), only *.tmp leftovers allowed.
TEST(RunFiles, CancelledRunLeavesNothingThatLooksComplete) {
  const fs::path dir = FreshDir("cancel");
  // First a complete short run, so the directory holds a finished-looking result.
  RunConfig config;
  config.out_dir = dir.string();
  config.html_report = true;  // every file a run can write
  RunScenario(ShortScenario(2.0, false), config);
  ASSERT_TRUE(fs::exists(dir / kRunMarkerFile));
  for (const auto& name : RunOutputFiles()) ASSERT_TRUE(fs::exists(dir / name)) << name;

  std::atomic<bool> cancel{false};
  config.cancel = &cancel;
  // Raise the flag as soon as the new run has removed the old marker (it does so before the loop);
  // the run itself is a day long, so it cannot finish before the flag is seen.
  std::thread canceller([&] {
    while (fs::exists(dir / kRunMarkerFile)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    cancel = true;
  });
  EXPECT_THROW(RunScenario(ShortScenario(86400.0, true), config), RunError);
  canceller.join();
  EXPECT_FALSE(fs::exists(dir / kRunMarkerFile));
  for (const auto& name : RunOutputFiles()) EXPECT_FALSE(fs::exists(dir / name)) << name;
  EXPECT_FALSE(fs::exists(dir / "plots"));
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename() == kLockFile) continue;  // ownership marker, not an output
    EXPECT_EQ(entry.path().extension(), ".tmp") << "unexpected file " << entry.path();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace adt::bench

namespace adt::bench {
namespace {

// run.json comes from the bench's one JSON writer (bench/eval/json.h): its text is exactly what
// JsonText writes of its own parse (numbers as FormatDouble writes them, one file per line), names
// with quotes and line breaks are escaped, and ReadRunManifest reads every field back.
TEST(RunFiles, RunManifestIsWrittenByTheOneJsonWriterAndReadsBack) {
  RunManifest m;
  m.status = "complete";
  m.scenario = "a \"quoted\"\nname\\";
  m.scenario_hash = ContentHash("x");
  m.sweep_manifest_hash = ContentHash("y");
  m.seed = 18446744073709551615ull;
  m.epochs = 1200;
  m.simulated_sec = 120.0;
  m.files = {{"truth.csv", 10, ContentHash("1")}, {"plots/errors.png", 20, ContentHash("2")}};
  const std::string text = RunManifestJson(m);
  EXPECT_EQ(text, eval::JsonText(eval::Json::parse(text), 2));
  EXPECT_NE(text.find("\"simulated_sec\": 120,"), std::string::npos) << text;
  EXPECT_NE(text.find("\n    {\"name\": \"plots/errors.png\", \"bytes\": 20, \"xxh3_128\": "), std::string::npos) << text;

  const fs::path dir = FreshDir("manifest-json");
  std::ofstream(dir / "run.json", std::ios::binary) << text;
  RunManifest back;
  std::string why;
  ASSERT_TRUE(ReadRunManifest(dir.string(), &back, &why)) << why;
  EXPECT_EQ(back.scenario, m.scenario);
  EXPECT_EQ(back.seed, m.seed);
  EXPECT_EQ(back.epochs, m.epochs);
  EXPECT_EQ(back.simulated_sec, m.simulated_sec);
  EXPECT_EQ(back.sweep_manifest_hash, m.sweep_manifest_hash);
  ASSERT_EQ(back.files.size(), 2u);
  EXPECT_EQ(back.files[1].name, "plots/errors.png");
  EXPECT_EQ(back.files[1].bytes, 20u);
  EXPECT_EQ(back.files[1].checksum, m.files[1].checksum);
}

}  // namespace
}  // namespace adt::bench

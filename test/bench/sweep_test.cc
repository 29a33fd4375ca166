#include "bench/sweep.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"
#include "core/stats.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("adt_sweep_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string Read(const fs::path& p) { return test::ReadFileText(p.string()); }
  fs::path dir_;
};

TEST_F(SweepTest, ExpansionIsRowMajorWithRepetitionsInnermost) {
  Write("base.yaml", "name: b\nduration_sec: 1\n");
  const Sweep s = LoadSweepFile(Write("s.yaml",
                                      "base: base.yaml\nseed: 5\nrepetitions: 2\nparameters:\n"
                                      "  - {key: route.speed_mps, values: [1, 2, 3]}\n"
                                      "  - {key: route.kind, values: [circle, straight]}\n"));
  ASSERT_EQ(s.runs.size(), 12u);
  // Run 7 = combination 3 (speed index 1, kind index 1), repetition 1.
  EXPECT_EQ(s.runs[7].assignments[0].second, "2");
  EXPECT_EQ(s.runs[7].assignments[1].second, "straight");
  EXPECT_EQ(s.runs[6].assignments, s.runs[7].assignments);
  EXPECT_EQ(s.runs[0].assignments[1].second, "circle");
  std::set<std::uint64_t> seeds;
  for (const auto& r : s.runs) {
    EXPECT_EQ(r.seed, SweepRunSeed(5, r.index));
    seeds.insert(r.seed);
  }
  EXPECT_EQ(seeds.size(), s.runs.size());
}

TEST_F(SweepTest, RangesAndDrawsExpandDeterministically) {
  Write("base.yaml", "duration_sec: 1\n");
  const std::string text =
      "base: base.yaml\nparameters:\n  - {key: route.speed_mps, range: {start: 1, stop: 2, step: 0.25}}\n"
      "  - {key: gnss.rate_hz, draw: {distribution: uniform, min: 5, max: 10, count: 3, seed: 4}}\n";
  const Sweep a = LoadSweepFile(Write("s.yaml", text));
  const Sweep b = LoadSweepFile(Write("s2.yaml", text));
  ASSERT_EQ(a.parameters[0].values, (std::vector<std::string>{"1", "1.25", "1.5", "1.75", "2"}));
  ASSERT_EQ(a.parameters[1].values.size(), 3u);
  EXPECT_EQ(a.parameters[1].values, b.parameters[1].values);
  for (const auto& v : a.parameters[1].values) {
    EXPECT_GE(std::stod(v), 5.0);
    EXPECT_LT(std::stod(v), 10.0);
  }
  EXPECT_EQ(a.runs.size(), 15u);
}

TEST_F(SweepTest, BadSweepFilesNameTheKey) {
  Write("base.yaml", "");
  auto error = [&](const std::string& text) {
    try {
      LoadSweepFile(Write("bad.yaml", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("base: base.yaml\nrepetition: 2\n").find("did you mean 'repetitions'"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nparameters:\n  - {key: a, values: [1], range: {start: 0, stop: 1, step: 1}}\n")
                .find("parameters[0]: give exactly one of values, range or draw"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nparameters:\n  - {key: a, range: {start: 0, stop: 1, step: 0}}\n")
                .find("step > 0"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nparameters:\n  - {key: a, draw: {distribution: cauchy, count: 2}}\n")
                .find("unknown distribution 'cauchy'"),
            std::string::npos);
  EXPECT_NE(error("seed: 1\n").find("base: missing"), std::string::npos);
}

TEST(Shard, ExplicitAndSchedulerConventions) {
  EXPECT_EQ(ParseShard("3/4").index, 3u);
  EXPECT_EQ(ParseShard("3/4").count, 4u);
  EXPECT_THROW(ParseShard("4/4"), InputError);
  EXPECT_THROW(ParseShard("x/4"), InputError);
  EXPECT_THROW(ParseShard("2"), InputError);
  for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "JOB_COMPLETION_INDEX", "ADT_SHARD_COUNT",
                        "CI_NODE_INDEX", "CI_NODE_TOTAL", "GTEST_SHARD_INDEX", "GTEST_TOTAL_SHARDS"}) {
    unsetenv(v);
  }
  EXPECT_THROW(ParseShard("auto"), InputError);
  setenv("CI_NODE_INDEX", "2", 1);  // GitLab is 1-based
  setenv("CI_NODE_TOTAL", "3", 1);
  EXPECT_EQ(ParseShard("auto").index, 1u);
  EXPECT_EQ(ParseShard("auto").count, 3u);
  setenv("CI_NODE_INDEX", "0", 1);
  EXPECT_THROW(ParseShard("auto"), InputError);
  unsetenv("CI_NODE_INDEX");
  unsetenv("CI_NODE_TOTAL");
  setenv("SLURM_ARRAY_TASK_ID", "0", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "2", 1);
  EXPECT_EQ(ParseShard("auto").index, 0u);
  EXPECT_EQ(ParseShard("auto").count, 2u);
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  EXPECT_THROW(ParseShard("auto"), InputError);  // an index without a count is an error, not shard 0/1
  unsetenv("SLURM_ARRAY_TASK_ID");
  setenv("JOB_COMPLETION_INDEX", "4", 1);
  setenv("ADT_SHARD_COUNT", "5", 1);
  EXPECT_EQ(ParseShard("auto").index, 4u);
  unsetenv("JOB_COMPLETION_INDEX");
  unsetenv("ADT_SHARD_COUNT");
}

// A sweep split in two shards and merged gives exactly the unsplit result; rerunning skips
// finished runs; a bad parameter combination is recorded and does not stop the others.
TEST_F(SweepTest, ShardsMergeToTheUnsplitResultAndRerunsSkip) {
  Write("base.yaml", "name: b\nduration_sec: 40\nroute: {kind: circle}\noutput: {plots: false}\n");
  // A combination every run would reject stops the sweep before any run (exit 2), naming it.
  const std::string bad = Write("bad.yaml",
                                "base: base.yaml\nseed: 11\nrepetitions: 2\nparameters:\n"
                                "  - {key: route.speed_mps, values: [2.0, 3.0, -1.0]}\n");
  SweepArgs bad_args;
  bad_args.sweep_file = bad;
  bad_args.out_dir = (dir_ / "bad").string();
  bad_args.quiet = true;
  try {
    RunSweep(bad_args, nullptr);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run 4 (route.speed_mps=-1.0)"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "runs"));

  const std::string sweep = Write("s.yaml",
                                  "base: base.yaml\nseed: 11\nrepetitions: 2\nparameters:\n"
                                  "  - {key: route.speed_mps, values: [2.0, 3.0]}\n"
                                  "metrics: [truth.proposed.heading_deg.rms, truth.clas_only.east_m.rms]\n");
  SweepArgs all;
  all.sweep_file = sweep;
  all.out_dir = (dir_ / "all").string();
  all.jobs = 2;
  all.quiet = true;
  const SweepOutcome o = RunSweep(all, nullptr);
  EXPECT_EQ(o.selected, 4u);
  EXPECT_EQ(o.succeeded, 4u);
  EXPECT_EQ(o.failed, 0u);

  const SweepOutcome again = RunSweep(all, nullptr);
  EXPECT_EQ(again.skipped, 4u);
  EXPECT_EQ(again.succeeded, 0u);

  SweepArgs shard = all;
  shard.jobs = 1;
  for (const char* k : {"0/2", "1/2"}) {
    shard.shard = k;
    shard.out_dir = (dir_ / (std::string("shard") + k[0])).string();
    RunSweep(shard, nullptr);
  }
  CommandMerge({all.out_dir}, (dir_ / "merged_all").string());
  CommandMerge({(dir_ / "shard0").string(), (dir_ / "shard1").string()}, (dir_ / "merged_shards").string());
  const std::string unsplit = Read(dir_ / "merged_all" / "summary.csv");
  EXPECT_EQ(unsplit, Read(dir_ / "merged_shards" / "summary.csv"));
  EXPECT_EQ(Read(dir_ / "merged_all" / "summary.json"), Read(dir_ / "merged_shards" / "summary.json"));
  EXPECT_NE(unsplit.find("truth.proposed.heading_deg.rms"), std::string::npos);
  // Repetitions of one combination have different seeds, so different numbers.
  std::istringstream lines(unsplit);
  std::string header, r0, r1;
  std::getline(lines, header);
  std::getline(lines, r0);
  std::getline(lines, r1);
  EXPECT_NE(r0.substr(r0.find(",ok,")), r1.substr(r1.find(",ok,")));
  EXPECT_EQ(r0.find("nan"), std::string::npos) << r0;
}

// 100000 day-long runs (~15 GB each with every CSV) fit on no disk: refused before the first
// run, with the size and the free space; no run directory and no manifest are written.
TEST_F(SweepTest, ASweepThatCannotFitOnTheDiskIsRefusedBeforeAnyRun) {
  Write("day.yaml", "name: d\nduration_sec: 86400\nroute: {kind: circle}\noutput: {plots: false}\n");
  SweepArgs args;
  args.sweep_file = Write("big.yaml", "base: day.yaml\nseed: 1\nrepetitions: 100000\n");
  args.out_dir = (dir_ / "big").string();
  args.quiet = true;
  try {
    RunSweep(args, nullptr);
    ADD_FAILURE() << "expected a free-space error";
  } catch (const RunError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the sweep's 100000 runs to go: about"), std::string::npos) << what;
    EXPECT_NE(what.find("GB are free in"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(dir_ / "big" / "runs"));
  EXPECT_FALSE(fs::exists(dir_ / "big" / "sweep_manifest.yaml"));
}

TEST_F(SweepTest, ASeedParameterIsHonouredAndASeedInSetIsAnError) {
  Write("base.yaml", "name: b\nduration_sec: 1\n");
  const Sweep s = LoadSweepFile(Write("s.yaml", "base: base.yaml\nparameters:\n  - {key: seed, values: [7, 9]}\n"));
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_EQ(s.runs[0].seed, 7u);
  EXPECT_EQ(s.runs[1].seed, 9u);
  const std::vector<std::string> o = RunOverrides(s, s.runs[1]);
  EXPECT_EQ(std::count_if(o.begin(), o.end(), [](const std::string& x) { return x.rfind("seed=", 0) == 0; }), 1);
  EXPECT_NE(std::find(o.begin(), o.end(), "seed=9"), o.end());
  EXPECT_THROW(LoadSweepFile(Write("r.yaml", "base: base.yaml\nrepetitions: 2\nparameters:\n  - {key: seed, values: [7]}\n")),
               InputError);
  try {
    LoadSweepFile(Write("t.yaml", "base: base.yaml\nset: {seed: 3}\n"));
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("set.seed"), std::string::npos) << e.what();
  }
}

// Summaries state n, the mean and its 95 % Student interval per combination.
TEST_F(SweepTest, SummaryCarriesTheMeanAndItsInterval) {
  Write("base.yaml", "name: b\nduration_sec: 10\nroute: {kind: circle}\noutput: {plots: false}\n");
  SweepArgs a;
  a.sweep_file = Write("s.yaml", "base: base.yaml\nseed: 3\nrepetitions: 3\nmetrics: [truth.proposed.heading_deg.rms]\n");
  a.out_dir = (dir_ / "out").string();
  a.jobs = 2;
  a.quiet = true;
  ASSERT_EQ(RunSweep(a, nullptr).succeeded, 3u);
  ASSERT_EQ(CommandMerge({a.out_dir}, a.out_dir), 0);
  const CsvTable runs = CsvTable::Read((dir_ / "out" / "summary.csv").string());
  std::vector<double> v;
  for (std::size_t r = 0; r < runs.rows(); ++r) v.push_back(runs.Number(r, runs.Column("truth.proposed.heading_deg.rms")));
  const MeanInterval expected = ComputeMeanInterval(v);
  const CsvTable ci = CsvTable::Read((dir_ / "out" / "summary_intervals.csv").string());
  ASSERT_EQ(ci.rows(), 1u);
  EXPECT_EQ(ci.Number(0, ci.Column("truth.proposed.heading_deg.rms.n")), 3.0);
  EXPECT_DOUBLE_EQ(ci.Number(0, ci.Column("truth.proposed.heading_deg.rms.mean")), expected.mean);
  EXPECT_NEAR(ci.Number(0, ci.Column("truth.proposed.heading_deg.rms.ci95_lo")), expected.lo, 1e-12);
  EXPECT_GT(expected.hi - expected.lo, 0.0);
  EXPECT_NE(Read(dir_ / "out" / "summary.md").find("(n 3)"), std::string::npos);
}

}  // namespace
}  // namespace adt::bench

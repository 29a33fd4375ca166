// Determinism across processes, jobs and shards, through the real `adtbench` binary: the same
// scenario run by two processes gives byte-identical files (plots included); a sweep run with
// --jobs 1, with --jobs 2, and as two shards into one directory gives byte-identical run files
// and the same merged summary.csv.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <unistd.h>

#include "test/support/test_files.h"

namespace {

namespace fs = std::filesystem;

// Below this process's temporary root, one per test: ctest runs the tests of this file as
// parallel processes, so a shared name would let one test remove the other's files.
fs::path Root() {
  return adt::test::ProcessTempRoot() /
         ("adt-hardening-det-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
}

int Adtbench(const std::string& args) {
  const std::string cmd = std::string(ADTBENCH_EXE) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every regular file under `dir`, by relative path, with its bytes.
std::map<std::string, std::string> Tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    // The lock file holds the pid of the last writer: an ownership marker, not an output.
    if (!e.is_regular_file() || e.path().filename() == ".adtbench.lock") continue;
    files[fs::relative(e.path(), dir).string()] = Slurp(e.path());
  }
  return files;
}

void ExpectSameFiles(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
  for (const auto& [name, bytes] : a) {
    const auto it = b.find(name);
    if (it == b.end()) {
      ADD_FAILURE() << name << " missing in the second output";
      continue;
    }
    EXPECT_TRUE(it->second == bytes) << name << " differs (" << bytes.size() << " vs " << it->second.size() << " bytes)";
  }
  for (const auto& [name, bytes] : b) EXPECT_TRUE(a.count(name)) << name << " only in the second output";
}

class Determinism : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(Root());
    fs::create_directories(Root());
  }
  void TearDown() override { fs::remove_all(Root()); }
};

TEST_F(Determinism, TwoProcessesWriteIdenticalFilesPlotsIncluded) {
  const std::string scenario = std::string(ADT_SOURCE_DIR) + "/scenarios/figure8.yaml";
  for (const char* run : {"a", "b"}) {
    ASSERT_EQ(Adtbench("run " + scenario + " -q --set duration_sec=6 --out " + (Root() / run).string()), 0);
  }
  const auto a = Tree(Root() / "a");
  ASSERT_TRUE(a.count("run.json"));
  ASSERT_TRUE(a.count("estimates.csv"));
  bool any_plot = false;
  for (const auto& [name, bytes] : a) any_plot = any_plot || name.rfind("plots/", 0) == 0;
  EXPECT_TRUE(any_plot);
  ExpectSameFiles(a, Tree(Root() / "b"));
}

TEST_F(Determinism, SweepJobsAndShardsGiveIdenticalRuns) {
  const fs::path sweep = Root() / "sweep.yaml";
  std::ofstream(sweep) << "name: det\nbase: " << ADT_SOURCE_DIR << "/scenarios/figure8.yaml\nseed: 5\n"
                       << "repetitions: 2\nset: {duration_sec: 3, output: {plots: false}}\n"
                       << "parameters:\n  - {key: gnss.clas.shared_fraction, values: [0.0, 0.9]}\n";
  ASSERT_EQ(Adtbench("sweep " + sweep.string() + " -q --jobs 1 --out " + (Root() / "j1").string()), 0);
  ASSERT_EQ(Adtbench("sweep " + sweep.string() + " -q --jobs 2 --out " + (Root() / "j2").string()), 0);
  ASSERT_EQ(Adtbench("sweep " + sweep.string() + " -q --shard 1/2 --out " + (Root() / "sh").string()), 0);
  ASSERT_EQ(Adtbench("sweep " + sweep.string() + " -q --shard 0/2 --out " + (Root() / "sh").string()), 0);
  for (const char* d : {"j1", "j2", "sh"}) ASSERT_EQ(Adtbench(std::string("merge ") + (Root() / d).string()), 0);
  const auto j1 = Tree(Root() / "j1" / "runs");
  ASSERT_EQ(j1.count("run-000003/run.json"), 1u);
  ASSERT_EQ(j1.count("run-000003/estimates.csv"), 1u);
  ExpectSameFiles(j1, Tree(Root() / "j2" / "runs"));
  ExpectSameFiles(j1, Tree(Root() / "sh" / "runs"));
  const std::string summary = Slurp(Root() / "j1" / "summary.csv");
  ASSERT_FALSE(summary.empty());
  EXPECT_EQ(summary, Slurp(Root() / "j2" / "summary.csv"));
  EXPECT_EQ(summary, Slurp(Root() / "sh" / "summary.csv"));
}

}  // namespace

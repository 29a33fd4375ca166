// `merge` on sweeps written without running them (synthetic_sweep.h):
//  - its outputs are byte for byte the ones recorded from merge before it streamed the runs
//    (test/hardening/data/merge_*.txt: name, size and checksum of every text output, the names of
//    the figures; ADT_RECORD_MERGE=1 rewrites them from the merge being tested);
//  - its peak memory does not grow with the number of runs (it used to hold every run's metrics,
//    the manifest's YAML tree and the whole summary.json tree: 7 GB for 1e6 runs).
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/run_dir.h"
#include "bench/sweep.h"
#include "test/hardening/synthetic_sweep.h"
#include "test/support/test_files.h"

namespace adt::test {
namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// "name bytes checksum" of every text output, "name png" of every figure, sorted.
std::string Listing(const fs::path& out) {
  std::vector<std::string> lines;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (!e.is_regular_file()) continue;
    const std::string name = fs::relative(e.path(), out).generic_string();
    if (name.rfind(".adtbench", 0) == 0) continue;  // the directory's lock file
    if (e.path().extension() == ".png") {
      // Figure bytes depend on the compiler's floating point (the ASan tree is clang): names only.
      lines.push_back(name + " png");
      continue;
    }
    const bench::FileDigest d = bench::DigestFile(out.string(), name);
    lines.push_back(name + " " + std::to_string(d.bytes) + " " + d.checksum);
  }
  std::sort(lines.begin(), lines.end());
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  return text;
}

void ExpectRecordedMerge(const SyntheticSweepOptions& options, const std::string& record) {
  const std::string dir = FreshTempDir("adt_merge_" + record);
  const std::string sweep_out = WriteSyntheticSweep(dir, options);
  const std::string merged = dir + "/merged";
  // Failed and missing runs: merge exits 1 after writing everything.
  EXPECT_EQ(bench::CommandMerge({sweep_out}, merged), 1);
  const std::string listing = Listing(merged);
  const fs::path recorded = fs::path(ADT_SOURCE_DIR) / "test" / "hardening" / "data" / ("merge_" + record + ".txt");
  const char* rec = std::getenv("ADT_RECORD_MERGE");
  if (rec != nullptr && std::string(rec) == "1") {
    fs::create_directories(recorded.parent_path());
    std::ofstream(recorded, std::ios::binary) << listing;
  }
  EXPECT_EQ(listing, ReadFileText(recorded.string())) << "merge of " << record << " differs from " << recorded;
}

TEST(Merge, StreamedResultIsTheRecordedOneForALineAndAGridSweep) {
  SyntheticSweepOptions line;  // one numeric parameter: line figures
  line.values = 6;
  line.repetitions = 3;
  ExpectRecordedMerge(line, "line");
  SyntheticSweepOptions grid;  // two parameters, one categorical with ',' and '"': heat maps
  grid.parameters = 2;
  grid.values = 4;
  grid.repetitions = 2;
  ExpectRecordedMerge(grid, "grid");
}

// Peak RSS (kB) of a child process that merges `runs` synthetic runs.
long MergePeakRssKb(std::size_t values, int repetitions) {
  const std::string dir = FreshTempDir("adt_merge_rss_" + std::to_string(values));
  SyntheticSweepOptions o;
  o.values = values;
  o.repetitions = repetitions;
  const std::string out = WriteSyntheticSweep(dir, o);
  const pid_t pid = fork();
  if (pid == 0) {
    if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(3);
    try {
      _exit(bench::CommandMerge({out}, dir + "/merged") == 1 ? 0 : 4);
    } catch (...) {
      _exit(5);
    }
  }
  int status = 0;
  struct rusage usage {};
  EXPECT_EQ(::wait4(pid, &status, 0, &usage), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "merge child status " << status;
  fs::remove_all(dir);
  return usage.ru_maxrss;
}

TEST(Merge, PeakMemoryDoesNotGrowWithTheNumberOfRuns) {
  if (kAddressSanitizer) {
    // ASan's quarantine keeps freed memory resident, so RSS grows with what was ever allocated.
    GTEST_SKIP() << "peak RSS is not the program's under AddressSanitizer";
  }
  // 200 and 2000 runs (2 repetitions, 18 summary metrics, 60 more metric rows per run). Holding
  // every run, merge grew by 10.6 kB a run (28.7 MB from 300 to 3000 runs); streamed, what remains
  // per combination is the figure data (3 doubles per summary metric: 0.4 MB for 900 more).
  const long small_kb = MergePeakRssKb(100, 2);
  const long large_kb = MergePeakRssKb(1000, 2);
  std::printf("[measured] merge peak RSS: %ld kB for 200 runs, %ld kB for 2000\n", small_kb, large_kb);
  EXPECT_LT(large_kb - small_kb, 3 * 1024) << "peak RSS " << small_kb << " kB for 200 runs, " << large_kb
                                           << " kB for 2000";
}

}  // namespace
}  // namespace adt::test

// Run-directory integrity and strict inputs, end to end through the `adtbench` binary:
//  - kill -9 of a sweep, an immediate resume, kill -9 of the resumed sweep, a final resume: no
//    orphan keeps writing, every run.json's sizes and checksum verify, no NUL-filled file, no *.tmp;
//    a file damaged after the run makes merge refuse and resume re-run exactly that run;
//  - two sweeps on one --out: no false error.txt;
//  - --out never deletes or overwrites what the bench did not write; path names are validated;
//  - summaries quote their cells and merge refuses shards of a different `set:`;
//  - malformed inputs exit 2 with one sentence naming file and line (or the override);
//  - stdout on a full disk is an error.
// ADT_HARDENING_EXE overrides the binary (to show a test failing on an older build).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/run_dir.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;
using adt::test::FreshTempDir;
using adt::test::ReadFileText;

std::string Exe() {
  const char* over = std::getenv("ADT_HARDENING_EXE");
  return over != nullptr && *over != '\0' ? over : ADTBENCH_EXE;
}

struct Result {
  int code = -1;
  std::string err;
};

// Runs `adtbench <args>` through the shell, stdout to `out` (default /dev/null).
Result Adt(const std::string& dir, const std::string& args, const std::string& out = "/dev/null") {
  const std::string err_file = dir + "/.stderr";
  const int status = std::system((Exe() + " " + args + " >" + out + " 2>" + err_file).c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.err = ReadFileText(err_file);
  fs::remove(err_file);
  return r;
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// Starts `adtbench <args...>` as a child (not in a shell, so its pid is adtbench's).
// Runs adtbench with `args`, stdout to /dev/null, stderr to `err_path` (/dev/null if empty).
pid_t Spawn(const std::vector<std::string>& args, const std::string& err_path = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    const std::string exe = Exe();
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const char* err = err_path.empty() ? "/dev/null" : err_path.c_str();
    if (std::freopen("/dev/null", "w", stdout) == nullptr || std::freopen(err, "w", stderr) == nullptr) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Processes whose command line mentions `needle` (the sweep and its run children).
std::vector<int> ProcessesMentioning(const std::string& needle) {
  std::vector<int> pids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = ReadFileText(e.path().string() + "/cmdline");
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    // Zombies (waiting for a reaper) no longer write; only count live processes.
    const std::string stat = ReadFileText(e.path().string() + "/stat");
    const std::size_t paren = stat.rfind(')');
    const bool zombie = paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'Z';
    if (!zombie && cmdline.find(needle) != std::string::npos) pids.push_back(std::stoi(name));
  }
  return pids;
}

// What each process is (its parent and state tell the sweep, a run child and an orphan apart),
// for a failure message.
std::string Describe(const std::vector<int>& pids) {
  std::string text;
  for (const int pid : pids) {
    const std::string stat = ReadFileText("/proc/" + std::to_string(pid) + "/stat");
    const std::size_t paren = stat.rfind(')');
    std::istringstream rest(paren == std::string::npos ? std::string() : stat.substr(paren + 1));
    std::string state;
    int ppid = 0;
    rest >> state >> ppid;
    text += " [pid " + std::to_string(pid) + ", parent " + std::to_string(ppid) + ", state " + state + "]";
  }
  return text;
}

std::vector<int> WaitForNoProcesses(const std::string& needle, double timeout_sec) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_sec);
  std::vector<int> left = ProcessesMentioning(needle);
  while (!left.empty() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    left = ProcessesMentioning(needle);
  }
  return left;
}

// True once some run directory holds a file being written (a temporary) or a finished run.
// A temporary under out/runs (the bench writes FILE.PID-N.tmp and renames it); with `file`, only
// that file's. A run's small files (resolved_scenario.yaml, run.json) are temporaries for an
// instant, so a check that must still hold a moment later names the long-written file.
bool SweepIsWriting(const fs::path& out, const std::string& file = "") {
  std::error_code ec;
  if (!fs::exists(out / "runs", ec)) return false;
  for (fs::recursive_directory_iterator it(out / "runs", ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() != ".tmp") continue;
    if (file.empty() || it->path().filename().string().rfind(file + ".", 0) == 0) return true;
  }
  return false;
}

// Kills the sweep with SIGKILL once it is writing; returns the moment it was reaped.
fs::file_time_type KillWhileWriting(pid_t pid, const fs::path& out) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!SweepIsWriting(out) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const fs::file_time_type killed = fs::file_time_type::clock::now();
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the sweep ended before it was killed";
  return killed;
}

// Files under out/runs written after `after`: an orphaned run child would keep writing its run.
std::vector<std::string> WrittenAfter(const fs::path& out, fs::file_time_type after) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(out / "runs", ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code fec;
    if (it->is_regular_file(fec) && fs::last_write_time(it->path(), fec) > after) files.push_back(it->path().string());
  }
  return files;
}

std::size_t NulBytes(const std::string& bytes) {
  std::size_t n = 0;
  for (char c : bytes) n += c == '\0';
  return n;
}

// Every run directory: run.json verifies (sizes, checksum), no NUL byte in any CSV, no temporary.
void ExpectEveryRunVerified(const fs::path& out, std::size_t runs) {
  for (std::size_t i = 0; i < runs; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "run-%06zu", i);
    const fs::path dir = out / "runs" / name;
    RunManifest m;
    std::string why;
    EXPECT_TRUE(VerifyRunManifest(dir.string(), &m, &why)) << name << ": " << why;
    EXPECT_GE(m.files.size(), 8u) << name;
    for (const auto& e : fs::directory_iterator(dir)) {
      EXPECT_NE(e.path().extension(), ".tmp") << e.path();
      if (e.path().extension() == ".csv") {
        EXPECT_EQ(NulBytes(ReadFileText(e.path().string())), 0u) << e.path();
      }
    }
    EXPECT_FALSE(fs::exists(dir / "error.txt")) << name;
  }
}

class Integrity : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshTempDir("adt_integrity_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    // 90 s runs without figures: ~0.45 s of CPU each in Release, long enough to be killed mid-write.
    Write(dir_ + "/base.yaml", "name: b\nduration_sec: 90\nroute: {kind: figure8}\noutput: {plots: false}\n");
  }
  // A failed test can leave its sweep or runs alive (an ASSERT returns before the kill); they are
  // ended here so that they cannot write on, nor be counted by the next run of the test. Only
  // adtbench processes working under this test's own directory, never this process.
  void TearDown() override {
    if (dir_.empty()) return;
    for (const int pid : ProcessesMentioning(dir_ + "/")) {
      if (pid == ::getpid()) continue;
      std::string cmdline = ReadFileText("/proc/" + std::to_string(pid) + "/cmdline");
      if (cmdline.compare(0, Exe().size() + 1, Exe() + std::string(1, '\0')) != 0) continue;
      ::kill(pid, SIGKILL);
    }
  }
  std::string dir_;
};

TEST_F(Integrity, KillNineResumeKillAgainResumeEndsWithEveryChecksumVerified) {
  const std::size_t runs = 6;
  Write(dir_ + "/s.yaml", "base: base.yaml\nseed: 5\nrepetitions: 6\n"
                          "metrics: [truth.proposed.heading_deg.rms]\n");
  const fs::path out = fs::path(dir_) / "out";
  const std::vector<std::string> args = {"sweep", dir_ + "/s.yaml", "--out", out.string(), "-j", "2", "-q"};

  // The run children die with the sweep: nothing keeps writing into the run directories. A child
  // dies within milliseconds of the signal (later only if the machine is loaded, and then it
  // writes nothing more); an orphan would still have most of a run (~0.45 s of CPU) to write.
  const auto grace = std::chrono::milliseconds(250);
  fs::file_time_type killed = KillWhileWriting(Spawn(args), out);
  EXPECT_EQ(WaitForNoProcesses(out.string(), 10.0), std::vector<int>{}) << "orphans after kill -9 of the sweep"
                                                                  << Describe(ProcessesMentioning(out.string()));
  EXPECT_EQ(WrittenAfter(out, killed + grace), std::vector<std::string>{}) << "written after kill -9 of the sweep";

  killed = KillWhileWriting(Spawn(args), out);  // the resumed sweep, killed again
  EXPECT_EQ(WaitForNoProcesses(out.string(), 10.0), std::vector<int>{}) << "orphans after the second kill -9"
                                                                  << Describe(ProcessesMentioning(out.string()));
  EXPECT_EQ(WrittenAfter(out, killed + grace), std::vector<std::string>{}) << "written after the second kill -9";

  const Result final_resume = Adt(dir_, "sweep " + dir_ + "/s.yaml --out " + out.string() + " -j 2 -q");
  EXPECT_EQ(final_resume.code, 0) << final_resume.err;
  ExpectEveryRunVerified(out, runs);
  const Result merged = Adt(dir_, "merge " + out.string());
  EXPECT_EQ(merged.code, 0) << merged.err;

  // A file damaged after the run (same size, NUL-filled): merge refuses, resume re-runs that run.
  const fs::path truth = out / "runs" / "run-000002" / "truth.csv";
  const std::size_t bytes = fs::file_size(truth);
  Write(truth.string(), std::string(bytes, '\0'));
  const Result refused = Adt(dir_, "merge " + out.string());
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.err.find("run-000002: truth.csv does not match its checksum"), std::string::npos) << refused.err;
  const Result resumed = Adt(dir_, "sweep " + dir_ + "/s.yaml --out " + out.string() + " -j 2", dir_ + "/summary.txt");
  EXPECT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(ReadFileText(dir_ + "/summary.txt").find("1 finished, 5 already done"), std::string::npos)
      << ReadFileText(dir_ + "/summary.txt");
  ExpectEveryRunVerified(out, runs);
  EXPECT_EQ(Adt(dir_, "merge " + out.string()).code, 0);
}

TEST_F(Integrity, TwoSweepsOnOneOutputDirectoryGiveNoFalseErrors) {
  Write(dir_ + "/s.yaml", "base: base.yaml\nseed: 6\nrepetitions: 4\nset: {duration_sec: 20}\n"
                          "metrics: [truth.proposed.heading_deg.rms]\n");
  const std::string out = dir_ + "/out";
  const std::vector<std::string> args = {"sweep", dir_ + "/s.yaml", "--out", out, "-q"};
  const pid_t a = Spawn(args);
  const pid_t b = Spawn(args);
  int sa = 0, sb = 0;
  ::waitpid(a, &sa, 0);
  ::waitpid(b, &sb, 0);
  EXPECT_TRUE(WIFEXITED(sa) && WEXITSTATUS(sa) == 0);
  EXPECT_TRUE(WIFEXITED(sb) && WEXITSTATUS(sb) == 0);
  ExpectEveryRunVerified(out, 4);
}

TEST_F(Integrity, OutNeverDeletesOrOverwritesWhatTheBenchDidNotWrite) {
  const std::string user = dir_ + "/thesis";
  fs::create_directories(user + "/plots/deep");
  Write(user + "/plots/deep/thesis.tex", "my thesis");
  Write(user + "/summary.md", "my notes");
  const std::string run = "run " + dir_ + "/base.yaml --set duration_sec=1 --set output.plots=true -q --out " + user;
  const Result refused = Adt(dir_, run);
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_NE(refused.err.find("was not written by adtbench"), std::string::npos) << refused.err;
  EXPECT_EQ(ReadFileText(user + "/summary.md"), "my notes");
  EXPECT_FALSE(fs::exists(user + "/run.json"));
  // --force writes the run but still removes nothing it did not write (plots/deep survives).
  const Result forced = Adt(dir_, run + " --force");
  EXPECT_EQ(forced.code, 0) << forced.err;
  EXPECT_EQ(ReadFileText(user + "/plots/deep/thesis.tex"), "my thesis");
  // A second run into what is now a bench directory needs no --force and keeps the user's file.
  EXPECT_EQ(Adt(dir_, run).code, 0);
  EXPECT_EQ(ReadFileText(user + "/plots/deep/thesis.tex"), "my thesis");
}

TEST_F(Integrity, NamesUsedInPathsAreValidatedAtLoad) {
  // A method name with a space, comma, quote, '#' or line break: validate rejects it with the line.
  for (const std::string bad : {"a b", "a,b", "a\\\"b", "a#b", "a\\nb"}) {
    Write(dir_ + "/m.yaml", "name: m\nduration_sec: 1\nestimator:\n  methods:\n    - {name: \"" + bad +
                                "\", kind: proposed}\noutput: {plots: false}\n");
    const Result v = Adt(dir_, "validate " + dir_ + "/m.yaml");
    EXPECT_EQ(v.code, 2) << bad << ": " << v.err;
    EXPECT_NE(v.err.find("m.yaml:5:"), std::string::npos) << bad << ": " << v.err;
    const Result r = Adt(dir_, "run " + dir_ + "/m.yaml -q --out " + dir_ + "/m_out");
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;  // was SIGABRT (134) with *.tmp left behind
    EXPECT_FALSE(fs::exists(dir_ + "/m_out/run.json"));
  }
  // A regression case named to climb out of --out.
  Write(dir_ + "/suite.yaml", "name: s\ncases:\n  - {name: ../../victim, scenario: base.yaml}\n");
  const Result r = Adt(dir_, "regress " + dir_ + "/suite.yaml --out " + dir_ + "/reg/a/b");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("suite.yaml:3:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/reg/victim"));
}

TEST_F(Integrity, SummaryQuotesCellsAndMergeRefusesADifferentSet) {
  Write(dir_ + "/s.yaml", "base: base.yaml\nrepetitions: 1\nset: {duration_sec: 1}\nparameters:\n"
                          "  - {key: output.figures.scene_times_sec, values: [[0.25, 0.5]]}\n"
                          "metrics: [truth.proposed.heading_deg.rms]\n");
  Write(dir_ + "/t.yaml", "base: base.yaml\nrepetitions: 1\nset: {duration_sec: 2}\nparameters:\n"
                          "  - {key: output.figures.scene_times_sec, values: [[0.25, 0.5]]}\n"
                          "metrics: [truth.proposed.heading_deg.rms]\n");
  const Result a = Adt(dir_, "sweep " + dir_ + "/s.yaml -q --out " + dir_ + "/a");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(Adt(dir_, "sweep " + dir_ + "/t.yaml -q --out " + dir_ + "/b").code, 0);
  ASSERT_EQ(Adt(dir_, "merge " + dir_ + "/a").code, 0);
  const std::string csv = ReadFileText(dir_ + "/a/summary.csv");
  EXPECT_NE(csv.find(",\"[0.25, 0.5]\","), std::string::npos) << csv;
  const Result mixed = Adt(dir_, "merge " + dir_ + "/a " + dir_ + "/b --out " + dir_ + "/m");
  EXPECT_EQ(mixed.code, 2) << mixed.err;
  EXPECT_NE(mixed.err.find("different sweep"), std::string::npos) << mixed.err;
  // The same sweep file with another set: into an existing sweep directory is refused up front.
  const Result reuse = Adt(dir_, "sweep " + dir_ + "/t.yaml -q --out " + dir_ + "/a");
  EXPECT_EQ(reuse.code, 2) << reuse.err;
}

TEST_F(Integrity, MalformedInputsExitTwoWithOneSentence) {
  const std::string base = dir_ + "/base.yaml";
  Write(dir_ + "/empty.yaml", "");
  Write(dir_ + "/comments.yaml", "# nothing here\n");
  Write(dir_ + "/two.yaml", "name: a\n---\nseed: 3\n");
  Write(dir_ + "/quote.yaml", "description: \"abc\nseed: 3\"\nname: x\n");
  fs::create_directories(dir_ + "/adir");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"validate " + dir_ + "/adir", "is a directory"},
      {"validate " + dir_ + "/empty.yaml", "holds no YAML document"},
      {"validate " + dir_ + "/comments.yaml", "holds no YAML document"},
      {"validate " + dir_ + "/two.yaml", "two.yaml:3:1:"},
      {"validate " + dir_ + "/quote.yaml", "quote.yaml:1:14:"},
      {"validate " + base + " --set seed=1 --set seed=2", "sets 'seed' again"},
      {"run " + base + " --seed -1 -q --out " + dir_ + "/o1", "--seed"},
      {"run " + base + " --seed 18446744073709551616 -q --out " + dir_ + "/o2", "--seed"},
      // A check that spans modules: validate rejects it first and names the override.
      {"validate " + base + " --set route.figure8_lobe_radius_m=6", "override 'route.figure8_lobe_radius_m=6'"},
      {"validate " + base + " --set output.figures.width_px=8000 --set output.figures.height_px=8000 "
       "--set output.plots=true", "Mpx"},
      {"estimate " + dir_ + "/missing.csv --truck " + dir_ + "/adir --out " + dir_ + "/e", "is a directory"},
  };
  for (const auto& [args, expected] : cases) {
    const Result r = Adt(dir_, args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  }
  // A sweep metric that does not exist: exit 2 before any run, not a column of nan.
  Write(dir_ + "/s.yaml", "base: base.yaml\nmetrics: [truth.proposed.heading_deg.rsm]\n");
  const Result s = Adt(dir_, "sweep " + dir_ + "/s.yaml -q --out " + dir_ + "/so");
  EXPECT_EQ(s.code, 2) << s.err;
  EXPECT_NE(s.err.find("did you mean 'truth.proposed.heading_deg.rms'"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(dir_ + "/so/runs"));
}

// `estimate` on a run's own GNSS log reproduces the run's estimates byte for byte; `plot` redraws
// the figures; non-finite truth is an InputError naming the file, not a raw library error.
TEST_F(Integrity, EstimateAndPlotEndToEnd) {
  const std::string run_dir = dir_ + "/run";
  ASSERT_EQ(Adt(dir_, "run " + dir_ + "/base.yaml --set duration_sec=3 -q --out " + run_dir).code, 0);
  const Result e = Adt(dir_, "estimate " + run_dir + "/gnss.csv --truck " + run_dir + "/resolved_scenario.yaml --out " +
                                 dir_ + "/est");
  ASSERT_EQ(e.code, 0) << e.err;
  const std::string original = ReadFileText(run_dir + "/estimates.csv");
  EXPECT_GT(original.size(), 1000u);
  EXPECT_TRUE(ReadFileText(dir_ + "/est/estimates.csv") == original) << "estimate differs from the run's estimates";

  const Result p = Adt(dir_, "plot " + run_dir);
  ASSERT_EQ(p.code, 0) << p.err;
  std::size_t pngs = 0;
  for (const auto& f : fs::directory_iterator(run_dir + "/plots")) pngs += f.path().extension() == ".png";
  EXPECT_GE(pngs, 3u);

  std::string truth = ReadFileText(run_dir + "/truth.csv");
  const std::size_t row = truth.find('\n') + 1;
  const std::size_t cell = truth.find(',', row) + 1;
  truth.replace(cell, truth.find(',', cell) - cell, "nan");
  Write(run_dir + "/truth.csv", truth);
  const Result bad = Adt(dir_, "plot " + run_dir);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("truth.csv: epoch 0"), std::string::npos) << bad.err;
}

// SIGTERM or SIGINT sent to the sweep process alone (kill, a scheduler's stop; not the terminal's
// process-group signal): its running children stop within 15 s and no run directory looks complete.
// The runs are 2 h of figure-8 (~40 s of CPU each), so a sweep that waits for its runs misses the bound.
TEST_F(Integrity, SigtermOrSigintStopsTheSweepsRunsWithin15Seconds) {
  for (const int sig : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(sig == SIGTERM ? "SIGTERM" : "SIGINT");
    const fs::path out = fs::path(dir_) / ("out_" + std::to_string(sig));
    // Only estimates.csv is written (its temporary shows the runs are writing): with every stream
    // on, the sweep's free-space check wants ~5 GB for four 2 h runs and refuses on a full disk.
    Write(dir_ + "/long.yaml", "base: base.yaml\nseed: 9\nrepetitions: 4\n"
                               "set: {duration_sec: 7200, output: {write_gnss: false, write_truth: false}}\n"
                               "metrics: [truth.proposed.heading_deg.rms]\n");
    const std::string err_path = dir_ + "/sweep_" + std::to_string(sig) + ".err";
    const pid_t sweep = Spawn({"sweep", dir_ + "/long.yaml", "--out", out.string(), "-j", "2", "-q"}, err_path);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    int early_status = 0;
    pid_t early = 0;
    while (!SweepIsWriting(out, "estimates.csv") && std::chrono::steady_clock::now() < until) {
      // A sweep that ended before writing says why on stderr: fail with that, not after 120 s.
      if ((early = ::waitpid(sweep, &early_status, WNOHANG)) == sweep) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_NE(early, sweep) << "the sweep ended before writing (exit "
                            << (WIFEXITED(early_status) ? WEXITSTATUS(early_status) : -1) << ", signal "
                            << (WIFSIGNALED(early_status) ? WTERMSIG(early_status) : 0) << "): " << ReadFileText(err_path);
    ASSERT_TRUE(SweepIsWriting(out, "estimates.csv")) << "the sweep never started writing; its stderr: " << ReadFileText(err_path)
                                     << Describe(ProcessesMentioning(out.string()));
    const auto sent = std::chrono::steady_clock::now();
    ::kill(sweep, sig);
    int status = 0;
    pid_t done = 0;
    while ((done = ::waitpid(sweep, &status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() - sent < std::chrono::seconds(15)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // Children die within milliseconds of the sweep; a loaded machine can take longer to show it,
    // while a child that kept its 2 h run would still be there after seconds.
    const std::vector<int> left = WaitForNoProcesses(out.string(), 5.0);
    const double stop_sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    if (done == 0) {  // still running: end it (its children die with it) before failing
      ::kill(sweep, SIGKILL);
      ::waitpid(sweep, &status, 0);
    }
    ASSERT_EQ(done, sweep) << "the sweep still ran " << stop_sec << " s after the signal";
    EXPECT_EQ(left, std::vector<int>{}) << "run processes still alive after the sweep " << sweep << " exited"
                                        << Describe(left);
    EXPECT_LE(stop_sec, 15.0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << "an interrupted sweep exits 1";
    // Nothing looks complete: no run.json (a 2 h run cannot have finished), no temporary left.
    for (const auto& e : fs::recursive_directory_iterator(out / "runs")) {
      EXPECT_NE(e.path().filename(), "run.json") << e.path();
      EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    }
  }
}

TEST_F(Integrity, StdoutOnAFullDiskIsAnError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const Result r = Adt(dir_, "validate " + dir_ + "/base.yaml --print", "/dev/full");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("standard output"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace adt::bench

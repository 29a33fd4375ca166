// The ambiguity study discovers every fault scenario of its directory (here two fixtures of our
// own and a sweep file it must skip), runs each over the requested seeds through the bench's epoch
// loop, and reports mean [95 % interval] cells with n in study.json.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bench/study/study.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

const char* kFixture = R"(name: NAME
description: "DESCRIPTION"
seed: 41
duration_sec: 16
route: {kind: figure8, speed_mps: 2.78, figure8_lobe_radius_m: 20}
gnss:
  clas:
    environment: custom
    status: {float_episode_rate_per_hour: 0, acquire_single_sec: 0, ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  moving_base:
    status: {ttff_min_sec: 0, ttff_mean_extra_sec: 0}
  faults:
    scheduled:
      - {kind: wrong_fix_baseline, target: "PAIR", start_sec: 8, duration_sec: 4, cycles: 1}
)";

std::string Fixture(const std::string& name, const std::string& description, const std::string& pair) {
  std::string s = kFixture;
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"NAME", name}, {"DESCRIPTION", description}, {"PAIR", pair}}) {
    s.replace(s.find(from), from.size(), to);
  }
  return s;
}

TEST(StudyDiscovery, RunsEveryScenarioOfTheDirectoryOverTheSeeds) {
  const fs::path dir = fs::temp_directory_path() / ("adt_study_discovery_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "scenarios");
  std::ofstream(dir / "scenarios" / "my_fault_a.yaml") << Fixture("my_fault_a", "fixture fault on pair 3-4", "3-4");
  std::ofstream(dir / "scenarios" / "my_fault_b.yaml") << Fixture("my_fault_b", "fixture fault on pair 1-4", "1-4");
  std::ofstream(dir / "scenarios" / "sweep_x.yaml") << "base: my_fault_a.yaml\nrepetitions: 2\n";
  StudyArgs args;
  args.out_dir = (dir / "out").string();
  args.scenario_dir = (dir / "scenarios").string();
  args.quick = true;
  args.seeds = 2;
  ASSERT_EQ(CommandStudy(args, nullptr), 0);
  const std::string report = test::ReadFileText((dir / "out" / "report.md").string());
  const std::string json = test::ReadFileText((dir / "out" / "study.json").string());
  EXPECT_NE(report.find("### fixture fault on pair 3-4 (`my_fault_a`)"), std::string::npos) << report;
  EXPECT_NE(report.find("### fixture fault on pair 1-4 (`my_fault_b`)"), std::string::npos) << report;
  EXPECT_EQ(report.find("sweep_x"), std::string::npos);
  EXPECT_NE(report.find("2 of 2 seeds drew fault spans"), std::string::npos) << report;
  EXPECT_NE(report.find("Every case where a defence is worse than no defence"), std::string::npos);
  EXPECT_NE(report.find("Not run: no `clean.yaml`"), std::string::npos);
  EXPECT_NE(json.find("\"my_fault_a.faults.proposed_robust.detected_pct.n\": 2"), std::string::npos) << json;
  EXPECT_NE(json.find("\"my_fault_b.faults.proposed.heading_deg.max.ci95_lo\": "), std::string::npos) << json;
  EXPECT_FALSE(fs::exists(dir / "out" / "runs"));  // scratch runs removed
  fs::remove_all(dir);
}

}  // namespace
}  // namespace adt::bench

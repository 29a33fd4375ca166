#include "bench/scenario.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.h"

namespace adt::bench {
namespace {

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenarioText(text, "s.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* name : {"figure8", "static"}) {
    const std::string path = std::string(ADT_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
    const Scenario s = LoadScenarioFile(path);
    EXPECT_EQ(s.name, name);
  }
  const Scenario f8 = LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/figure8.yaml");
  EXPECT_EQ(f8.route.kind, sim::RouteKind::kFigure8);
  EXPECT_EQ(ResolveTableKind(f8), TableKind::kKinematic);
  const Scenario st = LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/static.yaml");
  EXPECT_EQ(ResolveTableKind(st), TableKind::kStatic);
}

// Each class of input error produces a message naming file, line, column and key path.
TEST(Scenario, ErrorClassesNameFileLineColumnAndKey) {
  EXPECT_EQ(ErrorOf("truck:\n  articulation:\n    limit_deg: 90\n"),
            "s.yaml:3:16: truck.articulation.limit_deg: must be in (0, 90), got 90");
  EXPECT_EQ(ErrorOf("duration_sec: 0\n"), "s.yaml:1:15: duration_sec: must be in (0, 86400], got 0");
  EXPECT_EQ(ErrorOf("duration_sec: .inf\n"), "s.yaml:1:15: duration_sec: expected a number, got '.inf'");
  EXPECT_EQ(ErrorOf("rout:\n  kind: circle\n"), "s.yaml:1:1: rout: unknown key (did you mean 'route'?)");
  EXPECT_EQ(ErrorOf("route:\n  kind: figure9\n").rfind("s.yaml:2:9: route.kind: unknown value 'figure9' (did you mean 'figure8'?)", 0), 0u)
      << ErrorOf("route:\n  kind: figure9\n");
  EXPECT_EQ(ErrorOf("route:\n  speed_mps: fast\n"), "s.yaml:2:14: route.speed_mps: expected a number, got 'fast'");
  EXPECT_EQ(ErrorOf("seed: -3\n"), "s.yaml:1:7: seed: expected a non-negative integer, got '-3'");
}

TEST(Scenario, NegativeSigmaIsRejectedWherever) {
  // Every sigma-like field must reject negative values: find them through the schema.
  const std::string schema = ScenarioSchemaMarkdown();
  std::istringstream rows(schema);
  std::string row;
  int checked = 0;
  while (std::getline(rows, row)) {
    if (row.rfind("| `", 0) != 0) continue;
    const std::string key = row.substr(3, row.find('`', 3) - 3);
    if (key.find("sigma") == std::string::npos || key.find("[]") != std::string::npos) continue;
    if (row.find("| number |") == std::string::npos) continue;
    const std::string error = ErrorOf("", {key + "=-1"});
    EXPECT_NE(error.find(key), std::string::npos) << key << ": " << error;
    ++checked;
  }
  EXPECT_GT(checked, 5);
}

TEST(Scenario, OverridesApplyByKeyPath) {
  const Scenario s = LoadScenarioText("route: {kind: circle}\n", "s.yaml", {"route.speed_mps=4.5", "seed=9"});
  EXPECT_EQ(s.route.kind, sim::RouteKind::kCircle);
  EXPECT_EQ(s.route.speed_mps, 4.5);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(ErrorOf("", {"route.sped_mps=1"}).rfind("override route.sped_mps", 0), std::string::npos);
  EXPECT_NE(ErrorOf("", {"route.sped_mps=1"}).find("did you mean 'speed_mps'"), std::string::npos);
  EXPECT_NE(ErrorOf("", {"no_equals_sign"}).find("must look like key.path=value"), std::string::npos);
}

TEST(Scenario, ResolvedScenarioReloadsToTheSameResolvedText) {
  const Scenario s = LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/figure8.yaml", {"seed=123"});
  const std::string resolved = ResolvedScenarioYaml(s);
  const Scenario r = LoadScenarioText(resolved, "resolved.yaml");
  EXPECT_EQ(r.seed, 123u);
  EXPECT_EQ(ResolvedScenarioYaml(r), resolved);
}

// scenarios/README.md embeds the generated key table; it must not drift from the code.
TEST(Scenario, ReadmeDocumentsEveryKey) {
  const std::string readme = ReadFile(std::string(ADT_SOURCE_DIR) + "/scenarios/README.md");
  EXPECT_NE(readme.find(ScenarioSchemaMarkdown()), std::string::npos)
      << "scenarios/README.md is out of date: regenerate the table with `adtbench schema`";
}

TEST(Scenario, ArbitraryOverrideTextNeverCrashes) {
  const std::vector<std::string> values = {"[", "]", "{a: 1}", "~", "", "1e400", "-0", "nan", "[1, [2]]", "\"x\""};
  const std::vector<std::string> keys = {"seed", "route.kind", "gnss", "truck.antennas.p_JA1_F_m",
                                         "estimator.methods", "route.waypoints", "output.table", "a.b.c"};
  for (const auto& k : keys) {
    for (const auto& v : values) {
      try {
        LoadScenarioText("", "s.yaml", {k + "=" + v});
      } catch (const InputError&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << k << "=" << v << ": " << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace adt::bench

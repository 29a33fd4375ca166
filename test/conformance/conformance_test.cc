// The sampled conformance matrix (the full one: conformance_matrix, docs/CONFORMANCE.md).
#include <gtest/gtest.h>

#include <set>

#include "test/conformance/conformance_cells.h"
#include "test/support/test_files.h"

namespace adt::conformance {
namespace {

class ConformanceCell : public ::testing::TestWithParam<Cell> {};

TEST_P(ConformanceCell, HoldsEveryInvariant) {
  const Cell& cell = GetParam();
  const CellResult r = RunCell(cell, test::FreshTempDir("conformance_" + cell.Name()));
  std::string failures;
  for (const auto& f : r.failures) failures += "\n  " + f;
  EXPECT_TRUE(r.ok()) << cell.Name() << ":" << failures;
  if (r.stopped) {
    EXPECT_EQ(ExpectationOf(cell), Expectation::kHoldOrStop) << r.run_error;
  }
  RecordProperty("wall_sec", std::to_string(r.wall_sec));
}

INSTANTIATE_TEST_SUITE_P(Sampled, ConformanceCell, ::testing::ValuesIn(SampledMatrix()),
                         [](const auto& info) { return info.param.Name(); });

TEST(SampledMatrix, CoversEveryLevelOfEveryFactor) {
  std::set<int> routes, terrains;
  std::set<double> rates, speeds;
  int figures = 0;
  for (const Cell& c : SampledMatrix()) {
    routes.insert(static_cast<int>(c.route));
    terrains.insert(static_cast<int>(c.terrain));
    rates.insert(c.rate_hz);
    if (c.route != RouteCase::kStatic180) speeds.insert(c.speed_mps);
    figures += c.figures ? 1 : 0;
  }
  EXPECT_EQ(routes.size(), 8u);
  EXPECT_EQ(terrains.size(), 5u);
  EXPECT_EQ(rates, (std::set<double>{1.0, 3.0, 20.0, 50.0}));
  EXPECT_EQ(speeds, (std::set<double>{0.3, 2.8, 12.0}));
  EXPECT_GE(figures, 5);
  // Every cell of the sample is a cell of the full matrix.
  std::set<std::string> full;
  for (const Cell& c : FullMatrix()) full.insert(c.Name());
  for (const Cell& c : SampledMatrix()) EXPECT_TRUE(full.count(c.Name())) << c.Name();
}

}  // namespace
}  // namespace adt::conformance

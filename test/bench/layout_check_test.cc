#include "bench/layout_check.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adt::bench {
namespace {

// Epochs of a truck at articulation phi (rad) with the layout's antennas, every pair fixed.
std::vector<GnssEpoch> Log(const AntennaLayout& layout, double phi, const std::array<int, 4>& label_of = {0, 1, 2, 3}) {
  std::array<Eigen::Vector3d, 4> p;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d q = layout.p_JA(i);
    if (AntennaLayout::OnFront(i)) q = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) * q;
    p[label_of[i]] = q;
  }
  std::vector<GnssEpoch> log(10);
  for (GnssEpoch& e : log) {
    for (int m = 0; m < kNumPairs; ++m) {
      e.moving_base[m].status = FixStatus::kFix;
      e.moving_base[m].b_W = p[kPairs[m].rover] - p[kPairs[m].base];
    }
  }
  return log;
}

TEST(LayoutCheck, MatchingTruckPassesAtAnyArticulationWithinTheLimit) {
  const AntennaLayout layout;
  for (double deg : {-55.0, -20.0, 0.0, 35.0, 59.0}) {
    const LayoutCheck c = CheckLayout(Log(layout, deg * M_PI / 180), layout, {});
    EXPECT_TRUE(c.ok) << deg << ": " << c.Message("log");
    EXPECT_EQ(c.pairs.size(), 6u);
  }
}

TEST(LayoutCheck, FrontLengthSixCentimetresOffIsAnErrorNamingPairAndLengths) {
  AntennaLayout truck;
  truck.p_JA2_F_m = {3.46, 0.0, 2.5};  // 2.86 m on the truck, 2.80 m in the layout
  const LayoutCheck c = CheckLayout(Log(truck, 0.0), AntennaLayout{}, {});
  ASSERT_FALSE(c.ok);
  const std::string msg = c.Message("gnss.csv");
  EXPECT_NE(msg.find("pair 1-2 measures 2.860 m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("the layout says 2.800 m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("the layout does not describe this truck"), std::string::npos) << msg;
  // 4 cm is within the 5 cm tolerance.
  truck.p_JA2_F_m = {3.44, 0.0, 2.5};
  EXPECT_TRUE(CheckLayout(Log(truck, 0.0), AntennaLayout{}, {}).ok);
}

TEST(LayoutCheck, SwappedFrontAntennasAreNamedAsTheLikelyCause) {
  const AntennaLayout layout;
  const LayoutCheck c = CheckLayout(Log(layout, 0.3, {1, 0, 2, 3}), layout, {});
  ASSERT_FALSE(c.ok);
  EXPECT_EQ(c.likely_cause, "antennas 1 and 2 look swapped (the lengths fit the layout with them exchanged)");
}

TEST(LayoutCheck, PairsWithTooFewFixesAreNotChecked) {
  const AntennaLayout layout;
  std::vector<GnssEpoch> log = Log(layout, 0.0, {0, 1, 3, 2});
  for (GnssEpoch& e : log)
    for (int m = 1; m < kNumPairs; ++m) e.moving_base[m].status = FixStatus::kFloat;
  const LayoutCheck c = CheckLayout(log, layout, {});
  EXPECT_TRUE(c.ok);
  ASSERT_EQ(c.pairs.size(), 1u);
  EXPECT_EQ(c.pairs[0].pair, 0);
}

}  // namespace
}  // namespace adt::bench

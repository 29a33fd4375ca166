// Wrong-fix geometry: the WLS offset recovers a baseline that explains the DD vector exactly,
// candidates are ranked by their weighted residual, the magnitude band picks in rank order, and
// a sky with fewer than 5 satellites gives no geometry.
#include "sim/gnss/wrong_fix_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"

namespace adt::gnss {
namespace {

std::vector<SatelliteLook> Sky() {
  std::vector<SatelliteLook> s;
  const double az[] = {10, 80, 150, 220, 300, 45, 260};
  const double el[] = {70, 35, 20, 50, 25, 15, 60};
  for (int k = 0; k < 7; ++k) s.push_back({k + 1, DegToRad(az[k]), DegToRad(el[k])});
  return s;
}

TEST(WrongFixGeometryTest, WlsRecoversABaselineChangeThatExplainsTheDdVector) {
  const DdGeometry g = BuildDdGeometry(Sky());
  ASSERT_TRUE(g.valid);
  EXPECT_EQ(g.G.rows(), 6);
  const Eigen::Vector3d b(0.12, -0.07, 0.3);
  EXPECT_LT((WlsOffset(g, g.G * b) - b).norm(), 1e-12);
  // Rows are differences of unit vectors against the highest satellite (70 deg).
  for (int r = 0; r < g.G.rows(); ++r) EXPECT_GT(g.w[r], 0.0);
}

TEST(WrongFixGeometryTest, CandidatesAreRankedByWeightedResidual) {
  const DdGeometry g = BuildDdGeometry(Sky());
  const double lambda = 0.1903;
  const auto ranked = RankWrongFixCandidates(g, lambda);
  // 6 rows: 12 single (+-1) and 4 * C(6, 2) = 60 double candidates.
  ASSERT_EQ(ranked.size(), 72u);
  for (std::size_t k = 0; k < ranked.size(); ++k) {
    const Eigen::VectorXd y = lambda * ranked[k].dn.cast<double>();
    const Eigen::VectorXd r = y - g.G * ranked[k].offset_W;
    EXPECT_NEAR(ranked[k].weighted_residual, r.dot(g.w.asDiagonal() * r), 1e-12);
    if (k > 0) {
      EXPECT_LE(ranked[k - 1].weighted_residual, ranked[k].weighted_residual);
    }
    // The WLS residual is orthogonal (in W) to the columns of G.
    EXPECT_LT((g.G.transpose() * g.w.asDiagonal() * r).norm(), 1e-12);
  }
}

TEST(WrongFixGeometryTest, PickHonoursTheMagnitudeBandInRankOrder) {
  const auto ranked = RankWrongFixCandidates(BuildDdGeometry(Sky()), 0.2442);
  const double lo = 0.3, hi = 1.0;
  std::vector<Eigen::Vector3d> in_band;
  for (const auto& c : ranked) {
    if (c.offset_W.norm() >= lo && c.offset_W.norm() <= hi) in_band.push_back(c.offset_W);
  }
  ASSERT_GE(in_band.size(), 2u);
  EXPECT_EQ(PickWrongFixOffset(ranked, lo, hi, 0), in_band[0]);
  EXPECT_EQ(PickWrongFixOffset(ranked, lo, hi, 1), in_band[1]);
  EXPECT_EQ(PickWrongFixOffset(ranked, 100.0, 200.0, 0), ranked.front().offset_W);  // none in band
}

TEST(WrongFixGeometryTest, FewerThanFiveSatellitesGiveNoGeometry) {
  auto sky = Sky();
  sky.resize(4);
  const DdGeometry g = BuildDdGeometry(sky);
  EXPECT_FALSE(g.valid);
  EXPECT_TRUE(RankWrongFixCandidates(g, 0.19).empty());
  EXPECT_EQ(PickWrongFixOffset({}, 0.0, 1.0, 0), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace adt::gnss

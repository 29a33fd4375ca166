// The simple sky: satellites only above the mask, about (1 - sin(mask)) / 2 of them on average
// (uniform orbit planes on the sphere), consistent look angles, slow smooth motion, determinism.
#include "sim/gnss/sky_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"

namespace adt::gnss {
namespace {

TEST(SkyModelTest, VisibleFractionMatchesTheMaskOnAverage) {
  SkyOptions o;
  o.num_satellites = 40;
  o.elevation_mask_deg = 15.0;
  SimpleSkyModel sky(o, 7);
  std::vector<SatelliteLook> looks;
  double sum = 0.0;
  int n = 0;
  // Over ten periods every satellite sweeps its whole circle; orbits are independent and
  // uniform, so the time-average visible count is N (1 - sin(mask)) / 2 up to the plane draws
  // (a satellite's visible fraction is the arc of its circle above the mask, in [0, 1/2]).
  for (double t = 0.0; t < 10 * o.period_sec; t += 600.0) {
    sky.Visible(t, &looks);
    for (const auto& l : looks) {
      EXPECT_GE(l.elevation_rad, DegToRad(o.elevation_mask_deg) - 1e-12);
      EXPECT_NEAR(l.los_W().norm(), 1.0, 1e-12);
      EXPECT_NEAR(l.los_W().z(), std::sin(l.elevation_rad), 1e-12);
    }
    sum += static_cast<double>(looks.size());
    ++n;
  }
  const double expected = o.num_satellites * (1.0 - std::sin(DegToRad(15.0))) / 2.0;
  // Per satellite the visible fraction has std <= 0.2 over random planes: 4 sigma of the mean.
  EXPECT_NEAR(sum / n, expected, 4.0 * 0.2 * std::sqrt(static_cast<double>(o.num_satellites)));
}

TEST(SkyModelTest, SatellitesMoveSlowlyAndDeterministically) {
  SkyOptions o;
  SimpleSkyModel a(o, 3), b(o, 3), c(o, 4);
  std::vector<SatelliteLook> la, lb, lc, later;
  a.Visible(1000.0, &la);
  b.Visible(1000.0, &lb);
  c.Visible(1000.0, &lc);
  ASSERT_FALSE(la.empty());
  ASSERT_EQ(la.size(), lb.size());
  for (std::size_t k = 0; k < la.size(); ++k) EXPECT_EQ(la[k].azimuth_rad, lb[k].azimuth_rad);
  bool differs = la.size() != lc.size();
  for (std::size_t k = 0; k < std::min(la.size(), lc.size()) && !differs; ++k) differs = la[k].id != lc[k].id;
  EXPECT_TRUE(differs || la[0].azimuth_rad != lc[0].azimuth_rad);
  // In one second a satellite moves by at most 2 pi / period on the sky sphere.
  a.Visible(1001.0, &later);
  const double max_rad = 2.0 * kPi / o.period_sec * 1.0 + 1e-12;
  for (const auto& l : la) {
    for (const auto& m : later) {
      if (m.id == l.id) {
        EXPECT_LE(std::acos(std::min(1.0, l.los_W().dot(m.los_W()))), max_rad);
      }
    }
  }
}

}  // namespace
}  // namespace adt::gnss

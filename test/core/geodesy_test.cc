#include "core/geodesy.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adt {
namespace {

TEST(Geodesy, EquatorPrimeMeridianIsTheSemiMajorAxisAndRoundTrips) {
  const Eigen::Vector3d r = GeodeticToEcef({0.0, 0.0, 0.0});
  EXPECT_NEAR(r.x(), 6378137.0, 1e-6);
  EXPECT_NEAR(r.y(), 0.0, 1e-6);
  const GeodeticPoint g{35.123456789, 137.987654321, 123.456};
  const GeodeticPoint back = EcefToGeodetic(GeodeticToEcef(g));
  EXPECT_NEAR(back.lat_deg, g.lat_deg, 1e-11);
  EXPECT_NEAR(back.lon_deg, g.lon_deg, 1e-11);
  EXPECT_NEAR(back.h_m, g.h_m, 1e-6);
}

TEST(Geodesy, LocalFrameAxesAreEastNorthUp) {
  const GeodeticPoint o{35.0, 137.0, 50.0};
  const LocalFrame W(o);
  EXPECT_LT(W.FromGeodetic(o).norm(), 1e-6);
  // 1e-5 deg north is 1.109 m on the WGS84 meridian at 35 deg (M = 6.3568e6 m): north only.
  const Eigen::Vector3d n = W.FromGeodetic({35.00001, 137.0, 50.0});
  EXPECT_NEAR(n.y(), 1.10940, 2e-4);
  EXPECT_NEAR(n.x(), 0.0, 1e-6);
  const Eigen::Vector3d e = W.FromGeodetic({35.0, 137.00001, 50.0});
  EXPECT_GT(e.x(), 0.9);  // east: N cos(lat) * 1e-5 deg = 0.9129 m
  EXPECT_NEAR(e.x(), 0.91290, 2e-4);
  EXPECT_NEAR(W.FromGeodetic({35.0, 137.0, 60.0}).z(), 10.0, 1e-6);
}

TEST(Geodesy, BaselineRotationFromADistantBaseIsTheAngleBetweenTheVerticals) {
  const LocalFrame W({35.0, 137.0, 50.0});
  // A base 1 km east: its up axis is tilted east by 1000 / N(35 deg)cos... ~ 1.568e-4 rad about north.
  const GeodeticPoint base{35.0, 137.0 + 1000.0 / (6385.0e3 * std::cos(35.0 * M_PI / 180)) * 180 / M_PI, 50.0};
  const Eigen::Vector3d up_W = W.RotationFrom(base) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(up_W.x(), 1000.0 / 6385.0e3, 3e-6);
  EXPECT_NEAR((W.RotationFrom(base) * W.RotationFrom(base).transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((W.RotationFrom(W.origin()) - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

TEST(Geodesy, GpsWeekAndLeapSeconds) {
  // 2024-02-04 (a Sunday) began GPS week 2300.
  EXPECT_DOUBLE_EQ(SecondsSinceGpsEpoch(2024, 2, 4, 0, 0, 0.0), 2300 * kSecondsPerWeek);
  int week = 0;
  double tow = 0.0;
  WeekTowFromGpst(GpstFromWeekTow(2300, 475204.2), &week, &tow);
  EXPECT_EQ(week, 2300);
  EXPECT_NEAR(tow, 475204.2, 5e-7);  // a double of ~1.4e9 s resolves 2.4e-7 s
  EXPECT_EQ(LeapSecondsAtUtc(SecondsSinceGpsEpoch(2024, 2, 9, 12, 0, 0)), 18);
  EXPECT_EQ(LeapSecondsAtUtc(SecondsSinceGpsEpoch(2016, 12, 31, 23, 59, 59)), 17);
  EXPECT_EQ(LeapSecondsAtUtc(SecondsSinceGpsEpoch(2017, 1, 1, 0, 0, 0)), 18);
  EXPECT_EQ(LeapSecondsAtUtc(SecondsSinceGpsEpoch(1980, 1, 6, 0, 0, 0)), 0);
  EXPECT_DOUBLE_EQ(GpstFromUtc(100.0), 100.0);
}

}  // namespace
}  // namespace adt

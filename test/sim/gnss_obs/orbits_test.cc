#include "sim/gnss_obs/orbits.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adt::gnss_obs {
namespace {

constexpr double kDeg = kPi / 180.0;

TEST(Geodesy, EcefRoundTripAndEnuAxes) {
  const Geodetic g{35.0 * kDeg, 137.0 * kDeg, 50.0};
  const Eigen::Vector3d r = GeodeticToEcef(g);
  const Geodetic back = EcefToGeodetic(r);
  EXPECT_NEAR(back.lat_rad, g.lat_rad, 1e-11);
  EXPECT_NEAR(back.lon_rad, g.lon_rad, 1e-12);
  EXPECT_NEAR(back.h_m, g.h_m, 1e-4);
  // Up is the ellipsoid normal: moving 10 m along it changes only the height.
  const Eigen::Matrix3d R = EnuToEcefRotation(g);
  const Geodetic up = EcefToGeodetic(r + 10.0 * R.col(2));
  EXPECT_NEAR(up.h_m, 60.0, 1e-4);
  EXPECT_NEAR(up.lat_rad, g.lat_rad, 1e-11);
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
}

TEST(GpsTime, CalendarRoundTripAndKnownDate) {
  // GPS week 2300 starts on Sunday 2024-02-04.
  const Calendar c = ToCalendar(GpsTime{2300, 0.0});
  EXPECT_EQ(c.year, 2024);
  EXPECT_EQ(c.month, 2);
  EXPECT_EQ(c.day, 4);
  const GpsTime t{2300, 475200.5};
  const GpsTime back = FromCalendar(ToCalendar(t));
  EXPECT_EQ(back.week, 2300);
  EXPECT_NEAR(back.tow_sec, 475200.5, 1e-9);
  const double dt = GpsTime{2300, 604799.0}.Plus(2.0).Minus(GpsTime{2301, 1.0});
  EXPECT_NEAR(dt, 0.0, 1e-12);
}

TEST(Ephemeris, CircularOrbitHasKeplerRadiusAndPeriod) {
  Ephemeris e;
  e.sat = {GnssSystem::kGps, 1};
  e.week = 2300;
  e.sqrt_a = std::sqrt(26559.7e3);
  e.i0 = 55.0 * kDeg;
  const double a = e.sqrt_a * e.sqrt_a;
  const double period = 2.0 * kPi * std::sqrt(a * a * a / kMuGps);
  for (double dt : {0.0, 1000.0, 20000.0}) {
    const SatState s = SatPositionClock(e, GpsTime{2300, dt});
    EXPECT_NEAR(s.r_ecef.norm(), a, 1e-3);
  }
  // After one period the inertial position repeats: ECEF has rotated by omega_e * period about z.
  const Eigen::Vector3d r0 = SatPositionClock(e, GpsTime{2300, 0.0}).r_ecef;
  const Eigen::Vector3d r1 = SatPositionClock(e, GpsTime{2300, period}).r_ecef;
  const double ang = kOmegaEarth * period;
  const Eigen::Vector3d r1_inertial(std::cos(ang) * r1.x() - std::sin(ang) * r1.y(),
                                    std::sin(ang) * r1.x() + std::cos(ang) * r1.y(), r1.z());
  EXPECT_NEAR((r1_inertial - r0).norm(), 0.0, 1e-3);
}

TEST(Ephemeris, RelativisticClockTermMatchesClosedForm) {
  Ephemeris e;
  e.sat = {GnssSystem::kGalileo, 3};
  e.week = 2300;
  e.sqrt_a = std::sqrt(29600.318e3);
  e.e = 0.01;
  e.m0 = kPi / 2.0;  // E ~ M + e at t = toe
  e.af0 = 1e-4;
  const SatState s = SatPositionClock(e, GpsTime{2300, 0.0});
  double E = e.m0;
  for (int i = 0; i < 30; ++i) E = e.m0 + e.e * std::sin(E);
  const double rel = -2.0 * std::sqrt(kMuGal) * e.sqrt_a * e.e * std::sin(E) / (kSpeedOfLight * kSpeedOfLight);
  EXPECT_NEAR(s.clock_sec, 1e-4 + rel, 1e-15);
  EXPECT_LT(rel, -1e-8);  // ~ -23 ns for e = 0.01: not negligible (7 m)
}

TEST(Constellation, DefaultGivesEightToTenGpsAndSevenToNineGalileoAboveFifteenDegrees) {
  const GpsTime t{2300, 475200.0};
  const Constellation c = MakeConstellation(ConstellationOptions{}, t.Plus(-600.0), 1);
  ASSERT_EQ(c.ephemerides.size(), 30u + 24u);
  const Geodetic site{35.0 * kDeg, 137.0 * kDeg, 50.0};
  const Eigen::Vector3d r = GeodeticToEcef(site);
  for (double dt : {0.0, 150.0, 300.0}) {
    int n[2] = {0, 0};
    for (const Ephemeris& e : c.ephemerides) {
      const SatState s = SatPositionClock(e, t.Plus(dt));
      double az, el;
      AzimuthElevation(site, s.r_ecef - r, &az, &el);
      if (el > 15.0 * kDeg) ++n[static_cast<int>(e.sat.system)];
    }
    EXPECT_GE(n[0], 8) << dt;
    EXPECT_LE(n[0], 10) << dt;
    EXPECT_GE(n[1], 7) << dt;
    EXPECT_LE(n[1], 9) << dt;
  }
}

TEST(Constellation, ValuesArePrintable) {
  const Constellation c = MakeConstellation(ConstellationOptions{}, GpsTime{2300, 474600.0}, 7);
  for (const Ephemeris& e : c.ephemerides) {
    EXPECT_EQ(e.sqrt_a, RoundToRinex(e.sqrt_a));
    EXPECT_EQ(e.m0, RoundToRinex(e.m0));
    EXPECT_EQ(e.af0, RoundToRinex(e.af0));
  }
}

TEST(Atmosphere, ZenithDelaysHaveTextbookSize) {
  const Geodetic g{35.0 * kDeg, 137.0 * kDeg, 0.0};
  const double tropo = SaastamoinenDelayM(g, kPi / 2.0);
  EXPECT_GT(tropo, 2.3);  // ~2.3 m dry + ~0.1-0.2 m wet at sea level
  EXPECT_LT(tropo, 2.7);
  EXPECT_NEAR(SaastamoinenDelayM(g, 30.0 * kDeg) / tropo, 2.0, 0.01);  // 1 / sin(30 deg)
  const std::array<double, 8> ion = {0.1118e-07, -0.7451e-08, -0.5961e-07, 0.1192e-06,
                                     0.1167e+06, -0.2294e+06, -0.1311e+06, 0.1049e+07};
  // The 5 ns night floor (1.5 m) at zenith, more at low elevation (obliquity factor ~3 at 5 deg).
  const GpsTime t{2300, 475200.0};
  const double zenith = KlobucharDelayM(t, g, 0.0, kPi / 2.0, ion);
  EXPECT_GE(zenith, 1.49);
  EXPECT_LT(zenith, 20.0);
  EXPECT_GT(KlobucharDelayM(t, g, 0.0, 5.0 * kDeg, ion), 2.5 * zenith);
}

}  // namespace
}  // namespace adt::gnss_obs

#include "core/geodesy.h"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <array>
#include <cmath>
#include <vector>

namespace adt {

namespace {

const GeographicLib::Geocentric& Wgs84() { return GeographicLib::Geocentric::WGS84(); }

long DaysFromCivil(int y, int m, int d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  return era * 146097 + yoe * 365 + yoe / 4 - yoe / 100 + doy - 719468;
}

}  // namespace

Eigen::Vector3d GeodeticToEcef(const GeodeticPoint& g) {
  Eigen::Vector3d r;
  Wgs84().Forward(g.lat_deg, g.lon_deg, g.h_m, r.x(), r.y(), r.z());
  return r;
}

GeodeticPoint EcefToGeodetic(const Eigen::Vector3d& r) {
  GeodeticPoint g;
  Wgs84().Reverse(r.x(), r.y(), r.z(), g.lat_deg, g.lon_deg, g.h_m);
  return g;
}

Eigen::Matrix3d EnuToEcefRotation(const GeodeticPoint& g) {
  // GeographicLib's rotation matrix (row-major) maps local ENU to ECEF.
  std::vector<double> m(9);
  double x, y, z;
  Wgs84().Forward(g.lat_deg, g.lon_deg, g.h_m, x, y, z, m);
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = m[3 * i + j];
  return R;
}

LocalFrame::LocalFrame(const GeodeticPoint& origin)
    : origin_(origin), r0_ecef_(GeodeticToEcef(origin)), R_WEcef_(EnuToEcefRotation(origin).transpose()) {}

Eigen::Vector3d LocalFrame::FromEcef(const Eigen::Vector3d& r_ecef) const { return R_WEcef_ * (r_ecef - r0_ecef_); }

Eigen::Matrix3d LocalFrame::RotationFrom(const GeodeticPoint& at) const { return R_WEcef_ * EnuToEcefRotation(at); }

double GpstFromWeekTow(int week, double tow_sec) { return week * kSecondsPerWeek + tow_sec; }

void WeekTowFromGpst(double gpst_sec, int* week, double* tow_sec) {
  const double w = std::floor(gpst_sec / kSecondsPerWeek);
  *week = static_cast<int>(w);
  *tow_sec = gpst_sec - w * kSecondsPerWeek;
}

double SecondsSinceGpsEpoch(int year, int month, int day, int hour, int minute, double second) {
  const long days = DaysFromCivil(year, month, day) - DaysFromCivil(1980, 1, 6);
  return static_cast<double>(days) * 86400.0 + hour * 3600.0 + minute * 60.0 + second;
}

int LeapSecondsAtUtc(double utc) {
  // UTC dates from which GPST - UTC took each value (IERS Bulletin C; none announced after 2017).
  struct Step { int y, m, d, leap; };
  static constexpr std::array<Step, 18> kSteps = {{{1981, 7, 1, 1}, {1982, 7, 1, 2}, {1983, 7, 1, 3}, {1985, 7, 1, 4},
                                                   {1988, 1, 1, 5}, {1990, 1, 1, 6}, {1991, 1, 1, 7}, {1992, 7, 1, 8},
                                                   {1993, 7, 1, 9}, {1994, 7, 1, 10}, {1996, 1, 1, 11}, {1997, 7, 1, 12},
                                                   {1999, 1, 1, 13}, {2006, 1, 1, 14}, {2009, 1, 1, 15}, {2012, 7, 1, 16},
                                                   {2015, 7, 1, 17}, {2017, 1, 1, 18}}};
  int leap = 0;
  for (const Step& s : kSteps) {
    if (utc >= SecondsSinceGpsEpoch(s.y, s.m, s.d, 0, 0, 0.0)) leap = s.leap;
  }
  return leap;
}

double GpstFromUtc(double utc) { return utc + LeapSecondsAtUtc(utc); }

}  // namespace adt

// WGS84 geodesy (GeographicLib) and GPS time for importing receiver logs.
//
// Frames: ECEF (WGS84), geodetic (lat/lon in degrees, ellipsoidal height in m), and local ENU at a
// point (x east, y north, z up). The bench's W is the local ENU frame at an origin; an RTKLIB
// moving-base baseline is printed in the *base antenna's* local ENU frame, which differs from W's
// by the angle the base is away from the origin (1.6e-4 rad per km: 1.6 mm on a 10 m baseline).
//
// Time: GPST as seconds since the GPS epoch 1980-01-06 00:00:00 (no leap seconds). UTC inputs
// (NMEA) are converted with the leap-second table below: GPST = UTC + leap seconds.
//
//   LocalFrame W(GeodeticPoint{35.0, 137.0, 50.0});
//   Eigen::Vector3d p_W = W.FromGeodetic({lat, lon, h});
//   Eigen::Vector3d b_W = W.RotationFrom(base_geodetic) * b_enu_base;
//   double t = GpstFromWeekTow(2300, 475204.2);
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

namespace adt {

struct GeodeticPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double h_m = 0.0;  // ellipsoidal height
};

Eigen::Vector3d GeodeticToEcef(const GeodeticPoint& g);
GeodeticPoint EcefToGeodetic(const Eigen::Vector3d& r_ecef);
// Columns: east, north, up unit vectors of the local frame at g, in ECEF (v_ecef = R v_enu).
Eigen::Matrix3d EnuToEcefRotation(const GeodeticPoint& g);

// Local ENU frame at an origin (the bench's W).
class LocalFrame {
 public:
  explicit LocalFrame(const GeodeticPoint& origin);
  const GeodeticPoint& origin() const { return origin_; }
  Eigen::Vector3d FromEcef(const Eigen::Vector3d& r_ecef) const;
  Eigen::Vector3d FromGeodetic(const GeodeticPoint& g) const { return FromEcef(GeodeticToEcef(g)); }
  // Rotation of a vector from the local ENU frame at `at` to this frame: v_W = R v_enu(at).
  Eigen::Matrix3d RotationFrom(const GeodeticPoint& at) const;
  // Rotation of a vector from ECEF to this frame.
  const Eigen::Matrix3d& R_WEcef() const { return R_WEcef_; }

 private:
  GeodeticPoint origin_;
  Eigen::Vector3d r0_ecef_;
  Eigen::Matrix3d R_WEcef_;
};

// --- GPS time ---
inline constexpr double kSecondsPerWeek = 604800.0;
double GpstFromWeekTow(int week, double tow_sec);
void WeekTowFromGpst(double gpst_sec, int* week, double* tow_sec);
// Seconds since 1980-01-06 00:00:00 of a calendar date and time of day in the same scale.
double SecondsSinceGpsEpoch(int year, int month, int day, int hour, int minute, double second);
// GPST - UTC (s) at a UTC instant given as seconds since 1980-01-06 in UTC (18 s since 2017).
int LeapSecondsAtUtc(double utc_sec_since_gps_epoch);
double GpstFromUtc(double utc_sec_since_gps_epoch);

}  // namespace adt

// Orbits, clocks and atmosphere of the observation-level emulator: the geodesy (WGS84 ECEF,
// geodetic, local ENU), GPS time and its calendar, broadcast ephemerides of GPS and Galileo
// (Kepler elements + harmonic corrections + polynomial and relativistic clock, IS-GPS-200 /
// Galileo OS SIS ICD) with the constants RTKLIB uses, a synthetic Walker constellation drawn from
// the scenario, and the Klobuchar and Saastamoinen models RTKLIB applies with
// `pos1-ionoopt=brdc` / `pos1-tropopt=saas`. Computing them the same way is what lets RTKLIB's
// single point land on the true antenna when the observations carry no noise.
//
//   Constellation sky = MakeConstellation(options.constellation, options.time, seed);
//   SatState s = SatPositionClock(sky.ephemerides[0], GpsTime{week, tow_sec});
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/fields.h"

namespace adt::gnss_obs {

// Constants as RTKLIB 2.4.3 defines them (rtklib.h), so both sides compute the same orbits.
inline constexpr double kSpeedOfLight = 299792458.0;  // m/s
inline constexpr double kMuGps = 3.9860050e14;        // m^3/s^2, IS-GPS-200
inline constexpr double kMuGal = 3.986004418e14;      // m^3/s^2, Galileo ICD
inline constexpr double kOmegaEarth = 7.2921151467e-5;  // rad/s
inline constexpr double kWgs84A = 6378137.0;
inline constexpr double kWgs84F = 1.0 / 298.257223563;
inline constexpr double kFreqL1 = 1.57542e9;   // GPS L1 / Galileo E1, Hz
inline constexpr double kFreqL2 = 1.22760e9;   // GPS L2, Hz
inline constexpr double kFreqE5b = 1.20714e9;  // Galileo E5b, Hz
inline constexpr double kPi = 3.1415926535897932;
inline constexpr double kSecondsPerWeek = 604800.0;

enum class GnssSystem : std::uint8_t { kGps = 0, kGalileo = 1 };
// 'G' or 'E'.
char SystemLetter(GnssSystem system);

struct SatId {
  GnssSystem system = GnssSystem::kGps;
  int prn = 1;
  std::string Name() const;  // "G05", "E12"
  bool operator==(const SatId&) const = default;
};

// Carrier frequency of slot f (0 = L1/E1, 1 = L2C/E5b).
double CarrierHz(GnssSystem system, int f);
inline double WavelengthM(GnssSystem system, int f) { return kSpeedOfLight / CarrierHz(system, f); }

// --- Geodesy (WGS84) ---
struct Geodetic {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double h_m = 0.0;  // ellipsoidal height
};
Eigen::Vector3d GeodeticToEcef(const Geodetic& g);
Geodetic EcefToGeodetic(const Eigen::Vector3d& r_ecef);
// Columns are east, north, up of the local frame at g, in ECEF: v_ecef = R * v_enu.
Eigen::Matrix3d EnuToEcefRotation(const Geodetic& g);
// Azimuth (from north, clockwise) and elevation of the direction u_ecef seen from g, rad.
void AzimuthElevation(const Geodetic& g, const Eigen::Vector3d& u_ecef, double* az_rad, double* el_rad);

// --- Time (GPST, no leap seconds) ---
struct GpsTime {
  int week = 0;
  double tow_sec = 0.0;
  GpsTime Plus(double dt_sec) const;
  double Minus(const GpsTime& other) const { return (week - other.week) * kSecondsPerWeek + (tow_sec - other.tow_sec); }
};
struct Calendar {
  int year = 1980, month = 1, day = 6, hour = 0, minute = 0;
  double second = 0.0;
};
Calendar ToCalendar(const GpsTime& t);
// Throws adt::InputError if the date is before the GPS epoch.
GpsTime FromCalendar(const Calendar& c);

// --- Broadcast ephemeris (the fields of a RINEX 3 NAV record) ---
struct Ephemeris {
  SatId sat;
  int week = 0;          // GPS week of toe (Galileo: the same continuous week count)
  double toe_sec = 0.0;  // time of ephemeris, seconds of week
  double toc_sec = 0.0;  // time of clock, seconds of week (same week as toe)
  double sqrt_a = 0.0, e = 0.0, i0 = 0.0, omega0 = 0.0, omega = 0.0, m0 = 0.0;
  double delta_n = 0.0, omega_dot = 0.0, idot = 0.0;
  double crc = 0.0, crs = 0.0, cuc = 0.0, cus = 0.0, cic = 0.0, cis = 0.0;
  double af0 = 0.0, af1 = 0.0, af2 = 0.0;
  double tgd = 0.0;      // GPS TGD / Galileo BGD E5a/E1 (written 0: RTKLIB would apply it)
  double bgd_e5b = 0.0;  // Galileo BGD E5b/E1
  int iode = 0;
  int iodc = 0;
  int health = 0;
  double accuracy_m = 2.0;
  // GPS: codes on L2 (1 = P, 2 = C/A); Galileo: data sources (517 = I/NAV E1-B + E5b, clock for
  // E5b/E1: RTKLIB 2.4.3 ignores Galileo ephemerides without bit 9).
  int codes = 0;
  double transmit_tow_sec = 0.0;
  double fit_hours = 4.0;
};

struct SatState {
  Eigen::Vector3d r_ecef = Eigen::Vector3d::Zero();  // m, ECEF at the given (transmit) time
  double clock_sec = 0.0;  // satellite clock offset incl. relativistic term, s
  double clock_drift = 0.0;  // s/s (af1 + 2 af2 dt; the relativistic rate is left out)
};
// Position and clock at GPST t (IS-GPS-200 20.3.3.4.3 / Galileo ICD 5.1.1, RTKLIB's eph2pos).
SatState SatPositionClock(const Ephemeris& eph, const GpsTime& t);

// --- Synthetic constellation ---
struct ConstellationOptions {
  int gps_planes = 6;
  int gps_per_plane = 5;
  double gps_inclination_deg = 55.0;
  double gps_raan0_deg = 0.0;     // right ascension of plane A at toe
  int gal_planes = 3;
  int gal_per_plane = 8;
  double gal_inclination_deg = 56.0;
  double gal_raan0_deg = 0.0;
  int walker_phasing = 1;         // Walker f: plane j is shifted by j*f*360/N in latitude
  double max_eccentricity = 0.012;

  template <class V>
  void VisitFields(V& v) {
    v("gps_planes", gps_planes, Field("-", "GPS orbital planes (0 = no GPS)").Range(0, 12));
    v("gps_per_plane", gps_per_plane, Field("-", "GPS satellites per plane (PRNs 1..planes*per_plane <= 32)").Range(0, 32));
    v("gps_inclination_deg", gps_inclination_deg, Field("deg", "GPS inclination").Range(0.0, 90.0));
    v("gps_raan0_deg", gps_raan0_deg, Field("deg", "GPS first plane's right ascension parameter (Omega0)"));
    v("gal_planes", gal_planes, Field("-", "Galileo orbital planes (0 = no Galileo)").Range(0, 12));
    v("gal_per_plane", gal_per_plane, Field("-", "Galileo satellites per plane (PRNs <= 36)").Range(0, 36));
    v("gal_inclination_deg", gal_inclination_deg, Field("deg", "Galileo inclination").Range(0.0, 90.0));
    v("gal_raan0_deg", gal_raan0_deg, Field("deg", "Galileo first plane's right ascension parameter"));
    v("walker_phasing", walker_phasing, Field("-", "Walker phasing factor f").Range(0, 36));
    v("max_eccentricity", max_eccentricity, Field("-", "eccentricities are drawn in [0.0005, this]").Range(0.001, 0.05));
  }
  bool IsValid(std::string* why) const;
};

struct Constellation {
  std::vector<Ephemeris> ephemerides;  // one per satellite, GPS then Galileo, by PRN
  std::array<double, 8> klobuchar = {};  // GPS alpha0..3, beta0..3 (the NAV header's GPSA/GPSB)
};

// A Walker constellation whose ephemerides have toe = toe (drawn from `seed` per satellite:
// eccentricity, argument of perigee, harmonic terms, clock). Every value is rounded to what a
// RINEX NAV file prints (12 decimal digits), so the file and the emulator agree exactly.
Constellation MakeConstellation(const ConstellationOptions& options, const GpsTime& toe, std::uint64_t seed);

// A number rounded to RINEX's D19.12 precision (what the NAV writer prints and RTKLIB reads).
double RoundToRinex(double value);

// --- Atmosphere (shared by every antenna; the models RTKLIB applies) ---
// Klobuchar L1 delay (m), IS-GPS-200 20.3.3.5.2.5; same algorithm as RTKLIB's ionmodel.
double KlobucharDelayM(const GpsTime& t, const Geodetic& g, double az_rad, double el_rad,
                       const std::array<double, 8>& alpha_beta);
// Saastamoinen total delay (m) with the standard atmosphere and relative humidity 0.7 (RTKLIB's
// tropmodel as used by its single point and relative positioning).
double SaastamoinenDelayM(const Geodetic& g, double el_rad, double humidity = 0.7);

}  // namespace adt::gnss_obs

#include "sim/gnss_obs/orbits.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"
#include "core/geodesy.h"
#include "core/rng.h"

namespace adt::gnss_obs {

char SystemLetter(GnssSystem system) { return system == GnssSystem::kGps ? 'G' : 'E'; }

std::string SatId::Name() const {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%c%02d", SystemLetter(system), prn % 100);
  return buf;
}

double CarrierHz(GnssSystem system, int f) {
  if (f == 0) return kFreqL1;
  return system == GnssSystem::kGps ? kFreqL2 : kFreqE5b;
}

// WGS84 conversions are core's (GeographicLib); this module keeps radians.
namespace {
GeodeticPoint Degrees(const Geodetic& g) { return {g.lat_rad * 180.0 / kPi, g.lon_rad * 180.0 / kPi, g.h_m}; }
}  // namespace

Eigen::Vector3d GeodeticToEcef(const Geodetic& g) { return adt::GeodeticToEcef(Degrees(g)); }

Geodetic EcefToGeodetic(const Eigen::Vector3d& r) {
  const GeodeticPoint p = adt::EcefToGeodetic(r);
  return {p.lat_deg * kPi / 180.0, p.lon_deg * kPi / 180.0, p.h_m};
}

Eigen::Matrix3d EnuToEcefRotation(const Geodetic& g) { return adt::EnuToEcefRotation(Degrees(g)); }

void AzimuthElevation(const Geodetic& g, const Eigen::Vector3d& u_ecef, double* az_rad, double* el_rad) {
  const Eigen::Vector3d enu = EnuToEcefRotation(g).transpose() * u_ecef.normalized();
  double az = std::atan2(enu.x(), enu.y());
  if (az < 0.0) az += 2.0 * kPi;
  *az_rad = az;
  *el_rad = std::asin(std::clamp(enu.z(), -1.0, 1.0));
}

GpsTime GpsTime::Plus(double dt_sec) const {
  GpsTime t{week, tow_sec + dt_sec};
  const double weeks = std::floor(t.tow_sec / kSecondsPerWeek);
  t.week += static_cast<int>(weeks);
  t.tow_sec -= weeks * kSecondsPerWeek;
  return t;
}

namespace {

// Days since 1970-01-01 of a proleptic Gregorian date (Howard Hinnant's algorithm).
long DaysFromCivil(int y, int m, int d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

void CivilFromDays(long z, int* y, int* m, int* d) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const long doe = z - era * 146097;
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long mp = (5 * doy + 2) / 153;
  *d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  *m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  *y = static_cast<int>(yoe + era * 400 + (*m <= 2));
}

const long kGpsEpochDays = DaysFromCivil(1980, 1, 6);

}  // namespace

Calendar ToCalendar(const GpsTime& t) {
  const double sec_of_week = t.tow_sec;
  long day = static_cast<long>(std::floor(sec_of_week / 86400.0));
  double sod = sec_of_week - day * 86400.0;
  day += kGpsEpochDays + 7L * t.week;
  Calendar c;
  CivilFromDays(day, &c.year, &c.month, &c.day);
  c.hour = static_cast<int>(sod / 3600.0);
  sod -= c.hour * 3600.0;
  c.minute = static_cast<int>(sod / 60.0);
  c.second = sod - c.minute * 60.0;
  if (c.second < 0.0) c.second = 0.0;
  return c;
}

GpsTime FromCalendar(const Calendar& c) {
  const long days = DaysFromCivil(c.year, c.month, c.day) - kGpsEpochDays;
  if (days < 0) throw InputError("date before the GPS epoch (1980-01-06)");
  GpsTime t;
  t.week = static_cast<int>(days / 7);
  t.tow_sec = (days % 7) * 86400.0 + c.hour * 3600.0 + c.minute * 60.0 + c.second;
  return t;
}

SatState SatPositionClock(const Ephemeris& eph, const GpsTime& t) {
  const double mu = eph.sat.system == GnssSystem::kGalileo ? kMuGal : kMuGps;
  const double tk = t.Minus(GpsTime{eph.week, eph.toe_sec});
  const double a = eph.sqrt_a * eph.sqrt_a;
  const double n = std::sqrt(mu / (a * a * a)) + eph.delta_n;
  const double m = eph.m0 + n * tk;
  double e_anom = m, e_prev = 0.0;
  for (int i = 0; i < 30 && std::fabs(e_anom - e_prev) > 1e-13; ++i) {
    e_prev = e_anom;
    e_anom -= (e_anom - eph.e * std::sin(e_anom) - m) / (1.0 - eph.e * std::cos(e_anom));
  }
  const double sin_e = std::sin(e_anom), cos_e = std::cos(e_anom);
  double u = std::atan2(std::sqrt(1.0 - eph.e * eph.e) * sin_e, cos_e - eph.e) + eph.omega;
  double r = a * (1.0 - eph.e * cos_e);
  double inc = eph.i0 + eph.idot * tk;
  const double sin2u = std::sin(2.0 * u), cos2u = std::cos(2.0 * u);
  u += eph.cus * sin2u + eph.cuc * cos2u;
  r += eph.crs * sin2u + eph.crc * cos2u;
  inc += eph.cis * sin2u + eph.cic * cos2u;
  const double x = r * std::cos(u), y = r * std::sin(u), cos_i = std::cos(inc);
  const double node = eph.omega0 + (eph.omega_dot - kOmegaEarth) * tk - kOmegaEarth * eph.toe_sec;
  const double sin_o = std::sin(node), cos_o = std::cos(node);
  SatState s;
  s.r_ecef << x * cos_o - y * cos_i * sin_o, x * sin_o + y * cos_i * cos_o, y * std::sin(inc);
  const double tc = t.Minus(GpsTime{eph.week, eph.toc_sec});
  s.clock_sec = eph.af0 + eph.af1 * tc + eph.af2 * tc * tc -
                2.0 * std::sqrt(mu * a) * eph.e * sin_e / (kSpeedOfLight * kSpeedOfLight);
  s.clock_drift = eph.af1 + 2.0 * eph.af2 * tc;
  return s;
}

bool ConstellationOptions::IsValid(std::string* why) const {
  if (gps_planes * gps_per_plane > 32 || gal_planes * gal_per_plane > 36) {
    *why = "at most 32 GPS and 36 Galileo satellites (planes * per_plane)";
    return false;
  }
  if (gps_planes * gps_per_plane + gal_planes * gal_per_plane == 0) {
    *why = "the constellation has no satellite";
    return false;
  }
  return true;
}

double RoundToRinex(double value) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.12E", value);
  return std::strtod(buf, nullptr);
}

Constellation MakeConstellation(const ConstellationOptions& o, const GpsTime& toe, std::uint64_t seed) {
  Constellation c;
  // Broadcast ionosphere coefficients of a moderate day (the classic IS-GPS-200 example set).
  c.klobuchar = {0.1118e-07, -0.7451e-08, -0.5961e-07, 0.1192e-06, 0.1167e+06, -0.2294e+06, -0.1311e+06, 0.1049e+07};
  const double deg = kPi / 180.0;
  auto make = [&](GnssSystem sys, int planes, int per_plane, double inc_deg, double raan0_deg, double a_m) {
    const int total = planes * per_plane;
    for (int j = 0; j < planes; ++j) {
      for (int k = 0; k < per_plane; ++k) {
        Ephemeris eph;
        eph.sat = {sys, j * per_plane + k + 1};
        RandomStream rng(seed, "gnss_obs/ephemeris/" + eph.sat.Name());
        eph.week = toe.week;
        eph.toe_sec = eph.toc_sec = std::round(toe.tow_sec);
        eph.transmit_tow_sec = eph.toe_sec - 60.0;
        eph.sqrt_a = std::sqrt(a_m * (1.0 + rng.Normal(0.0, 2e-5)));
        eph.e = rng.Uniform(0.0005, o.max_eccentricity);
        eph.i0 = (inc_deg + rng.Normal(0.0, 0.5)) * deg;
        eph.omega0 = std::remainder((raan0_deg + 360.0 * j / planes) * deg + rng.Normal(0.0, 0.002), 2.0 * kPi);
        eph.omega = rng.Uniform(-kPi, kPi);
        const double u_slot = 2.0 * kPi * (static_cast<double>(k) / per_plane +
                                           static_cast<double>(o.walker_phasing * j) / total);
        eph.m0 = std::remainder(u_slot - eph.omega, 2.0 * kPi);
        eph.delta_n = rng.Normal(4.5e-9, 0.5e-9);
        eph.omega_dot = rng.Normal(-8.0e-9, 0.3e-9);
        eph.idot = rng.Normal(0.0, 3e-10);
        eph.cuc = rng.Normal(0.0, 3e-6);
        eph.cus = rng.Normal(0.0, 3e-6);
        eph.crc = rng.Normal(0.0, 150.0);
        eph.crs = rng.Normal(0.0, 60.0);
        eph.cic = rng.Normal(0.0, 1e-7);
        eph.cis = rng.Normal(0.0, 1e-7);
        eph.af0 = rng.Uniform(-3e-4, 3e-4);
        eph.af1 = rng.Normal(0.0, 3e-12);
        eph.af2 = 0.0;
        eph.iode = eph.iodc = static_cast<int>(rng.UniformInt(200)) + 1;
        eph.codes = sys == GnssSystem::kGps ? 1 : 517;
        eph.accuracy_m = sys == GnssSystem::kGps ? 2.0 : 3.12;
        for (double* v : {&eph.sqrt_a, &eph.e, &eph.i0, &eph.omega0, &eph.omega, &eph.m0, &eph.delta_n, &eph.omega_dot,
                          &eph.idot, &eph.cuc, &eph.cus, &eph.crc, &eph.crs, &eph.cic, &eph.cis, &eph.af0, &eph.af1}) {
          *v = RoundToRinex(*v);
        }
        c.ephemerides.push_back(eph);
      }
    }
  };
  make(GnssSystem::kGps, o.gps_planes, o.gps_per_plane, o.gps_inclination_deg, o.gps_raan0_deg, 26559.7e3);
  make(GnssSystem::kGalileo, o.gal_planes, o.gal_per_plane, o.gal_inclination_deg, o.gal_raan0_deg, 29600.318e3);
  return c;
}

double KlobucharDelayM(const GpsTime& t, const Geodetic& g, double az_rad, double el_rad,
                       const std::array<double, 8>& ion) {
  if (g.h_m < -1e3 || el_rad <= 0.0) return 0.0;
  const double el_sc = el_rad / kPi;  // semicircles
  const double psi = 0.0137 / (el_sc + 0.11) - 0.022;
  double phi = g.lat_rad / kPi + psi * std::cos(az_rad);
  phi = std::clamp(phi, -0.416, 0.416);
  const double lam = g.lon_rad / kPi + psi * std::sin(az_rad) / std::cos(phi * kPi);
  phi += 0.064 * std::cos((lam - 1.617) * kPi);
  double tt = 43200.0 * lam + t.tow_sec;
  tt -= std::floor(tt / 86400.0) * 86400.0;
  const double f = 1.0 + 16.0 * std::pow(0.53 - el_sc, 3.0);
  double amp = ion[0] + phi * (ion[1] + phi * (ion[2] + phi * ion[3]));
  double per = ion[4] + phi * (ion[5] + phi * (ion[6] + phi * ion[7]));
  amp = std::max(amp, 0.0);
  per = std::max(per, 72000.0);
  const double x = 2.0 * kPi * (tt - 50400.0) / per;
  return kSpeedOfLight * f * (std::fabs(x) < 1.57 ? 5e-9 + amp * (1.0 + x * x * (-0.5 + x * x / 24.0)) : 5e-9);
}

double SaastamoinenDelayM(const Geodetic& g, double el_rad, double humidity) {
  if (g.h_m < -100.0 || g.h_m > 1e4 || el_rad <= 0.0) return 0.0;
  const double hgt = std::max(g.h_m, 0.0);
  const double pres = 1013.25 * std::pow(1.0 - 2.2557e-5 * hgt, 5.2568);
  const double temp = 15.0 - 6.5e-3 * hgt + 273.16;
  const double e = 6.108 * humidity * std::exp((17.15 * temp - 4684.0) / (temp - 38.45));
  const double z = kPi / 2.0 - el_rad;
  const double trph = 0.0022768 * pres / (1.0 - 0.00266 * std::cos(2.0 * g.lat_rad) - 0.00028 * hgt / 1e3) / std::cos(z);
  const double trpw = 0.002277 * (1255.0 / temp + 0.05) * e / std::cos(z);
  return trph + trpw;
}

}  // namespace adt::gnss_obs

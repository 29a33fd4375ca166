#include "sim/gnss_obs/rinex.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "core/csv.h"
#include "core/error.h"

namespace adt::gnss_obs {

namespace {

// A header line: the content padded to 60 columns, then the label.
std::string HeaderLine(const std::string& content, const char* label) {
  std::string line = content.substr(0, 60);
  line.resize(60, ' ');
  return line + label + "\n";
}

std::string Fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Fmt(const char* format, ...) {
  char buf[256];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof(buf), format, args);
  va_end(args);
  return buf;
}

std::string DateLine(const GpsTime& t) {
  const Calendar c = ToCalendar(t);
  return HeaderLine(Fmt("%-20s%-20s%04d%02d%02d %02d%02d%02d GPS", "adtbench", "adtbench", c.year, c.month, c.day,
                        c.hour, c.minute, static_cast<int>(c.second)),
                    "PGM / RUN BY / DATE");
}

std::string D19(double v) { return Fmt("%19.12E", v); }

}  // namespace

std::string NavFileText(const Constellation& sky, const GpsTime& file_time) {
  std::string out;
  out += HeaderLine("     3.04           N: GNSS NAV DATA    M: MIXED", "RINEX VERSION / TYPE");
  out += DateLine(file_time);
  const auto& k = sky.klobuchar;
  out += HeaderLine(Fmt("GPSA %12.4E%12.4E%12.4E%12.4E", k[0], k[1], k[2], k[3]), "IONOSPHERIC CORR");
  out += HeaderLine(Fmt("GPSB %12.4E%12.4E%12.4E%12.4E", k[4], k[5], k[6], k[7]), "IONOSPHERIC CORR");
  out += HeaderLine("", "END OF HEADER");
  for (const Ephemeris& e : sky.ephemerides) {
    const Calendar c = ToCalendar(GpsTime{e.week, e.toc_sec});
    out += Fmt("%s %04d %02d %02d %02d %02d %02d", e.sat.Name().c_str(), c.year, c.month, c.day, c.hour, c.minute,
               static_cast<int>(std::lround(c.second)));
    out += D19(e.af0) + D19(e.af1) + D19(e.af2) + "\n";
    auto line = [&](double a, double b, double cc, double d) { out += "    " + D19(a) + D19(b) + D19(cc) + D19(d) + "\n"; };
    const bool gal = e.sat.system == GnssSystem::kGalileo;
    line(e.iode, e.crs, e.delta_n, e.m0);
    line(e.cuc, e.e, e.cus, e.sqrt_a);
    line(e.toe_sec, e.cic, e.omega0, e.cis);
    line(e.i0, e.crc, e.omega, e.omega_dot);
    line(e.idot, e.codes, e.week, 0.0);
    if (gal) {
      line(e.accuracy_m, e.health, e.tgd, e.bgd_e5b);
      line(e.transmit_tow_sec, 0.0, 0.0, 0.0);
    } else {
      line(e.accuracy_m, e.health, e.tgd, e.iodc);
      line(e.transmit_tow_sec, e.fit_hours, 0.0, 0.0);
    }
  }
  return out;
}

void WriteNavFile(const std::string& path, const Constellation& sky, const GpsTime& file_time) {
  WriteFileAtomic(path, NavFileText(sky, file_time));
}

std::string ObsFileText(const ObservationSet& obs, int antenna) {
  const auto& track = obs.receivers[antenna];
  std::string out;
  out.reserve(track.size() * 1500);
  out += HeaderLine("     3.04           OBSERVATION DATA    M", "RINEX VERSION / TYPE");
  out += DateLine(obs.start);
  out += HeaderLine(Fmt("ANT%d", antenna + 1), "MARKER NAME");
  out += HeaderLine(Fmt("%-20s%-40s", "adtbench", "adtbench"), "OBSERVER / AGENCY");
  out += HeaderLine(Fmt("%-20s%-20s%-20s", "1", "ADTBENCH EMULATED", "1.0"), "REC # / TYPE / VERS");
  out += HeaderLine(Fmt("%-20s%-20s", "1", "ADTBENCH EMULATED"), "ANT # / TYPE");
  Eigen::Vector3d approx = GeodeticToEcef(obs.origin);
  out += HeaderLine(Fmt("%14.4f%14.4f%14.4f", approx.x(), approx.y(), approx.z()), "APPROX POSITION XYZ");
  out += HeaderLine(Fmt("%14.4f%14.4f%14.4f", 0.0, 0.0, 0.0), "ANTENNA: DELTA H/E/N");
  const bool dual = obs.dual_frequency;
  bool has_gps = false, has_gal = false;
  for (const auto& e : obs.sky.ephemerides) (e.sat.system == GnssSystem::kGps ? has_gps : has_gal) = true;
  if (has_gps) {
    out += HeaderLine(dual ? "G    8 C1C L1C D1C S1C C2L L2L D2L S2L" : "G    4 C1C L1C D1C S1C", "SYS / # / OBS TYPES");
  }
  if (has_gal) {
    out += HeaderLine(dual ? "E    8 C1C L1C D1C S1C C7Q L7Q D7Q S7Q" : "E    4 C1C L1C D1C S1C", "SYS / # / OBS TYPES");
  }
  out += HeaderLine(Fmt("%10.3f", 1.0 / obs.rate_hz), "INTERVAL");
  const Calendar c0 = ToCalendar(obs.start);
  out += HeaderLine(Fmt("%6d%6d%6d%6d%6d%13.7f     GPS", c0.year, c0.month, c0.day, c0.hour, c0.minute, c0.second),
                    "TIME OF FIRST OBS");
  out += HeaderLine("", "END OF HEADER");
  const int nfreq = dual ? 2 : 1;
  for (std::size_t k = 0; k < track.size(); ++k) {
    const ReceiverEpoch& ep = track[k];
    if (!ep.present) continue;
    const Calendar c = ToCalendar(obs.Tag(k));
    out += Fmt("> %04d %02d %02d %02d %02d%11.7f  0%3d\n", c.year, c.month, c.day, c.hour, c.minute, c.second,
               static_cast<int>(ep.sats.size()));
    for (const SatObservation& s : ep.sats) {
      out += obs.sky.ephemerides[s.sat_index].sat.Name();
      for (int f = 0; f < nfreq; ++f) {
        const int ssi = std::clamp(static_cast<int>(s.cn0_dbhz[f] / 6.0), 1, 9);
        const char lli = s.lli[f] ? static_cast<char>('0' + s.lli[f]) : ' ';
        out += Fmt("%14.3f %d%14.3f%c%d%14.3f %d%14.3f %d", s.code_m[f], ssi, s.phase_cyc[f], lli, ssi, s.doppler_hz[f],
                   ssi, s.cn0_dbhz[f], ssi);
      }
      out += "\n";
    }
  }
  return out;
}

void WriteObsFile(const std::string& path, const ObservationSet& obs, int antenna) {
  WriteFileAtomic(path, ObsFileText(obs, antenna));
}

namespace {

// Reads a D19.12 field (Fortran 'D' exponents allowed); blank = 0.
double NavField(const std::string& line, std::size_t start, const std::string& src, int line_no) {
  if (start >= line.size()) return 0.0;
  std::string f = line.substr(start, 19);
  for (char& ch : f) {
    if (ch == 'D' || ch == 'd') ch = 'E';
  }
  const std::size_t first = f.find_first_not_of(' ');
  if (first == std::string::npos) return 0.0;
  char* end = nullptr;
  const double v = std::strtod(f.c_str() + first, &end);
  while (end != nullptr && *end == ' ') ++end;
  if (end == f.c_str() + first || (end != nullptr && *end != '\0') || !std::isfinite(v)) {
    throw InputError(src + ":" + std::to_string(line_no) + ": not a number in columns " + std::to_string(start + 1) +
                     "-" + std::to_string(start + 19) + ": '" + f + "'");
  }
  return v;
}

}  // namespace

Constellation ParseNavText(const std::string& text, const std::string& src) {
  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(l);
  }
  Constellation c;
  std::size_t i = 0;
  auto where = [&](std::size_t idx) { return src + ":" + std::to_string(idx + 1); };
  if (lines.empty() || lines[0].size() < 61 || lines[0].find("RINEX VERSION / TYPE", 60) == std::string::npos) {
    throw InputError(src + ":1: not a RINEX file (no 'RINEX VERSION / TYPE' label in columns 61-80)");
  }
  const double version = std::atof(lines[0].substr(0, 9).c_str());
  if (version < 3.0 || version >= 5.0 || lines[0].size() < 21 || lines[0][20] != 'N') {
    throw InputError(src + ":1: expected a RINEX 3 navigation file (version 3.xx, type N)");
  }
  bool end_of_header = false;
  for (i = 1; i < lines.size(); ++i) {
    const std::string label = lines[i].size() > 60 ? lines[i].substr(60) : "";
    if (label.rfind("END OF HEADER", 0) == 0) {
      end_of_header = true;
      ++i;
      break;
    }
    if (label.rfind("IONOSPHERIC CORR", 0) == 0 && (lines[i].rfind("GPSA", 0) == 0 || lines[i].rfind("GPSB", 0) == 0)) {
      const int off = lines[i][3] == 'A' ? 0 : 4;
      for (int j = 0; j < 4; ++j) {
        std::string f = lines[i].substr(5 + 12 * j, 12);
        for (char& ch : f) {
          if (ch == 'D') ch = 'E';
        }
        char* end = nullptr;
        c.klobuchar[off + j] = std::strtod(f.c_str(), &end);
        if (end == f.c_str()) throw InputError(where(i) + ": unreadable ionosphere coefficient '" + f + "'");
      }
    }
  }
  if (!end_of_header) throw InputError(src + ": no 'END OF HEADER' line");
  while (i < lines.size()) {
    const std::string& head = lines[i];
    if (head.find_first_not_of(' ') == std::string::npos) {
      ++i;
      continue;
    }
    const char sys = head[0];
    int orbit_lines = 7;
    if (sys == 'R' || sys == 'S') orbit_lines = 3;
    if (sys != 'G' && sys != 'E') {
      if (sys != 'C' && sys != 'J' && sys != 'I' && sys != 'R' && sys != 'S') {
        throw InputError(where(i) + ": expected a record starting with a satellite (G05, E12, ...), got '" +
                         head.substr(0, 3) + "'");
      }
      i += 1 + orbit_lines;
      continue;
    }
    Ephemeris e;
    e.sat.system = sys == 'G' ? GnssSystem::kGps : GnssSystem::kGalileo;
    e.sat.prn = std::atoi(head.substr(1, 2).c_str());
    if (e.sat.prn <= 0) throw InputError(where(i) + ": bad satellite number '" + head.substr(0, 3) + "'");
    Calendar cal;
    if (std::sscanf(head.c_str() + 3, "%d %d %d %d %d %lf", &cal.year, &cal.month, &cal.day, &cal.hour, &cal.minute,
                    &cal.second) != 6) {
      throw InputError(where(i) + ": unreadable time of clock");
    }
    const GpsTime toc = FromCalendar(cal);
    e.af0 = NavField(head, 23, src, static_cast<int>(i + 1));
    e.af1 = NavField(head, 42, src, static_cast<int>(i + 1));
    e.af2 = NavField(head, 61, src, static_cast<int>(i + 1));
    double v[7][4];
    for (int l = 0; l < 7; ++l) {
      const std::size_t idx = i + 1 + l;
      if (idx >= lines.size()) throw InputError(where(idx) + ": file ends inside the record of " + head.substr(0, 3));
      for (int j = 0; j < 4; ++j) v[l][j] = NavField(lines[idx], 4 + 19 * j, src, static_cast<int>(idx + 1));
    }
    e.iode = static_cast<int>(v[0][0]);
    e.crs = v[0][1];
    e.delta_n = v[0][2];
    e.m0 = v[0][3];
    e.cuc = v[1][0];
    e.e = v[1][1];
    e.cus = v[1][2];
    e.sqrt_a = v[1][3];
    e.toe_sec = v[2][0];
    e.cic = v[2][1];
    e.omega0 = v[2][2];
    e.cis = v[2][3];
    e.i0 = v[3][0];
    e.crc = v[3][1];
    e.omega = v[3][2];
    e.omega_dot = v[3][3];
    e.idot = v[4][0];
    e.codes = static_cast<int>(v[4][1]);
    e.week = static_cast<int>(v[4][2]);
    e.accuracy_m = v[5][0];
    e.health = static_cast<int>(v[5][1]);
    e.tgd = v[5][2];
    if (e.sat.system == GnssSystem::kGalileo) {
      e.bgd_e5b = v[5][3];
    } else {
      e.iodc = static_cast<int>(v[5][3]);
      e.fit_hours = v[6][1];
    }
    e.transmit_tow_sec = v[6][0];
    e.toc_sec = toc.Minus(GpsTime{e.week, 0.0});
    if (e.sqrt_a < 1000.0 || e.e < 0.0 || e.e >= 1.0) {
      throw InputError(where(i) + ": " + head.substr(0, 3) + " has an impossible orbit (sqrt(A) " +
                       std::to_string(e.sqrt_a) + ", e " + std::to_string(e.e) + ")");
    }
    c.ephemerides.push_back(e);
    i += 8;
  }
  if (c.ephemerides.empty()) throw InputError(src + ": no GPS or Galileo ephemeris");
  return c;
}

Constellation SelectEphemerides(const Constellation& all, const GpsTime& start) {
  Constellation out;
  out.klobuchar = all.klobuchar;
  std::vector<const Ephemeris*> best;
  for (const Ephemeris& e : all.ephemerides) {
    const double dt = start.Minus(GpsTime{e.week, e.toe_sec});
    if (std::fabs(dt) > 7200.0 || (e.sat.system == GnssSystem::kGalileo && dt <= 0.0)) continue;
    bool replaced = false;
    for (const Ephemeris*& b : best) {
      if (b->sat == e.sat) {
        if (std::fabs(dt) < std::fabs(start.Minus(GpsTime{b->week, b->toe_sec}))) b = &e;
        replaced = true;
      }
    }
    if (!replaced) best.push_back(&e);
  }
  std::sort(best.begin(), best.end(), [](const Ephemeris* a, const Ephemeris* b) {
    return std::make_pair(a->sat.system, a->sat.prn) < std::make_pair(b->sat.system, b->sat.prn);
  });
  for (const Ephemeris* e : best) out.ephemerides.push_back(*e);
  return out;
}

Constellation ReadNavFile(const std::string& path) {
  return ParseNavText(ReadTextFile(path), path);
}

}  // namespace adt::gnss_obs

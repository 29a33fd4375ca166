#include "io/rtklib_pos.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"

namespace adt::io {

Eigen::Matrix3d PosRecord::Covariance() const {
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) c(i, i) = sd[i] * sd[i];
  auto signed_sq = [](double s) { return s < 0.0 ? -s * s : s * s; };
  c(0, 1) = c(1, 0) = signed_sq(cross[0]);
  c(1, 2) = c(2, 1) = signed_sq(cross[1]);
  c(2, 0) = c(0, 2) = signed_sq(cross[2]);
  return c;
}

namespace {

std::vector<std::string> Tokens(const std::string& line) {
  std::vector<std::string> t;
  std::istringstream in(line);
  for (std::string s; in >> s;) t.push_back(s);
  return t;
}

[[noreturn]] void Fail(const std::string& src, int line, const std::string& what) {
  throw InputError(src + ":" + std::to_string(line) + ": " + what);
}

double Number(const std::string& s, const std::string& src, int line, const char* column) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) {
    Fail(src, line, std::string("column '") + column + "' is not a number: '" + s + "'");
  }
  return v;
}

int Integer(const std::string& s, const std::string& src, int line, const char* column) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0') Fail(src, line, std::string("column '") + column + "' is not an integer: '" + s + "'");
  return static_cast<int>(v);
}

// Days since 1980-01-06 of a Gregorian date.
long DaysSinceGpsEpoch(int y, int m, int d) {
  auto days = [](int yy, int mm, int dd) {
    yy -= mm <= 2;
    const long era = (yy >= 0 ? yy : yy - 399) / 400;
    const long yoe = yy - era * 400;
    const long doy = (153 * (mm + (mm > 2 ? -3 : 9)) + 2) / 5 + dd - 1;
    return era * 146097 + yoe * 365 + yoe / 4 - yoe / 100 + doy - 719468;
  };
  return days(y, m, d) - days(1980, 1, 6);
}

}  // namespace

PosFile ParseRtklibPos(const std::string& text, const std::string& src) {
  PosFile pos;
  std::istringstream in(text);
  bool have_columns = false;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (line[0] == '%') {
      pos.header.push_back(line);
      // The column line names the time system and the format.
      const std::vector<std::string> tokens = Tokens(line);
      const bool has_q = std::find(tokens.begin(), tokens.end(), "Q") != tokens.end();
      const bool has_ns = std::find(tokens.begin(), tokens.end(), "ns") != tokens.end();
      if (has_q && has_ns) {
        if (line.find("GPST") != std::string::npos) {
          pos.time_system = PosTimeSystem::kGpst;
        } else if (line.find("UTC") != std::string::npos) {
          pos.time_system = PosTimeSystem::kUtc;
        } else if (line.find("JST") != std::string::npos) {
          pos.time_system = PosTimeSystem::kJst;
        } else {
          Fail(src, line_no, "unknown time system in the column header (expected GPST, UTC or JST)");
        }
        if (line.find("e-baseline") != std::string::npos) {
          pos.format = PosFormat::kEnu;
        } else if (line.find("x-ecef") != std::string::npos) {
          pos.format = PosFormat::kXyz;
        } else if (line.find("latitude") != std::string::npos) {
          pos.format = PosFormat::kLlh;
        } else {
          Fail(src, line_no, "unsupported solution format (expected e/n/u-baseline, x/y/z-ecef or latitude/longitude/height)");
        }
        have_columns = true;
      }
      continue;
    }
    if (!have_columns) Fail(src, line_no, "solution line before the '%  GPST ...' column header (out-outhead=on is needed)");
    const std::vector<std::string> t = Tokens(line);
    if (t.size() != 15) {
      Fail(src, line_no, "expected 15 columns (time, 3 values, Q, ns, 3 sd, 3 cross terms, age, ratio), got " +
                             std::to_string(t.size()));
    }
    PosRecord r;
    r.line = line_no;
    if (t[0].find('/') != std::string::npos) {
      int y = 0, mo = 0, d = 0, h = 0, mi = 0;
      double s = 0.0;
      if (std::sscanf(t[0].c_str(), "%d/%d/%d", &y, &mo, &d) != 3 || std::sscanf(t[1].c_str(), "%d:%d:%lf", &h, &mi, &s) != 3 ||
          y < 1980 || mo < 1 || mo > 12 || d < 1 || d > 31) {
        Fail(src, line_no, "unreadable time '" + t[0] + " " + t[1] + "'");
      }
      const long days = DaysSinceGpsEpoch(y, mo, d);
      r.gps_week = static_cast<int>(days / 7);
      r.tow_sec = static_cast<double>(days % 7) * 86400.0 + h * 3600.0 + mi * 60.0 + s;
    } else {
      r.gps_week = Integer(t[0], src, line_no, "week");
      r.tow_sec = Number(t[1], src, line_no, "tow");
      if (r.gps_week < 0 || r.tow_sec < 0.0 || r.tow_sec >= 604800.0) Fail(src, line_no, "GPS week / time of week out of range");
    }
    for (int i = 0; i < 3; ++i) r.value[i] = Number(t[2 + i], src, line_no, "position");
    r.q = Integer(t[5], src, line_no, "Q");
    if (r.q < 0 || r.q > 6) Fail(src, line_no, "Q must be 0..6, got " + t[5]);
    r.ns = Integer(t[6], src, line_no, "ns");
    for (int i = 0; i < 3; ++i) r.sd[i] = Number(t[7 + i], src, line_no, "sd");
    for (int i = 0; i < 3; ++i) r.cross[i] = Number(t[10 + i], src, line_no, "sd cross term");
    r.age_sec = Number(t[13], src, line_no, "age");
    r.ratio = Number(t[14], src, line_no, "ratio");
    pos.records.push_back(r);
  }
  return pos;
}

PosFile ReadRtklibPos(const std::string& path) {
  return ParseRtklibPos(ReadTextFile(path), path);
}

}  // namespace adt::io

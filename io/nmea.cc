#include "io/nmea.h"

#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"

namespace adt::io {

namespace {

[[noreturn]] void Fail(const std::string& src, int line, const std::string& what) {
  throw InputError(src + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string> SplitFields(const std::string& body) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : body) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

struct Ctx {
  const std::string& src;
  int line;
};

double Num(const Ctx& c, const std::string& s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) Fail(c.src, c.line, std::string(what) + " is not a number: '" + s + "'");
  return v;
}

// A count, code or date field: a whole number in [0, max] (a value beyond int cast to int is
// undefined behaviour).
int Count(const Ctx& c, const std::string& s, const char* what, int max = 999) {
  const double v = Num(c, s, what);
  if (v < 0.0 || v > max || v != std::floor(v)) {
    Fail(c.src, c.line, std::string(what) + " '" + s + "' is not a whole number in 0.." + std::to_string(max));
  }
  return static_cast<int>(v);
}

double TimeOfDay(const Ctx& c, const std::string& s) {
  if (s.size() < 6) Fail(c.src, c.line, "time '" + s + "' is not hhmmss.ss");
  const double h = Num(c, s.substr(0, 2), "hour"), m = Num(c, s.substr(2, 2), "minute"), sec = Num(c, s.substr(4), "second");
  if (h > 23 || m > 59 || sec >= 61) Fail(c.src, c.line, "time '" + s + "' out of range");
  return h * 3600 + m * 60 + sec;
}

// ddmm.mmmm / dddmm.mmmm with hemisphere -> degrees.
double Angle(const Ctx& c, const std::string& s, const std::string& hemi, int deg_digits, const char* what) {
  if (s.size() < static_cast<std::size_t>(deg_digits + 2)) Fail(c.src, c.line, std::string(what) + " '" + s + "' is malformed");
  const double deg = Num(c, s.substr(0, deg_digits), what) + Num(c, s.substr(deg_digits), what) / 60.0;
  if (hemi == "S" || hemi == "W") return -deg;
  if (hemi == "N" || hemi == "E") return deg;
  Fail(c.src, c.line, std::string(what) + " hemisphere '" + hemi + "' is not N/S/E/W");
}

struct Date {
  int y, m, d;
};

}  // namespace

bool LooksLikeNmea(const std::string& text) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    return line[0] == '$' && line.find('*') != std::string::npos;
  }
  return false;
}

NmeaLog ParseNmea(const std::string& text, const std::string& src) {
  NmeaLog log;
  struct Pending {
    NmeaFix fix;
    double tod;
  };
  std::vector<Pending> pending;                // GGA epochs in file order, time of day only
  std::vector<std::pair<std::size_t, Date>> dates;  // a date applying from pending index i on
  std::vector<std::pair<double, Eigen::Vector3d>> gst;  // last GST per time of day
  std::istringstream in(text);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const Ctx c{src, line_no};
    if (line[0] != '$') Fail(src, line_no, "not an NMEA sentence (no leading '$')");
    const std::size_t star = line.rfind('*');
    if (star == std::string::npos || star + 3 != line.size()) Fail(src, line_no, "sentence truncated (no '*hh' checksum at its end)");
    unsigned sum = 0;
    for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(line[i]);
    char* end = nullptr;
    const std::string hex = line.substr(star + 1);
    const unsigned given = static_cast<unsigned>(std::strtoul(hex.c_str(), &end, 16));
    if (*end != '\0') Fail(src, line_no, "checksum '" + hex + "' is not hexadecimal");
    if (given != sum) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "%02X", sum);
      Fail(src, line_no, "wrong checksum " + hex + " (computed " + buf + ")");
    }
    ++log.sentences;
    const std::vector<std::string> f = SplitFields(line.substr(1, star - 1));
    if (f[0].size() < 5) Fail(src, line_no, "sentence id '" + f[0] + "' is too short");
    const std::string type = f[0].substr(f[0].size() - 3);
    if (type == "GGA") {
      if (f.size() < 15) Fail(src, line_no, "GGA has " + std::to_string(f.size()) + " fields, expected 15");
      Pending p;
      p.tod = TimeOfDay(c, f[1]);
      p.fix.line = line_no;
      p.fix.quality = f[6].empty() ? 0 : Count(c, f[6], "GGA quality");
      if (p.fix.quality != 0) {
        p.fix.position.lat_deg = Angle(c, f[2], f[3], 2, "latitude");
        p.fix.position.lon_deg = Angle(c, f[4], f[5], 3, "longitude");
        p.fix.position.h_m = Num(c, f[9], "altitude") + (f[11].empty() ? 0.0 : Num(c, f[11], "geoid separation"));
      }
      if (!f[7].empty()) p.fix.num_satellites = Count(c, f[7], "satellites");
      if (!f[13].empty()) p.fix.age_sec = Num(c, f[13], "age of corrections");
      if (!pending.empty() && p.tod == pending.back().tod) Fail(src, line_no, "second GGA for the same time");
      for (auto it = gst.rbegin(); it != gst.rend(); ++it) {
        if (it->first == p.tod) {
          p.fix.has_sd = true;
          p.fix.sd_neu_m = it->second;
          break;
        }
      }
      pending.push_back(p);
    } else if (type == "GST") {
      if (f.size() < 9) Fail(src, line_no, "GST has " + std::to_string(f.size()) + " fields, expected 9");
      const double tod = TimeOfDay(c, f[1]);
      gst.emplace_back(tod, Eigen::Vector3d(Num(c, f[6], "GST latitude sigma"), Num(c, f[7], "GST longitude sigma"),
                                            Num(c, f[8], "GST altitude sigma")));
      // A GST belongs to the GGA of the same time, before or after it.
      if (gst.size() > 8) gst.erase(gst.begin(), gst.end() - 4);
      for (auto it = pending.rbegin(); it != pending.rend() && it - pending.rbegin() < 2; ++it) {
        if (it->tod == tod) {
          it->fix.has_sd = true;
          it->fix.sd_neu_m = gst.back().second;  // NOLINT: back() is this GST
        }
      }
    } else if (type == "RMC" || type == "ZDA") {
      Date d{};
      if (type == "RMC") {
        if (f.size() < 10 || f[9].size() != 6) Fail(src, line_no, "RMC date field is not ddmmyy");
        d.d = static_cast<int>(Num(c, f[9].substr(0, 2), "day"));
        d.m = static_cast<int>(Num(c, f[9].substr(2, 2), "month"));
        const int yy = static_cast<int>(Num(c, f[9].substr(4, 2), "year"));
        d.y = yy < 80 ? 2000 + yy : 1900 + yy;
      } else {
        if (f.size() < 5) Fail(src, line_no, "ZDA has " + std::to_string(f.size()) + " fields, expected 7");
        d.d = Count(c, f[2], "day");
        d.m = Count(c, f[3], "month");
        d.y = Count(c, f[4], "year", 9999);
      }
      if (d.m < 1 || d.m > 12 || d.d < 1 || d.d > 31) Fail(src, line_no, "date out of range");
      const double tod = TimeOfDay(c, f[1]);
      // Applies to the GGA of the same time if it came first, else to the ones that follow.
      std::size_t from = pending.size();
      if (!pending.empty() && pending.back().tod == tod) from = pending.size() - 1;
      dates.emplace_back(from, d);
    } else {
      ++log.ignored_sentences;
    }
  }
  if (!pending.empty() && dates.empty()) {
    Fail(src, pending.front().fix.line, "no RMC or ZDA sentence in the file: the date of the GGA times is unknown");
  }
  std::size_t next_date = 0;
  Date date = dates.empty() ? Date{} : dates.front().second;
  double day_offset = 0.0;
  double prev_tod = -1.0;
  for (std::size_t i = 0; i < pending.size(); ++i) {
    while (next_date < dates.size() && dates[next_date].first <= i) {
      date = dates[next_date++].second;
      day_offset = 0.0;
      prev_tod = -1.0;
    }
    const double tod = pending[i].tod;
    if (prev_tod >= 0.0 && tod < prev_tod) {
      if (prev_tod - tod > 43200.0) {
        day_offset += 86400.0;
      } else {
        Fail(src, pending[i].fix.line, "time goes backwards (" + std::to_string(tod) + " s of day after " + std::to_string(prev_tod) + ")");
      }
    }
    prev_tod = tod;
    NmeaFix fix = pending[i].fix;
    const double utc = SecondsSinceGpsEpoch(date.y, date.m, date.d, 0, 0, 0.0) + day_offset + tod;
    fix.gpst_sec = GpstFromUtc(utc);
    if (!log.fixes.empty() && fix.gpst_sec <= log.fixes.back().gpst_sec) {
      Fail(src, fix.line, "time goes backwards (the date sentence before it moves the time back)");
    }
    log.fixes.push_back(fix);
  }
  return log;
}

NmeaLog ReadNmea(const std::string& path) { return ParseNmea(ReadTextFile(path), path); }

}  // namespace adt::io

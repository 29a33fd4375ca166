#include "io/importer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"
#include "io/nmea.h"
#include "io/rtklib_pos.h"
#include "io/ubx.h"

namespace adt::io {

namespace {

// One record of any format, normalised: positions in ECEF with an ECEF covariance, baselines in
// the file base's local ENU frame with a covariance in that frame.
struct Sample {
  double gpst_sec = 0.0;
  FixStatus status = FixStatus::kNone;
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();
  int ns = -1;
  double age_sec = 0.0;
  double ratio = 0.0;
};

struct FileSamples {
  LogFormat format = LogFormat::kRtklibPos;
  std::vector<Sample> samples;
  std::string note;
};

// Nominal sigmas (horizontal, vertical; m) for logs that report none (NMEA without GST).
Eigen::Matrix3d NominalCovEnu(FixStatus s) {
  const double h = s == FixStatus::kFix ? 0.02 : s == FixStatus::kFloat ? 0.3 : 2.0;
  return Eigen::Vector3d(h * h, h * h, 4 * h * h).asDiagonal();
}

Eigen::Matrix3d EnuCovToEcef(const Eigen::Matrix3d& c_enu, const GeodeticPoint& at) {
  const Eigen::Matrix3d R = EnuToEcefRotation(at);
  return R * c_enu * R.transpose();
}

FixStatus PosStatus(int q, bool baseline) {
  if (q == kPosQFix) return FixStatus::kFix;
  if (q == kPosQFloat) return FixStatus::kFloat;
  if (baseline) return FixStatus::kNone;
  if (q == kPosQPpp) return FixStatus::kFloat;
  if (q == kPosQSbas || q == kPosQDgps || q == kPosQSingle) return FixStatus::kSingle;
  return FixStatus::kNone;
}

FileSamples FromPos(const std::string& text, const ImportInput& in) {
  const PosFile pos = ParseRtklibPos(text, in.path);
  const bool baseline = in.role == LogRole::kMovingBase;
  if (baseline && pos.format != PosFormat::kEnu) {
    throw InputError(in.path + ": a moving-base file must be RTKLIB enu output (out-solformat=enu: rover - base in "
                               "the base's local frame), this one is " + std::string(pos.format == PosFormat::kXyz ? "xyz" : "llh"));
  }
  if (!baseline && pos.format == PosFormat::kEnu) {
    throw InputError(in.path + ": a position file must be RTKLIB llh or xyz output, this one is enu (a baseline)");
  }
  FileSamples out;
  out.format = LogFormat::kRtklibPos;
  out.samples.reserve(pos.records.size());
  for (const PosRecord& r : pos.records) {
    Sample s;
    s.gpst_sec = GpstFromWeekTow(r.gps_week, r.tow_sec);
    if (pos.time_system == PosTimeSystem::kJst) s.gpst_sec -= 9 * 3600.0;
    if (pos.time_system != PosTimeSystem::kGpst) s.gpst_sec = GpstFromUtc(s.gpst_sec);
    if (!out.samples.empty() && s.gpst_sec <= out.samples.back().gpst_sec) {
      throw InputError(in.path + ":" + std::to_string(r.line) + ": time goes backwards or repeats");
    }
    s.status = PosStatus(r.q, baseline);
    s.ns = r.ns;
    s.age_sec = r.age_sec;
    s.ratio = r.ratio;
    const Eigen::Matrix3d c = r.Covariance();
    if (pos.format == PosFormat::kEnu) {
      s.value = r.value;
      s.cov = c;
    } else if (pos.format == PosFormat::kXyz) {
      s.value = r.value;
      s.cov = c;
    } else {
      const GeodeticPoint g{r.value.x(), r.value.y(), r.value.z()};
      s.value = GeodeticToEcef(g);
      Eigen::Matrix3d P;  // n e u -> e n u
      P << 0, 1, 0, 1, 0, 0, 0, 0, 1;
      s.cov = EnuCovToEcef(P * c * P.transpose(), g);
    }
    out.samples.push_back(s);
  }
  return out;
}

FileSamples FromNmea(const std::string& text, const ImportInput& in) {
  if (in.role == LogRole::kMovingBase) throw InputError(in.path + ": NMEA carries positions, not moving-base baselines");
  const NmeaLog log = ParseNmea(text, in.path);
  FileSamples out;
  out.format = LogFormat::kNmea;
  int nominal = 0;
  for (const NmeaFix& f : log.fixes) {
    Sample s;
    s.gpst_sec = f.gpst_sec;
    s.status = f.quality == 4 ? FixStatus::kFix
               : f.quality == 5 ? FixStatus::kFloat
               : (f.quality == 1 || f.quality == 2) ? FixStatus::kSingle
                                                    : FixStatus::kNone;
    s.ns = f.num_satellites;
    s.age_sec = f.age_sec;
    if (s.status != FixStatus::kNone) {
      s.value = GeodeticToEcef(f.position);
      Eigen::Matrix3d c_enu;
      if (f.has_sd) {
        c_enu = Eigen::Vector3d(f.sd_neu_m[1] * f.sd_neu_m[1], f.sd_neu_m[0] * f.sd_neu_m[0], f.sd_neu_m[2] * f.sd_neu_m[2]).asDiagonal();
      } else {
        c_enu = NominalCovEnu(s.status);
        ++nominal;
      }
      s.cov = EnuCovToEcef(c_enu, f.position);
    }
    out.samples.push_back(s);
  }
  if (nominal > 0) out.note = std::to_string(nominal) + " epochs without GST use nominal sigmas";
  return out;
}

FileSamples FromUbx(const std::string& bytes, const ImportInput& in) {
  const UbxLog log = ParseUbx(bytes, in.path);
  FileSamples out;
  out.format = LogFormat::kUbx;
  const bool baseline = in.role == LogRole::kMovingBase;
  int not_moving = 0, used = 0;
  for (const UbxEpoch& e : log.epochs) {
    Sample s;
    s.gpst_sec = e.gpst_sec;
    if (baseline) {
      if (!e.has_relpos) continue;
      ++used;
      if (e.rel_pos_valid && e.rel_gnss_fix_ok) {
        s.status = e.rel_carr_soln == 2 ? FixStatus::kFix : e.rel_carr_soln == 1 ? FixStatus::kFloat : FixStatus::kNone;
        if (s.status == FixStatus::kFix && (e.ref_pos_miss || e.ref_obs_miss)) s.status = FixStatus::kFloat;
      }
      if (!e.is_moving) ++not_moving;
      s.value = Eigen::Vector3d(e.rel_ned_m[1], e.rel_ned_m[0], -e.rel_ned_m[2]);
      s.cov = Eigen::Vector3d(e.acc_ned_m[1] * e.acc_ned_m[1], e.acc_ned_m[0] * e.acc_ned_m[0], e.acc_ned_m[2] * e.acc_ned_m[2]).asDiagonal();
      s.ns = e.num_sv;
    } else {
      if (!e.has_pvt && !e.hp_position) continue;
      ++used;
      if (e.gnss_fix_ok && e.fix_type >= 2 && e.fix_type <= 4) {
        s.status = e.carr_soln == 2 ? FixStatus::kFix : e.carr_soln == 1 ? FixStatus::kFloat : FixStatus::kSingle;
      }
      s.ns = e.num_sv;
      s.value = GeodeticToEcef(e.position);
      if (e.has_cov) {
        Eigen::Matrix3d P;  // n e d -> e n u
        P << 0, 1, 0, 1, 0, 0, 0, 0, -1;
        s.cov = EnuCovToEcef(P * e.cov_ned_m2 * P.transpose(), e.position);
      } else {
        const double h2 = e.h_acc_m * e.h_acc_m / 2.0;  // hAcc: horizontal, split over two axes
        s.cov = EnuCovToEcef(Eigen::Vector3d(h2, h2, e.v_acc_m * e.v_acc_m).asDiagonal(), e.position);
      }
    }
    out.samples.push_back(s);
  }
  std::ostringstream note;
  note << log.frames << " frames";
  if (log.skipped_bytes > 0) note << ", resynchronised after skipping " << log.skipped_bytes << " bytes";
  if (log.bad_checksums > 0) note << " (" << log.bad_checksums << " sync pairs with a bad checksum)";
  if (not_moving > 0) note << ", " << not_moving << " RELPOSNED epochs without isMoving (receiver not in moving-base mode?)";
  out.note = note.str();
  if (used == 0) {
    throw InputError(in.path + ": no " + std::string(baseline ? "NAV-RELPOSNED" : "NAV-PVT or NAV-HPPOSLLH") +
                     " message in the UBX stream");
  }
  return out;
}

std::string AntennaName(const ImportInput& in) {
  const char* role = in.role == LogRole::kClas ? "clas" : in.role == LogRole::kRtk ? "rtk" : "mb";
  return in.role == LogRole::kMovingBase ? std::string(role) + std::to_string(in.base + 1) + std::to_string(in.rover + 1)
                                         : std::string(role) + std::to_string(in.base + 1);
}

}  // namespace

std::string_view ToString(LogFormat format) {
  switch (format) {
    case LogFormat::kRtklibPos: return "rtklib-pos";
    case LogFormat::kNmea: return "nmea";
    case LogFormat::kUbx: return "ubx";
  }
  return "?";
}

LogFormat DetectLogFormat(const std::string& bytes, const std::string& path) {
  if (LooksLikeUbx(bytes)) return LogFormat::kUbx;
  if (LooksLikeNmea(bytes)) return LogFormat::kNmea;
  // RTKLIB .pos: a '%' header (the column line is checked by its parser).
  const std::size_t first = bytes.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && bytes[first] == '%') return LogFormat::kRtklibPos;
  throw InputError(path + ": unknown format (expected an RTKLIB .pos file with its '%' header, NMEA 0183 sentences "
                          "or a u-blox UBX stream)");
}

bool ImportOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (inputs.empty()) return fail("no input files (--clas, --rtk or --mb)");
  if (!(rate_hz >= 0.0 && rate_hz <= 1000.0)) return fail("--rate-hz must be in (0, 1000]");
  if (!(tolerance_sec >= 0.0)) return fail("--tolerance-sec must be >= 0");
  if (rate_hz > 0.0 && tolerance_sec >= 0.5 / rate_hz) return fail("--tolerance-sec must be below half the grid period");
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const ImportInput &a = inputs[i], &b = inputs[j];
      const bool same = a.role == b.role &&
                        (a.role == LogRole::kMovingBase ? PairIndex(a.base, a.rover) == PairIndex(b.base, b.rover) : a.base == b.base);
      if (same) return fail("two files for " + AntennaName(a) + ": '" + b.path + "' and '" + a.path + "'");
    }
  }
  bool have_position = false;
  for (const ImportInput& in : inputs) have_position |= in.role != LogRole::kMovingBase;
  if (origin_first && !have_position) return fail("--origin LAT,LON,H is needed when no CLAS or RTK file is given");
  return true;
}

ImportInput ParseImportArgument(LogRole role, const std::string& arg) {
  const std::size_t eq = arg.find('=');
  const std::string what = role == LogRole::kMovingBase ? "a pair (12=FILE)" : "an antenna (1=FILE)";
  if (eq == std::string::npos || eq + 1 == arg.size()) throw InputError("'" + arg + "': expected " + what);
  std::string key = arg.substr(0, eq);
  key.erase(std::remove(key.begin(), key.end(), '-'), key.end());
  ImportInput in;
  in.role = role;
  in.path = arg.substr(eq + 1);
  auto digit = [&](char c) {
    if (c < '1' || c > '4') throw InputError("'" + arg + "': antennas are numbered 1..4");
    return c - '1';
  };
  if (role == LogRole::kMovingBase) {
    if (key.size() != 2) throw InputError("'" + arg + "': expected " + what);
    in.base = digit(key[0]);
    in.rover = digit(key[1]);
    if (in.base == in.rover) throw InputError("'" + arg + "': a pair needs two different antennas");
  } else {
    if (key.size() != 1) throw InputError("'" + arg + "': expected " + what);
    in.base = digit(key[0]);
  }
  return in;
}

GeodeticPoint ParseOrigin(const std::string& text) {
  GeodeticPoint g;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &g.lat_deg, &g.lon_deg, &g.h_m, &extra) != 3 || std::abs(g.lat_deg) > 90 ||
      std::abs(g.lon_deg) > 180) {
    throw InputError("--origin '" + text + "': expected LAT,LON,H in degrees and metres, or 'first'");
  }
  return g;
}

ImportResult ImportLogs(const ImportOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("import: " + why);
  std::vector<FileSamples> files;
  files.reserve(options.inputs.size());
  for (const ImportInput& in : options.inputs) {
    const std::string bytes = ReadTextFile(in.path);
    const LogFormat format = DetectLogFormat(bytes, in.path);
    files.push_back(format == LogFormat::kUbx    ? FromUbx(bytes, in)
                    : format == LogFormat::kNmea ? FromNmea(bytes, in)
                                                 : FromPos(bytes, in));
    if (files.back().samples.empty()) throw InputError(in.path + ": no solution records");
  }

  ImportResult result;
  result.rate_hz = options.rate_hz;
  if (result.rate_hz == 0.0) {
    const std::vector<Sample>& s = files.front().samples;
    if (s.size() < 2) throw InputError(options.inputs.front().path + ": one record only; give --rate-hz");
    std::vector<double> dt;
    for (std::size_t k = 1; k < s.size(); ++k) dt.push_back(s[k].gpst_sec - s[k - 1].gpst_sec);
    std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
    const double r = 1.0 / dt[dt.size() / 2];
    result.rate_hz = std::abs(r - std::round(r)) < 0.01 * r && r >= 1.0 ? std::round(r) : r;
  }
  result.tolerance_sec = options.tolerance_sec > 0.0 ? options.tolerance_sec : 0.25 / result.rate_hz;

  // Grid indices k = round(t * rate); slot k - k0 of each file holds its nearest sample.
  long long k0 = std::numeric_limits<long long>::max(), k1 = std::numeric_limits<long long>::min();
  for (const FileSamples& f : files) {
    k0 = std::min(k0, std::llround(f.samples.front().gpst_sec * result.rate_hz));
    k1 = std::max(k1, std::llround(f.samples.back().gpst_sec * result.rate_hz));
  }
  const std::size_t n = static_cast<std::size_t>(k1 - k0 + 1);
  if (n > 50'000'000) throw InputError("import: the files span " + std::to_string(n) + " grid epochs; check their times");
  std::vector<std::vector<int>> slot(files.size(), std::vector<int>(n, -1));
  std::ostringstream report;
  for (std::size_t i = 0; i < files.size(); ++i) {
    int off_grid = 0, used = 0;
    const std::vector<Sample>& s = files[i].samples;
    for (std::size_t j = 0; j < s.size(); ++j) {
      const long long k = std::llround(s[j].gpst_sec * result.rate_hz);
      const double dt = std::abs(s[j].gpst_sec - static_cast<double>(k) / result.rate_hz);
      if (dt > result.tolerance_sec) {
        ++off_grid;
        continue;
      }
      int& best = slot[i][static_cast<std::size_t>(k - k0)];
      if (best < 0) {
        ++used;
        best = static_cast<int>(j);
      } else if (dt < std::abs(s[best].gpst_sec - static_cast<double>(k) / result.rate_hz)) {
        best = static_cast<int>(j);
      }
    }
    const ImportInput& in = options.inputs[i];
    report << AntennaName(in) << ": " << in.path << " (" << ToString(files[i].format) << "), " << s.size() << " records, "
           << used << " on the grid";
    if (off_grid > 0) report << ", " << off_grid << " farther than " << result.tolerance_sec << " s from it (dropped)";
    if (static_cast<std::size_t>(used) + off_grid < s.size()) report << ", " << (s.size() - used - off_grid) << " sharing a slot (nearest kept)";
    if (!files[i].note.empty()) report << "; " << files[i].note;
    report << "\n";
  }

  // Origin: given, or the first CLAS (else RTK) position of the lowest-numbered antenna.
  result.origin = options.origin;
  if (options.origin_first) {
    bool found = false;
    for (LogRole role : {LogRole::kClas, LogRole::kRtk}) {
      for (int a = 0; a < kNumAntennas && !found; ++a) {
        for (std::size_t i = 0; i < files.size() && !found; ++i) {
          if (options.inputs[i].role != role || options.inputs[i].base != a) continue;
          for (const Sample& s : files[i].samples) {
            if (s.status != FixStatus::kNone) {
              result.origin = EcefToGeodetic(s.value);
              found = true;
              break;
            }
          }
        }
      }
    }
    if (!found) throw InputError("import: no position record with a status other than none; give --origin LAT,LON,H");
  }
  const LocalFrame W(result.origin);
  const Eigen::Matrix3d& R = W.R_WEcef();

  result.t0_gpst_sec = static_cast<double>(k0) / result.rate_hz;
  result.epochs.resize(n);
  std::array<GeodeticPoint, kNumAntennas> last_base;
  std::array<bool, kNumAntennas> have_last{};
  int fallback_origin = 0, fallback_last = 0;
  for (std::size_t k = 0; k < n; ++k) {
    GnssEpoch& e = result.epochs[k];
    e.t_sec = static_cast<double>(k) / result.rate_hz;
    std::array<bool, kNumAntennas> have_now{};
    std::array<Eigen::Vector3d, kNumAntennas> ecef_now;
    // Positions first: the baselines' rotations need the base antennas' positions.
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t i = 0; i < files.size(); ++i) {
        const ImportInput& in = options.inputs[i];
        const int j = slot[i][k];
        if (j < 0 || (pass == 0) != (in.role != LogRole::kMovingBase)) continue;
        const Sample& s = files[i].samples[static_cast<std::size_t>(j)];
        if (in.role != LogRole::kMovingBase) {
          PositionSolution& p = (in.role == LogRole::kClas ? e.clas : e.rtk)[static_cast<std::size_t>(in.base)];
          p.status = s.status;
          p.num_satellites = s.ns;
          p.age_sec = s.age_sec;
          if (s.status == FixStatus::kNone) continue;
          p.p_W = W.FromEcef(s.value);
          p.cov_W = R * s.cov * R.transpose();
          // CLAS wins over RTK for the base position (it comes first in the inputs' roles).
          if (!have_now[in.base] || in.role == LogRole::kClas) {
            have_now[in.base] = true;
            ecef_now[in.base] = s.value;
          }
          continue;
        }
        const int m = PairIndex(in.base, in.rover);
        BaselineSolution& b = e.moving_base[static_cast<std::size_t>(m)];
        b.status = s.status;
        b.ratio = s.ratio;
        b.num_satellites = s.ns;
        b.age_sec = s.age_sec;
        if (s.status == FixStatus::kNone) continue;
        GeodeticPoint at = result.origin;
        if (have_now[in.base]) {
          at = EcefToGeodetic(ecef_now[in.base]);
        } else if (have_last[in.base]) {
          at = last_base[in.base];
          ++fallback_last;
        } else {
          ++fallback_origin;
        }
        const Eigen::Matrix3d Rb = W.RotationFrom(at);
        const double sign = kPairs[static_cast<std::size_t>(m)].base == in.base ? 1.0 : -1.0;
        b.b_W = sign * (Rb * s.value);
        b.cov_W = Rb * s.cov * Rb.transpose();
      }
      if (pass == 0) {
        for (int a = 0; a < kNumAntennas; ++a) {
          if (have_now[a]) {
            last_base[a] = EcefToGeodetic(ecef_now[a]);
            have_last[a] = true;
          }
        }
      }
    }
  }
  int week = 0;
  double tow = 0.0;
  WeekTowFromGpst(result.t0_gpst_sec, &week, &tow);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu epochs at %.6g Hz (tolerance %.3g s) from GPST week %d tow %.3f s; origin %.9f, %.9f, %.4f m\n",
                n, result.rate_hz, result.tolerance_sec, week, tow, result.origin.lat_deg, result.origin.lon_deg, result.origin.h_m);
  report << buf;
  if (fallback_last + fallback_origin > 0) {
    report << "baselines rotated at the base's last known position: " << fallback_last << ", at the origin (no base position yet): "
           << fallback_origin << "\n";
  }
  result.report = report.str();
  return result;
}

}  // namespace adt::io

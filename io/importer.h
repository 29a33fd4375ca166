// Receiver logs -> GnssEpoch rows on one GPST grid (what `adtbench import` writes as gnss.csv).
//
// Inputs, one file each: CLAS and reference-station RTK positions per antenna, moving-base
// baselines per pair ("12": base antenna 1, rover 2; "21" is accepted and negated). The format of
// each file is detected from its content: RTKLIB .pos (io/rtklib_pos.h), NMEA 0183 (io/nmea.h) or
// u-blox UBX (io/ubx.h); anything else is an error naming the file.
//
// Geometry: positions (llh or ECEF) -> W, the local ENU frame at the origin (given, or the first
// CLAS position). Baselines are reported in the *base antenna's* local frame (RTKLIB enu, UBX
// RELPOSNED NED); they are rotated into W at the base antenna's position of the same epoch (its
// CLAS, else RTK, else the last one known, else the origin — counted in the report).
// Covariances are rotated with the same rotations.
//
// Time: every record -> GPST (UTC inputs with leap seconds). Grid t_k = k / rate_hz in GPST;
// a record goes to the nearest grid epoch if it is within tolerance_sec of it (the nearest one
// wins a slot); records are never interpolated. t_sec of the output = t_k - t_first.
//
// Status mappings (documented in docs/REAL_DATA.md):
//   RTKLIB Q:     positions 1 fix, 2 float, 6 (PPP) float, 3/4/5 single, 0 none;
//                 baselines 1 fix, 2 float, anything else none.
//   NMEA GGA:     4 fix, 5 float, 1/2 single, other none.
//   UBX NAV-PVT:  gnssFixOK with fixType 2..4: carrSoln 2 fix, 1 float, 0 single; else none.
//   UBX RELPOSNED: relPosValid and gnssFixOK: carrSoln 2 fix, 1 float, 0 none; a fix with
//                 refPosMiss or refObsMiss is demoted to float; else none.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/geodesy.h"
#include "core/types.h"

namespace adt::io {

enum class LogFormat { kRtklibPos, kNmea, kUbx };
std::string_view ToString(LogFormat format);
// Throws InputError "<path>: unknown format ..." when no reader recognises the bytes.
LogFormat DetectLogFormat(const std::string& bytes, const std::string& path);

enum class LogRole { kClas, kRtk, kMovingBase };

struct ImportInput {
  LogRole role = LogRole::kClas;
  int base = 0;   // antenna index (0-based); for a position file the antenna
  int rover = -1; // moving base only
  std::string path;
};

struct ImportOptions {
  std::vector<ImportInput> inputs;
  bool origin_first = true;  // else `origin`
  GeodeticPoint origin;
  double rate_hz = 0.0;        // 0: from the median record interval of the first file
  double tolerance_sec = 0.0;  // 0: a quarter of the grid period
  bool IsValid(std::string* why) const;
};

struct ImportResult {
  std::vector<GnssEpoch> epochs;
  double t0_gpst_sec = 0.0;  // GPST of t_sec = 0 (seconds since 1980-01-06)
  GeodeticPoint origin;
  double rate_hz = 0.0;
  double tolerance_sec = 0.0;
  std::string report;  // one line per file plus totals
};

// Throws InputError (file:line / file: byte N) on malformed or inconsistent input.
ImportResult ImportLogs(const ImportOptions& options);

// "1=FILE" -> antenna, "12=FILE" or "1-2=FILE" -> pair; throws InputError naming the argument.
ImportInput ParseImportArgument(LogRole role, const std::string& argument);
// "LAT,LON,H" in degrees and metres; throws InputError.
GeodeticPoint ParseOrigin(const std::string& text);

}  // namespace adt::io

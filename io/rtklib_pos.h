// Reader of RTKLIB solution files (.pos, as rnx2rtkp / rtkpost / rtkrcv write them): the one
// parser of the project, used by the observation-level moving base and by importers.
//
// Supported: out-solformat enu (rover - base in the base's local frame), xyz (ECEF) and llh
// (decimal degrees); time as GPST "week tow" or "yyyy/mm/dd hh:mm:ss.sss" (GPST, UTC or JST as the
// header says; converted to GPS week / time of week only for GPST). Columns: the position, Q, ns,
// the three standard deviations and the three signed cross terms (RTKLIB prints
// sign(c) sqrt(|c|)), age and ratio. Header lines start with '%' and are kept.
//
//   PosFile pos = ReadRtklibPos("run/rtklib/pair12.pos");   // throws adt::InputError file:line
//   for (const PosRecord& r : pos.records) use(r.tow_sec, r.value, r.Covariance(), r.q);
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace adt::io {

enum class PosFormat { kEnu, kXyz, kLlh };
enum class PosTimeSystem { kGpst, kUtc, kJst };

// RTKLIB's Q flag.
inline constexpr int kPosQFix = 1;
inline constexpr int kPosQFloat = 2;
inline constexpr int kPosQSbas = 3;
inline constexpr int kPosQDgps = 4;
inline constexpr int kPosQSingle = 5;
inline constexpr int kPosQPpp = 6;

struct PosRecord {
  int line = 0;             // 1-based line in the file
  int gps_week = 0;         // week and time of week (GPST); for calendar UTC/JST times, of that scale
  double tow_sec = 0.0;
  // e n u (m) | x y z (m, ECEF) | lat lon (deg) height (m), in file order.
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  int q = 0;
  int ns = 0;
  Eigen::Vector3d sd = Eigen::Vector3d::Zero();     // sde sdn sdu | sdx sdy sdz | sdn sde sdu
  Eigen::Vector3d cross = Eigen::Vector3d::Zero();  // signed roots: (0,1) (1,2) (2,0) of the sd axes
  double age_sec = 0.0;
  double ratio = 0.0;

  // Covariance in the sd axes' order (for llh: north, east, up), m^2: diagonal sd^2,
  // off-diagonal sign(cross) cross^2.
  Eigen::Matrix3d Covariance() const;
};

struct PosFile {
  PosFormat format = PosFormat::kEnu;
  PosTimeSystem time_system = PosTimeSystem::kGpst;
  std::vector<std::string> header;  // every '%' line, without the newline
  std::vector<PosRecord> records;
};

// Parses the text of a .pos file; `source_name` names it in errors ("file:line: ...").
PosFile ParseRtklibPos(const std::string& text, const std::string& source_name);
// Reads and parses a file; an unreadable file is an InputError naming it.
PosFile ReadRtklibPos(const std::string& path);

}  // namespace adt::io

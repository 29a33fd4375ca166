// Reader of u-blox UBX binary logs: frames are 0xB5 0x62, class, id, little-endian u16 length,
// payload, and the 8-bit Fletcher checksum CK_A CK_B over class..payload. Bytes that are not a
// valid frame (garbage, NMEA or RTCM interleaved, a frame whose checksum fails) are skipped byte by
// byte until the next sync pair; the count of skipped bytes is reported. A file that ends inside a
// frame is an error naming the byte offset.
//
// Decoded (u-blox F9 interface description): NAV-PVT (01 07: UTC date for the GPS week, fixType,
// flags gnssFixOK / carrSoln, numSV, lat/lon/height, hAcc/vAcc), NAV-HPPOSLLH (01 14: position
// with its high-precision parts, 1e-9 deg and 0.1 mm), NAV-COV (01 36: NED position covariance),
// NAV-RELPOSNED (01 3C, versions 0 and 1: relPosN/E/D in cm + HP parts in 0.1 mm, accN/E/D,
// flags gnssFixOK, relPosValid, carrSoln, isMoving, refPosMiss, refObsMiss). Messages of one
// navigation epoch share iTOW and are merged into one UbxEpoch. Other messages are counted.
//
//   UbxLog log = ReadUbx("ant1.ubx");          // throws adt::InputError "file: byte N: ..."
//   log.skipped_bytes;                          // resynchronisation after garbage
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geodesy.h"

namespace adt::io {

struct UbxEpoch {
  std::uint32_t itow_ms = 0;
  long offset = 0;          // byte offset of the epoch's first message
  double gpst_sec = 0.0;    // needs the week: from a NAV-PVT with a valid date (else NaN)
  // NAV-PVT
  bool has_pvt = false;
  int fix_type = 0;         // 0 none, 1 dead reckoning, 2 2-D, 3 3-D, 4 GNSS + DR, 5 time only
  bool gnss_fix_ok = false;
  int carr_soln = 0;        // 0 none, 1 float, 2 fixed (PVT or RELPOSNED flags)
  int num_sv = -1;
  GeodeticPoint position;   // from HPPOSLLH when present (hp_position), else from PVT
  bool hp_position = false;
  double h_acc_m = 0.0, v_acc_m = 0.0;
  // NAV-COV
  bool has_cov = false;
  Eigen::Matrix3d cov_ned_m2 = Eigen::Matrix3d::Zero();
  // NAV-RELPOSNED
  bool has_relpos = false;
  Eigen::Vector3d rel_ned_m = Eigen::Vector3d::Zero();   // rover - reference, reference's local NED
  Eigen::Vector3d acc_ned_m = Eigen::Vector3d::Zero();
  bool rel_gnss_fix_ok = false, rel_pos_valid = false, is_moving = false, ref_pos_miss = false, ref_obs_miss = false;
  int rel_carr_soln = 0;
};

struct UbxLog {
  std::vector<UbxEpoch> epochs;  // in stream order
  long frames = 0;
  long other_frames = 0;
  long skipped_bytes = 0;        // not part of any valid frame
  long bad_checksums = 0;
};

// True if the data starts with (or soon contains) a UBX sync pair followed by a valid frame.
bool LooksLikeUbx(const std::string& bytes);
UbxLog ParseUbx(const std::string& bytes, const std::string& source_name);
UbxLog ReadUbx(const std::string& path);

// Encodes one frame (sync, header, payload, checksum): for tests and tools.
std::string UbxFrame(std::uint8_t cls, std::uint8_t id, const std::string& payload);

}  // namespace adt::io

#include "io/ubx.h"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <limits>

#include "core/csv.h"
#include "core/error.h"

namespace adt::io {

namespace {

constexpr std::uint8_t kSync1 = 0xB5, kSync2 = 0x62;
constexpr std::uint8_t kNav = 0x01;
constexpr std::uint8_t kPvt = 0x07, kHpPosLlh = 0x14, kCov = 0x36, kRelPosNed = 0x3C;

void Fletcher(const unsigned char* p, std::size_t n, std::uint8_t* a, std::uint8_t* b) {
  std::uint8_t ca = 0, cb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ca = static_cast<std::uint8_t>(ca + p[i]);
    cb = static_cast<std::uint8_t>(cb + ca);
  }
  *a = ca;
  *b = cb;
}

template <class T>
T Le(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);  // x86/ARM little-endian hosts, as UBX
  return v;
}

[[noreturn]] void Fail(const std::string& src, long offset, const std::string& what) {
  throw InputError(src + ": byte " + std::to_string(offset) + ": " + what);
}

UbxEpoch& EpochFor(UbxLog* log, std::uint32_t itow, long offset) {
  if (log->epochs.empty() || log->epochs.back().itow_ms != itow) {
    UbxEpoch e;
    e.itow_ms = itow;
    e.offset = offset;
    e.gpst_sec = std::numeric_limits<double>::quiet_NaN();
    log->epochs.push_back(e);
  }
  return log->epochs.back();
}

void DecodePvt(const unsigned char* p, std::size_t n, long off, const std::string& src, UbxLog* log) {
  if (n != 92) Fail(src, off, "NAV-PVT payload is " + std::to_string(n) + " bytes, expected 92");
  UbxEpoch& e = EpochFor(log, Le<std::uint32_t>(p), off);
  e.has_pvt = true;
  const int year = Le<std::uint16_t>(p + 4), month = p[6], day = p[7], hour = p[8], minute = p[9], sec = p[10];
  const std::uint8_t valid = p[11];
  const double nano = Le<std::int32_t>(p + 16);
  e.fix_type = p[20];
  e.gnss_fix_ok = p[21] & 0x01;
  e.carr_soln = (p[21] >> 6) & 0x03;
  e.num_sv = p[23];
  if (!e.hp_position) {
    e.position.lon_deg = Le<std::int32_t>(p + 24) * 1e-7;
    e.position.lat_deg = Le<std::int32_t>(p + 28) * 1e-7;
    e.position.h_m = Le<std::int32_t>(p + 32) * 1e-3;
    e.h_acc_m = Le<std::uint32_t>(p + 40) * 1e-3;
    e.v_acc_m = Le<std::uint32_t>(p + 44) * 1e-3;
  }
  if ((valid & 0x03) == 0x03 && month >= 1 && month <= 12 && day >= 1 && day <= 31) {
    // The week from the UTC date; the time of week from iTOW (exact, no leap-second rounding).
    const double approx = GpstFromUtc(SecondsSinceGpsEpoch(year, month, day, hour, minute, sec + nano * 1e-9));
    const double tow = e.itow_ms * 1e-3;
    const double week = std::round((approx - tow) / kSecondsPerWeek);
    e.gpst_sec = week * kSecondsPerWeek + tow;
  }
}

void DecodeHpPosLlh(const unsigned char* p, std::size_t n, long off, const std::string& src, UbxLog* log) {
  if (n != 36) Fail(src, off, "NAV-HPPOSLLH payload is " + std::to_string(n) + " bytes, expected 36");
  UbxEpoch& e = EpochFor(log, Le<std::uint32_t>(p + 4), off);
  if (p[3] & 0x01) return;  // invalidLlh
  e.hp_position = true;
  e.position.lon_deg = Le<std::int32_t>(p + 8) * 1e-7 + static_cast<std::int8_t>(p[24]) * 1e-9;
  e.position.lat_deg = Le<std::int32_t>(p + 12) * 1e-7 + static_cast<std::int8_t>(p[25]) * 1e-9;
  e.position.h_m = Le<std::int32_t>(p + 16) * 1e-3 + static_cast<std::int8_t>(p[26]) * 1e-4;
  e.h_acc_m = Le<std::uint32_t>(p + 28) * 1e-4;
  e.v_acc_m = Le<std::uint32_t>(p + 32) * 1e-4;
}

void DecodeCov(const unsigned char* p, std::size_t n, long off, const std::string& src, UbxLog* log) {
  if (n != 64) Fail(src, off, "NAV-COV payload is " + std::to_string(n) + " bytes, expected 64");
  UbxEpoch& e = EpochFor(log, Le<std::uint32_t>(p), off);
  if (!p[5]) return;  // posCovValid
  const double nn = Le<float>(p + 16), ne = Le<float>(p + 20), nd = Le<float>(p + 24), ee = Le<float>(p + 28),
               ed = Le<float>(p + 32), dd = Le<float>(p + 36);
  e.has_cov = true;
  e.cov_ned_m2 << nn, ne, nd, ne, ee, ed, nd, ed, dd;
}

void DecodeRelPosNed(const unsigned char* p, std::size_t n, long off, const std::string& src, UbxLog* log) {
  const int version = n > 0 ? p[0] : -1;
  if (!((version == 0 && n == 40) || (version == 1 && n == 64))) {
    Fail(src, off, "NAV-RELPOSNED version " + std::to_string(version) + " with a " + std::to_string(n) +
                       "-byte payload is not supported (version 0: 40 bytes, version 1: 64 bytes)");
  }
  UbxEpoch& e = EpochFor(log, Le<std::uint32_t>(p + 4), off);
  e.has_relpos = true;
  const int hp = version == 1 ? 32 : 20, acc = version == 1 ? 36 : 24, flags_at = version == 1 ? 60 : 36;
  for (int i = 0; i < 3; ++i) {
    e.rel_ned_m[i] = Le<std::int32_t>(p + 8 + 4 * i) * 1e-2 + static_cast<std::int8_t>(p[hp + i]) * 1e-4;
    e.acc_ned_m[i] = Le<std::uint32_t>(p + acc + 4 * i) * 1e-4;
  }
  const std::uint32_t flags = Le<std::uint32_t>(p + flags_at);
  e.rel_gnss_fix_ok = flags & 0x01;
  e.rel_pos_valid = flags & 0x04;
  e.rel_carr_soln = (flags >> 3) & 0x03;
  e.is_moving = flags & 0x20;
  e.ref_pos_miss = flags & 0x40;
  e.ref_obs_miss = flags & 0x80;
}

bool ValidFrameAt(const unsigned char* d, std::size_t n, std::size_t i) {
  if (i + 8 > n || d[i] != kSync1 || d[i + 1] != kSync2) return false;
  const std::size_t len = Le<std::uint16_t>(d + i + 4);
  if (i + 8 + len > n) return false;
  std::uint8_t a, b;
  Fletcher(d + i + 2, 4 + len, &a, &b);
  return a == d[i + 6 + len] && b == d[i + 7 + len];
}

bool ValidFrameAfter(const unsigned char* d, std::size_t n, std::size_t from) {
  for (std::size_t j = from; j + 8 <= n; ++j) {
    if (ValidFrameAt(d, n, j)) return true;
  }
  return false;
}

}  // namespace

std::string UbxFrame(std::uint8_t cls, std::uint8_t id, const std::string& payload) {
  std::string f;
  f += static_cast<char>(kSync1);
  f += static_cast<char>(kSync2);
  f += static_cast<char>(cls);
  f += static_cast<char>(id);
  f += static_cast<char>(payload.size() & 0xFF);
  f += static_cast<char>((payload.size() >> 8) & 0xFF);
  f += payload;
  std::uint8_t a, b;
  Fletcher(reinterpret_cast<const unsigned char*>(f.data()) + 2, f.size() - 2, &a, &b);
  f += static_cast<char>(a);
  f += static_cast<char>(b);
  return f;
}

bool LooksLikeUbx(const std::string& bytes) {
  const auto* d = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t scan = std::min<std::size_t>(bytes.size(), 4096);
  for (std::size_t i = 0; i + 8 <= scan; ++i) {
    if (ValidFrameAt(d, bytes.size(), i)) return true;
  }
  return false;
}

UbxLog ParseUbx(const std::string& bytes, const std::string& src) {
  UbxLog log;
  const auto* d = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t n = bytes.size();
  std::size_t i = 0;
  while (i < n) {
    if (d[i] != kSync1 || i + 1 >= n || d[i + 1] != kSync2) {
      if (d[i] == kSync1 && i + 1 >= n) Fail(src, static_cast<long>(i), "file ends inside a frame (after the first sync byte)");
      ++log.skipped_bytes;
      ++i;
      continue;
    }
    if (i + 6 > n) Fail(src, static_cast<long>(i), "file ends inside a frame header");
    const std::size_t len = Le<std::uint16_t>(d + i + 4);
    if (i + 8 + len > n && ValidFrameAfter(d, n, i + 1)) {
      // A false sync pair whose length runs past the end: garbage, a real frame follows.
      ++log.skipped_bytes;
      ++i;
      continue;
    }
    if (i + 8 + len > n) {
      Fail(src, static_cast<long>(i), "file ends inside a frame (" + std::to_string(len) + "-byte payload, " +
                                          std::to_string(n - i - 6) + " bytes left)");
    }
    std::uint8_t a, b;
    Fletcher(d + i + 2, 4 + len, &a, &b);
    if (a != d[i + 6 + len] || b != d[i + 7 + len]) {
      // Not a frame after all (or a corrupted one): skip the sync byte and look again.
      ++log.bad_checksums;
      ++log.skipped_bytes;
      ++i;
      continue;
    }
    const std::uint8_t cls = d[i + 2], id = d[i + 3];
    const unsigned char* p = d + i + 6;
    const long off = static_cast<long>(i);
    ++log.frames;
    if (cls == kNav && id == kPvt) {
      DecodePvt(p, len, off, src, &log);
    } else if (cls == kNav && id == kHpPosLlh) {
      DecodeHpPosLlh(p, len, off, src, &log);
    } else if (cls == kNav && id == kCov) {
      DecodeCov(p, len, off, src, &log);
    } else if (cls == kNav && id == kRelPosNed) {
      DecodeRelPosNed(p, len, off, src, &log);
    } else {
      ++log.other_frames;
    }
    i += 8 + len;
  }
  // The GPS week comes from NAV-PVT; epochs without one take it from the nearest epoch that has it.
  double week_gpst = std::numeric_limits<double>::quiet_NaN();
  for (const UbxEpoch& e : log.epochs) {
    if (std::isfinite(e.gpst_sec)) {
      week_gpst = e.gpst_sec;
      break;
    }
  }
  for (UbxEpoch& e : log.epochs) {
    if (std::isfinite(e.gpst_sec)) {
      week_gpst = e.gpst_sec;
      continue;
    }
    if (!std::isfinite(week_gpst)) {
      Fail(src, e.offset, "no NAV-PVT with a valid UTC date in the file: the GPS week of iTOW is unknown");
    }
    const double tow = e.itow_ms * 1e-3;
    e.gpst_sec = std::round((week_gpst - tow) / kSecondsPerWeek) * kSecondsPerWeek + tow;
  }
  for (std::size_t k = 1; k < log.epochs.size(); ++k) {
    if (log.epochs[k].gpst_sec <= log.epochs[k - 1].gpst_sec) {
      Fail(src, log.epochs[k].offset, "time goes backwards (iTOW " + std::to_string(log.epochs[k].itow_ms) + " ms after " +
                                          std::to_string(log.epochs[k - 1].itow_ms) + " ms)");
    }
  }
  return log;
}

UbxLog ReadUbx(const std::string& path) { return ParseUbx(ReadTextFile(path), path); }

}  // namespace adt::io

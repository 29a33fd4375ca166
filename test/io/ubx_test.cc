#include "io/ubx.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/error.h"

namespace adt::io {
namespace {

class Payload {
 public:
  explicit Payload(std::size_t n) : b_(n, '\0') {}
  template <class T>
  Payload& Put(std::size_t at, T v) {
    std::memcpy(&b_[at], &v, sizeof v);
    return *this;
  }
  const std::string& str() const { return b_; }

 private:
  std::string b_;
};

constexpr std::uint32_t kItow = 475204200;  // ms: week 2300, Fri 12:00:04.2 GPST

std::string Pvt(std::uint32_t itow, int carr_soln) {
  Payload p(92);
  p.Put<std::uint32_t>(0, itow).Put<std::uint16_t>(4, 2024).Put<std::uint8_t>(6, 2).Put<std::uint8_t>(7, 9);
  p.Put<std::uint8_t>(8, 11).Put<std::uint8_t>(9, 59).Put<std::uint8_t>(10, 46).Put<std::uint8_t>(11, 0x07);  // UTC = GPST - 18 s
  p.Put<std::int32_t>(16, 200000000);
  p.Put<std::uint8_t>(20, 3).Put<std::uint8_t>(21, static_cast<std::uint8_t>(0x01 | (carr_soln << 6))).Put<std::uint8_t>(23, 21);
  p.Put<std::int32_t>(24, 1370000000).Put<std::int32_t>(28, 350000000).Put<std::int32_t>(32, 50123);
  p.Put<std::uint32_t>(40, 14).Put<std::uint32_t>(44, 20);
  return UbxFrame(0x01, 0x07, p.str());
}

std::string HpPosLlh(std::uint32_t itow) {
  Payload p(36);
  p.Put<std::uint32_t>(4, itow).Put<std::int32_t>(8, 1370000001).Put<std::int32_t>(12, 350000002).Put<std::int32_t>(16, 50123);
  p.Put<std::int8_t>(24, -7).Put<std::int8_t>(25, 9).Put<std::int8_t>(26, 4);
  p.Put<std::uint32_t>(28, 141).Put<std::uint32_t>(32, 203);
  return UbxFrame(0x01, 0x14, p.str());
}

std::string Cov(std::uint32_t itow) {
  Payload p(64);
  p.Put<std::uint32_t>(0, itow).Put<std::uint8_t>(5, 1);
  const float c[6] = {1e-4f, 2e-5f, -3e-5f, 4e-4f, 5e-6f, 9e-4f};
  for (int i = 0; i < 6; ++i) p.Put<float>(16 + 4 * i, c[i]);
  return UbxFrame(0x01, 0x36, p.str());
}

std::string RelPosNed(std::uint32_t itow, std::uint32_t flags) {
  Payload p(64);
  p.Put<std::uint8_t>(0, 1).Put<std::uint32_t>(4, itow);
  p.Put<std::int32_t>(8, 12).Put<std::int32_t>(12, -280).Put<std::int32_t>(16, 3);
  p.Put<std::int8_t>(32, 34).Put<std::int8_t>(33, -12).Put<std::int8_t>(34, -49);
  p.Put<std::uint32_t>(36, 40).Put<std::uint32_t>(40, 50).Put<std::uint32_t>(44, 120);
  p.Put<std::uint32_t>(60, flags);
  return UbxFrame(0x01, 0x3C, p.str());
}

TEST(Ubx, FrameChecksumIsFletcherOverClassToPayload) {
  // UBX-MON-VER poll: B5 62 0A 04 00 00 0E 34 (u-blox interface description example).
  EXPECT_EQ(UbxFrame(0x0A, 0x04, ""), std::string("\xB5\x62\x0A\x04\x00\x00\x0E\x34", 8));
}

TEST(Ubx, PvtHpPosLlhAndCovMergeIntoOneEpochWithHighPrecisionParts) {
  const UbxLog log = ParseUbx(Pvt(kItow, 2) + HpPosLlh(kItow) + Cov(kItow), "a.ubx");
  ASSERT_EQ(log.epochs.size(), 1u);
  const UbxEpoch& e = log.epochs[0];
  EXPECT_NEAR(e.gpst_sec, 2300 * 604800.0 + 475204.2, 5e-7);
  EXPECT_EQ(e.carr_soln, 2);
  EXPECT_TRUE(e.gnss_fix_ok);
  EXPECT_EQ(e.num_sv, 21);
  ASSERT_TRUE(e.hp_position);
  EXPECT_NEAR(e.position.lon_deg, 137.0000001 - 7e-9, 1e-12);
  EXPECT_NEAR(e.position.lat_deg, 35.0000002 + 9e-9, 1e-12);
  EXPECT_NEAR(e.position.h_m, 50.123 + 0.0004, 1e-9);
  EXPECT_NEAR(e.h_acc_m, 0.0141, 1e-12);
  ASSERT_TRUE(e.has_cov);
  EXPECT_FLOAT_EQ(static_cast<float>(e.cov_ned_m2(0, 2)), -3e-5f);
  EXPECT_FLOAT_EQ(static_cast<float>(e.cov_ned_m2(2, 0)), -3e-5f);
}

TEST(Ubx, RelPosNedHighPrecisionPartsAndFlags) {
  // gnssFixOK | relPosValid | carrSoln fixed (2 << 3) | isMoving | refObsMiss
  const std::uint32_t flags = 0x01 | 0x04 | (2u << 3) | 0x20 | 0x80;
  const UbxLog log = ParseUbx(Pvt(kItow, 2) + RelPosNed(kItow, flags), "r.ubx");
  ASSERT_EQ(log.epochs.size(), 1u);
  const UbxEpoch& e = log.epochs[0];
  ASSERT_TRUE(e.has_relpos);
  EXPECT_NEAR(e.rel_ned_m[0], 0.12 + 0.0034, 1e-12);
  EXPECT_NEAR(e.rel_ned_m[1], -2.80 - 0.0012, 1e-12);
  EXPECT_NEAR(e.rel_ned_m[2], 0.03 - 0.0049, 1e-12);
  EXPECT_NEAR(e.acc_ned_m[2], 0.012, 1e-12);
  EXPECT_TRUE(e.rel_pos_valid);
  EXPECT_EQ(e.rel_carr_soln, 2);
  EXPECT_TRUE(e.is_moving);
  EXPECT_TRUE(e.ref_obs_miss);
  EXPECT_FALSE(e.ref_pos_miss);
}

TEST(Ubx, GarbageBetweenFramesIsSkippedAndCounted) {
  const std::string garbage = "$GPGGA,junk*00\r\n\xB5\x62\x01";  // 19 bytes incl. a false sync pair
  const std::string data = "xyz" + Pvt(kItow, 1) + garbage + Pvt(kItow + 200, 1);
  const UbxLog log = ParseUbx(data, "g.ubx");
  EXPECT_EQ(log.epochs.size(), 2u);
  EXPECT_EQ(log.skipped_bytes, 3 + static_cast<long>(garbage.size()));
  EXPECT_NEAR(log.epochs[1].gpst_sec - log.epochs[0].gpst_sec, 0.2, 5e-7);  // GPST doubles resolve 2.4e-7 s
  EXPECT_TRUE(LooksLikeUbx(data));
}

TEST(Ubx, CorruptedFrameIsSkippedTruncatedFrameAndBackwardsTimeAreErrorsWithByteOffsets) {
  std::string bad = Pvt(kItow, 0);
  bad[30] ^= 0x55;  // payload byte: checksum fails, the frame is skipped
  const UbxLog log = ParseUbx(bad + Pvt(kItow + 200, 0), "c.ubx");
  EXPECT_EQ(log.epochs.size(), 1u);
  EXPECT_EQ(log.bad_checksums, 1);
  EXPECT_EQ(log.skipped_bytes, static_cast<long>(bad.size()));

  const std::string first = Pvt(kItow, 0);
  const std::string cut = first + Pvt(kItow + 200, 0).substr(0, 50);
  try {
    ParseUbx(cut, "t.ubx");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.ubx: byte " + std::to_string(first.size()) + ": file ends inside a frame"),
              std::string::npos) << e.what();
  }
  try {
    ParseUbx(first + Pvt(kItow - 200, 0), "b.ubx");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.ubx: byte " + std::to_string(first.size()) + ": time goes backwards"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adt::io

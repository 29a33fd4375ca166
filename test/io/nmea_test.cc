#include "io/nmea.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "core/error.h"

namespace adt::io {
namespace {

// "$" + body + "*hh" with the XOR checksum of the body.
std::string S(const std::string& body) {
  unsigned c = 0;
  for (char ch : body) c ^= static_cast<unsigned char>(ch);
  char buf[8];
  std::snprintf(buf, sizeof buf, "*%02X", c);
  return "$" + body + buf + "\r\n";
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseNmea(text, "r.nmea");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Nmea, GgaGstAndRmcGiveGpstPositionStatusAndSigmas) {
  const std::string text = S("GNRMC,120004.20,A,3500.0000000,N,13700.0000000,E,0.0,0.0,090224,,,R") +
                           S("GNGGA,120004.20,3500.6000000,N,13659.4000000,W,4,16,0.8,40.123,M,36.877,M,1.2,0001") +
                           S("GNGST,120004.20,0.01,0.02,0.01,45.0,0.012,0.034,0.056") +
                           S("GPGSV,3,1,12,01,40,083,46") +
                           S("GNGGA,120004.40,3500.6000000,S,13659.4000000,E,5,9,0.8,40.000,M,0.000,M,,") ;
  const NmeaLog log = ParseNmea(text, "r.nmea");
  ASSERT_EQ(log.fixes.size(), 2u);
  EXPECT_EQ(log.ignored_sentences, 1);
  const NmeaFix& a = log.fixes[0];
  EXPECT_EQ(a.line, 2);
  // 2024-02-09 12:00:04.2 UTC = GPS week 2300, tow 5 d 12 h 4.2 s + 18 s.
  EXPECT_NEAR(a.gpst_sec, 2300 * 604800.0 + 5 * 86400.0 + 12 * 3600.0 + 4.2 + 18.0, 1e-6);
  EXPECT_DOUBLE_EQ(a.position.lat_deg, 35.01);
  EXPECT_DOUBLE_EQ(a.position.lon_deg, -(136.0 + 59.4 / 60.0));
  EXPECT_DOUBLE_EQ(a.position.h_m, 40.123 + 36.877);
  EXPECT_EQ(a.quality, 4);
  EXPECT_EQ(a.num_satellites, 16);
  EXPECT_DOUBLE_EQ(a.age_sec, 1.2);
  ASSERT_TRUE(a.has_sd);
  EXPECT_DOUBLE_EQ(a.sd_neu_m[0], 0.012);
  EXPECT_DOUBLE_EQ(a.sd_neu_m[2], 0.056);
  const NmeaFix& b = log.fixes[1];
  EXPECT_EQ(b.quality, 5);
  EXPECT_LT(b.position.lat_deg, 0.0);
  EXPECT_FALSE(b.has_sd);
  EXPECT_NEAR(b.gpst_sec - a.gpst_sec, 0.2, 1e-6);
}

// RTKLIB's NMEA writer rounds the minutes after splitting off the degrees, so 35 deg can come
// out as 34 deg 60.0000000 min (seen in rnx2rtkp output); it must read as 35 deg, not be refused.
TEST(Nmea, SixtyMinutesAsRtklibPrintsThemAreTheNextDegree) {
  const NmeaLog log = ParseNmea(S("GNRMC,115942.00,A,3460.0000000,N,13700.0003943,E,0.01,0.00,090224,0.0,E,A,V") +
                                    S("GNGGA,115942.00,3460.0000000,N,13659.9999999,E,1,16,1.0,15.008,M,37.492,M,0.0,0000"),
                                "r.nmea");
  ASSERT_EQ(log.fixes.size(), 1u);
  EXPECT_DOUBLE_EQ(log.fixes[0].position.lat_deg, 35.0);
  EXPECT_DOUBLE_EQ(log.fixes[0].position.lon_deg, 136.0 + 59.9999999 / 60.0);
}

TEST(Nmea, ZdaDateAndMidnightRollover) {
  const std::string text = S("GPZDA,235959.80,31,12,2023,00,00") +
                           S("GPGGA,235959.80,3500.0,N,13700.0,E,1,7,1.0,0.0,M,0.0,M,,") +
                           S("GPGGA,000000.00,3500.0,N,13700.0,E,1,7,1.0,0.0,M,0.0,M,,");
  const NmeaLog log = ParseNmea(text, "z.nmea");
  ASSERT_EQ(log.fixes.size(), 2u);
  EXPECT_NEAR(log.fixes[1].gpst_sec - log.fixes[0].gpst_sec, 0.2, 1e-6);
  EXPECT_NEAR(log.fixes[1].gpst_sec, 2295 * 604800.0 + 86400.0 + 18.0, 1e-6);  // 2024-01-01 was a Monday of week 2295
}

TEST(Nmea, BadInputIsOneSentenceWithFileAndLine) {
  const std::string rmc = S("GPRMC,120000.00,A,3500.0,N,13700.0,E,0.0,0.0,090224,,,A");
  const std::string gga = S("GPGGA,120000.00,3500.0,N,13700.0,E,4,7,1.0,0.0,M,0.0,M,,");
  std::string bad_sum = gga;
  bad_sum[bad_sum.size() - 3] = bad_sum[bad_sum.size() - 3] == '0' ? '1' : '0';
  EXPECT_NE(ErrorOf(rmc + bad_sum).find("r.nmea:2: wrong checksum"), std::string::npos) << ErrorOf(rmc + bad_sum);
  EXPECT_NE(ErrorOf(rmc + gga.substr(0, 30) + "\n").find("r.nmea:2: sentence truncated"), std::string::npos);
  const std::string earlier = S("GPGGA,115959.00,3500.0,N,13700.0,E,4,7,1.0,0.0,M,0.0,M,,");
  EXPECT_NE(ErrorOf(rmc + gga + earlier).find("r.nmea:3: time goes backwards"), std::string::npos) << ErrorOf(rmc + gga + earlier);
  EXPECT_NE(ErrorOf(gga).find("r.nmea:1: no RMC or ZDA"), std::string::npos);
  EXPECT_NE(ErrorOf(rmc + "2300 475204.200 1 2 3\n").find("r.nmea:2: not an NMEA sentence"), std::string::npos);
  EXPECT_TRUE(LooksLikeNmea("\n" + gga));
  EXPECT_FALSE(LooksLikeNmea("% program : RTKLIB\n"));
}

}  // namespace
}  // namespace adt::io

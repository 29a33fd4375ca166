#include "io/importer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/csv.h"
#include "core/error.h"
#include "io/ubx.h"
#include "test/support/test_files.h"

namespace adt::io {
namespace {

const char* kLlhHeader =
    "% program   : RTKLIB ver.2.4.3\n"
    "%  GPST          latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)  sdne(m)  sdeu(m)  "
    "sdun(m) age(s)  ratio\n";
const char* kEnuHeader =
    "%  GPST          e-baseline(m)  n-baseline(m)  u-baseline(m)   Q  ns   sde(m)   sdn(m)   sdu(m)  sden(m)  "
    "sdnu(m)  sdue(m) age(s)  ratio\n";

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  WriteFileAtomic(path, text);
  return path;
}

std::string LlhLine(double tow, double lat, double lon, double h, int q) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "2300 %10.3f %14.9f %14.9f %10.4f %3d %3d %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %6.2f %6.1f\n", tow,
                lat, lon, h, q, 12, 0.01, 0.02, 0.03, 0.0, 0.0, 0.0, 0.0, 0.0);
  return buf;
}

std::string EnuLine(double tow, double e, double n, double u, int q) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "2300 %10.3f %14.4f %14.4f %14.4f %3d %3d %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %6.2f %6.1f\n", tow,
                e, n, u, q, 14, 0.004, 0.005, 0.010, 0.0, 0.0, 0.0, 0.2, 9.9);
  return buf;
}

std::string ErrorOf(const ImportOptions& o) {
  try {
    ImportLogs(o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Importer, NearestRecordWithinToleranceNeverInterpolatedAndStatusesMapped) {
  const std::string dir = adt::test::FreshTempDir("importer_grid");
  // Antenna 1 at 10 Hz with a 3 ms clock offset; antenna 2 skips an epoch and has one 40 ms off.
  std::string a1 = kLlhHeader, a2 = kLlhHeader;
  for (int k = 0; k < 5; ++k) a1 += LlhLine(100.003 + 0.1 * k, 35.0, 137.0, 50.0, k == 4 ? 6 : 1);
  a2 += LlhLine(100.0, 35.0, 137.00001, 50.0, 2) + LlhLine(100.240, 35.0, 137.00001, 50.0, 5) +
        LlhLine(100.3, 35.0, 137.00001, 50.0, 0);
  ImportOptions o;
  o.inputs = {ParseImportArgument(LogRole::kClas, "1=" + Write(dir, "a1.pos", a1)),
              ParseImportArgument(LogRole::kClas, "2=" + Write(dir, "a2.pos", a2))};
  const ImportResult r = ImportLogs(o);
  EXPECT_DOUBLE_EQ(r.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(r.tolerance_sec, 0.025);
  ASSERT_EQ(r.epochs.size(), 5u);
  EXPECT_NEAR(r.t0_gpst_sec, 2300 * 604800.0 + 100.0, 1e-6);
  EXPECT_EQ(r.epochs[0].clas[0].status, FixStatus::kFix);
  EXPECT_EQ(r.epochs[4].clas[0].status, FixStatus::kFloat);  // Q 6 (PPP)
  EXPECT_EQ(r.epochs[0].clas[1].status, FixStatus::kFloat);
  EXPECT_EQ(r.epochs[1].clas[1].status, FixStatus::kNone);    // no record near 100.1
  EXPECT_EQ(r.epochs[2].clas[1].status, FixStatus::kNone);    // 100.24 is 40 ms from 100.2: dropped, not moved
  EXPECT_EQ(r.epochs[3].clas[1].status, FixStatus::kNone);    // Q 0
  EXPECT_NE(r.report.find("1 farther than 0.025 s from it (dropped)"), std::string::npos) << r.report;
  // Origin = antenna 1's first position; antenna 2 is 1e-5 deg east: 0.9129 m.
  EXPECT_LT(r.epochs[0].clas[0].p_W.norm(), 1e-6);
  EXPECT_NEAR(r.epochs[0].clas[1].p_W.x(), 0.91290, 2e-4);
  // llh sd columns are n e u: in W (east, north, up) sde = 0.02 comes first.
  EXPECT_NEAR(r.epochs[0].clas[0].cov_W(0, 0), 0.02 * 0.02, 1e-9);
  EXPECT_NEAR(r.epochs[0].clas[0].cov_W(1, 1), 0.01 * 0.01, 1e-9);
  EXPECT_EQ(r.epochs[0].clas[0].num_satellites, 12);
}

TEST(Importer, BaselinesAreRotatedAtTheBasePositionAndReversedPairsNegated) {
  const std::string dir = adt::test::FreshTempDir("importer_rot");
  // Base antenna 1 is 10 km north of the origin: its local up is tilted north by 1.57e-3 rad.
  const GeodeticPoint origin{35.0, 137.0, 50.0};
  const double dlat = 0.09;  // ~10 km
  const std::string clas = std::string(kLlhHeader) + LlhLine(100.0, 35.0 + dlat, 137.0, 50.0, 1);
  const std::string mb = std::string(kEnuHeader) + EnuLine(100.0, 0.0, 0.0, 10.0, 1);
  ImportOptions o;
  o.origin_first = false;
  o.origin = origin;
  o.rate_hz = 1.0;
  o.inputs = {ParseImportArgument(LogRole::kClas, "1=" + Write(dir, "c1.pos", clas)),
              ParseImportArgument(LogRole::kMovingBase, "21=" + Write(dir, "mb21.pos", mb))};
  ImportResult r = ImportLogs(o);
  ASSERT_EQ(r.epochs.size(), 1u);
  // "21": base antenna 2 (no position of its own -> the origin's frame), b(2->1) negated into pair 1-2.
  const BaselineSolution& b = r.epochs[0].moving_base[0];
  EXPECT_EQ(b.status, FixStatus::kFix);
  EXPECT_DOUBLE_EQ(b.ratio, 9.9);
  EXPECT_DOUBLE_EQ(b.age_sec, 0.2);
  EXPECT_NEAR(b.b_W.z(), -10.0, 1e-12);
  EXPECT_NE(r.report.find("at the origin (no base position yet): 1"), std::string::npos) << r.report;
  // "12" with base antenna 1 known: rotated at antenna 1 (up tilts toward +north by |p| / R).
  o.inputs[1] = ParseImportArgument(LogRole::kMovingBase, "12=" + Write(dir, "mb12.pos", mb));
  r = ImportLogs(o);
  const Eigen::Vector3d b12 = r.epochs[0].moving_base[0].b_W;
  // Same longitude: the base's up axis is the origin's tilted north by exactly the latitude step.
  EXPECT_NEAR(b12.y() / 10.0, std::sin(dlat * M_PI / 180.0), 1e-12);
  EXPECT_NEAR(b12.x(), 0.0, 1e-12);
  EXPECT_NEAR(b12.norm(), 10.0, 1e-9);
}

TEST(Importer, UnknownMixedAndWrongFormatsAreOneSentenceNamingTheFile) {
  const std::string dir = adt::test::FreshTempDir("importer_bad");
  ImportOptions o;
  o.inputs = {ParseImportArgument(LogRole::kClas, "1=" + Write(dir, "x.txt", "time,lat,lon\n1,2,3\n"))};
  EXPECT_NE(ErrorOf(o).find("x.txt: unknown format"), std::string::npos) << ErrorOf(o);
  // A .pos with NMEA in its middle: the .pos parser names the line.
  const std::string mixed = std::string(kLlhHeader) + LlhLine(100.0, 35, 137, 50, 1) +
                            "$GPGGA,120000.00,3500.0,N,13700.0,E,4,7,1.0,0.0,M,0.0,M,,*5C\n";
  o.inputs = {ParseImportArgument(LogRole::kClas, "1=" + Write(dir, "m.pos", mixed))};
  EXPECT_NE(ErrorOf(o).find("m.pos:4: expected 15 columns"), std::string::npos) << ErrorOf(o);
  // Time going backwards in a .pos.
  const std::string back = std::string(kLlhHeader) + LlhLine(100.2, 35, 137, 50, 1) + LlhLine(100.1, 35, 137, 50, 1);
  o.inputs = {ParseImportArgument(LogRole::kClas, "1=" + Write(dir, "b.pos", back))};
  EXPECT_NE(ErrorOf(o).find("b.pos:4: time goes backwards"), std::string::npos) << ErrorOf(o);
  // A baseline file that is llh, a CLAS file that is enu.
  o.inputs = {ParseImportArgument(LogRole::kClas, "1=" + Write(dir, "ok.pos", std::string(kLlhHeader) + LlhLine(100, 35, 137, 50, 1))),
              ParseImportArgument(LogRole::kMovingBase, "12=" + dir + "/ok.pos")};
  EXPECT_NE(ErrorOf(o).find("ok.pos: a moving-base file must be RTKLIB enu output"), std::string::npos) << ErrorOf(o);
  o.inputs = {ParseImportArgument(LogRole::kClas, "1=" + Write(dir, "e.pos", std::string(kEnuHeader) + EnuLine(100, 1, 2, 3, 1)))};
  EXPECT_NE(ErrorOf(o).find("e.pos: a position file must be RTKLIB llh or xyz"), std::string::npos) << ErrorOf(o);
  // Arguments.
  EXPECT_THROW(ParseImportArgument(LogRole::kMovingBase, "15=a.pos"), InputError);
  EXPECT_THROW(ParseImportArgument(LogRole::kMovingBase, "11=a.pos"), InputError);
  EXPECT_THROW(ParseImportArgument(LogRole::kClas, "1"), InputError);
  EXPECT_THROW(ParseOrigin("35,137"), InputError);
  o.inputs = {ParseImportArgument(LogRole::kMovingBase, "12=a.pos"), ParseImportArgument(LogRole::kMovingBase, "2-1=b.pos")};
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("two files for mb21"), std::string::npos) << why;
}

TEST(Importer, UbxRoverFileGivesRelPosNedBaselinesWithTheDocumentedStatuses) {
  const std::string dir = adt::test::FreshTempDir("importer_ubx");
  auto relpos = [](std::uint32_t itow, std::uint32_t flags) {
    std::string p(64, '\0');
    p[0] = 1;
    std::memcpy(&p[4], &itow, 4);
    const std::int32_t n = 280, e = 0, d = -10;
    std::memcpy(&p[8], &n, 4);
    std::memcpy(&p[12], &e, 4);
    std::memcpy(&p[16], &d, 4);
    std::memcpy(&p[60], &flags, 4);
    return UbxFrame(0x01, 0x3C, p);
  };
  auto pvt = [](std::uint32_t itow) {
    std::string p(92, '\0');
    std::memcpy(&p[0], &itow, 4);
    const std::uint16_t y = 2024;
    std::memcpy(&p[4], &y, 2);
    p[6] = 2, p[7] = 9, p[8] = 11, p[9] = 59, p[10] = 46, p[11] = 0x07;
    return UbxFrame(0x01, 0x07, p);
  };
  const std::uint32_t ok = 0x01 | 0x04 | 0x20;
  std::string data;
  data += pvt(475204000) + relpos(475204000, ok | (2u << 3));
  data += pvt(475204200) + relpos(475204200, ok | (1u << 3));
  data += pvt(475204400) + relpos(475204400, ok | (2u << 3) | 0x40);  // refPosMiss: fix -> float
  data += pvt(475204600) + relpos(475204600, ok);                      // no carrier solution: none
  data += pvt(475204800) + relpos(475204800, 0x01 | (2u << 3) | 0x20);  // relPosValid clear: none
  ImportOptions o;
  o.origin_first = false;
  o.inputs = {ParseImportArgument(LogRole::kMovingBase, "12=" + Write(dir, "rover2.ubx", data))};
  const ImportResult r = ImportLogs(o);
  ASSERT_EQ(r.epochs.size(), 5u);
  EXPECT_DOUBLE_EQ(r.rate_hz, 5.0);
  const FixStatus want[5] = {FixStatus::kFix, FixStatus::kFloat, FixStatus::kFloat, FixStatus::kNone, FixStatus::kNone};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(r.epochs[k].moving_base[0].status, want[k]) << k;
  // NED (2.80, 0, -0.10) m -> ENU (0, 2.80, 0.10) in the origin's frame (base at the origin).
  EXPECT_NEAR((r.epochs[0].moving_base[0].b_W - Eigen::Vector3d(0, 2.8, 0.1)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace adt::io

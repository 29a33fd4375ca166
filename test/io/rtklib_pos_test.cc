#include "io/rtklib_pos.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/csv.h"
#include "core/error.h"
#include "sim/gnss_obs/moving_base_source.h"
#include "sim/gnss_obs/rinex.h"
#include "sim/gnss_obs/rtklib_runner.h"
#include "test/support/test_files.h"

namespace adt::io {
namespace {

const char* kEnuHeader =
    "% program   : RTKLIB ver.2.4.3\n"
    "% (e/n/u-baseline=WGS84,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of satellites)\n"
    "%  GPST          e-baseline(m)  n-baseline(m)  u-baseline(m)   Q  ns   sde(m)   sdn(m)   sdu(m)  sden(m)  "
    "sdnu(m)  sdue(m) age(s)  ratio\n";

TEST(RtklibPos, ParsesEnuWithSignedCrossTermsAgeAndRatio) {
  const std::string text = std::string(kEnuHeader) +
                           "2300 475204.200        -8.4305        -0.0003        -0.1764   1  16   0.0036   0.0037   "
                           "0.0103  -0.0014  -0.0051   0.0029   0.20   12.3\n";
  const PosFile pos = ParseRtklibPos(text, "a.pos");
  ASSERT_EQ(pos.records.size(), 1u);
  EXPECT_EQ(pos.format, PosFormat::kEnu);
  EXPECT_EQ(pos.time_system, PosTimeSystem::kGpst);
  EXPECT_EQ(pos.header.size(), 3u);
  const PosRecord& r = pos.records[0];
  EXPECT_EQ(r.line, 4);
  EXPECT_EQ(r.gps_week, 2300);
  EXPECT_DOUBLE_EQ(r.tow_sec, 475204.2);
  EXPECT_DOUBLE_EQ(r.value.x(), -8.4305);
  EXPECT_EQ(r.q, kPosQFix);
  EXPECT_EQ(r.ns, 16);
  EXPECT_DOUBLE_EQ(r.age_sec, 0.2);
  EXPECT_DOUBLE_EQ(r.ratio, 12.3);
  const Eigen::Matrix3d c = r.Covariance();
  EXPECT_DOUBLE_EQ(c(0, 0), 0.0036 * 0.0036);
  EXPECT_DOUBLE_EQ(c(2, 2), 0.0103 * 0.0103);
  EXPECT_DOUBLE_EQ(c(0, 1), -0.0014 * 0.0014);  // sden: negative root -> negative covariance
  EXPECT_DOUBLE_EQ(c(1, 2), -0.0051 * 0.0051);  // sdnu
  EXPECT_DOUBLE_EQ(c(2, 0), 0.0029 * 0.0029);   // sdue
  EXPECT_EQ(c, c.transpose());
}

TEST(RtklibPos, CalendarTimesBecomeWeekAndTimeOfWeek) {
  const std::string text =
      "%  GPST                  x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns   sdx(m)   sdy(m)   sdz(m)  sdxy(m)  "
      "sdyz(m)  sdzx(m) age(s)  ratio\n"
      "2024/02/09 12:00:04.200  -3825324.6110   3567172.0885   3637897.7101   5  16   3.8508   3.0798   2.5907  -3.2138 "
      "  2.3657  -2.6875   0.00    0.0\n";
  const PosFile pos = ParseRtklibPos(text, "b.pos");
  EXPECT_EQ(pos.format, PosFormat::kXyz);
  ASSERT_EQ(pos.records.size(), 1u);
  EXPECT_EQ(pos.records[0].gps_week, 2300);  // week 2300 began on 2024-02-04
  EXPECT_NEAR(pos.records[0].tow_sec, 5 * 86400.0 + 12 * 3600.0 + 4.2, 1e-9);
  EXPECT_EQ(pos.records[0].q, kPosQSingle);
}

TEST(RtklibPos, ErrorsNameFileAndLine) {
  auto message = [](const std::string& text) {
    try {
      ParseRtklibPos(text, "bad.pos");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string h = kEnuHeader;
  EXPECT_NE(message(h + "2300 475204.200 1 2 3 1 16\n").find("bad.pos:4: expected 15 columns"), std::string::npos);
  EXPECT_NE(message(h + "2300 475204.200 1 2 x 1 16 0 0 0 0 0 0 0 3\n").find("bad.pos:4: column 'position'"),
            std::string::npos);
  EXPECT_NE(message(h + "2300 475204.200 1 2 3 9 16 0 0 0 0 0 0 0 3\n").find("bad.pos:4: Q must be 0..6"),
            std::string::npos);
  EXPECT_NE(message("2300 475204.200 1 2 3 1 16 0 0 0 0 0 0 0 3\n").find("bad.pos:1: solution line before"),
            std::string::npos);
  EXPECT_THROW(ReadRtklibPos("/nonexistent/x.pos"), InputError);
}

// Real rnx2rtkp output, produced here: moving base (enu), single point (xyz and llh).
TEST(RtklibPos, ReadsRealRnx2rtkpOutputInEveryFormat) {
  using namespace gnss_obs;
  const std::string dir = adt::test::FreshTempDir("pos_real");
  ObservationOptions options;
  EmulationInputs in;
  in.rate_hz = 1.0;
  in.noise_scale = 0.0;
  std::vector<TruthSample> truths(5);
  for (std::size_t k = 0; k < truths.size(); ++k) {
    truths[k].t_sec = static_cast<double>(k);
    truths[k].p_WA_W = {Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(2.8, 0, 3), Eigen::Vector3d(-5, 0, 3),
                        Eigen::Vector3d(-1, 0, 3)};
  }
  options.body.clear();
  const ObservationSet obs = EmulateObservations(options, in, truths);
  WriteNavFile(dir + "/nav.rnx", obs.sky, obs.start);
  WriteObsFile(dir + "/ant1.obs", obs, 0);
  WriteObsFile(dir + "/ant2.obs", obs, 1);
  WriteFileAtomic(dir + "/mb.conf", RtklibOptionsText(options, RtklibMode::kMovingBase));
  const std::string spp = RtklibOptionsText(options, RtklibMode::kSingle);
  WriteFileAtomic(dir + "/xyz.conf", spp);
  std::string llh = spp;
  llh.replace(llh.find("out-solformat      =1"), 21, "out-solformat      =0");
  WriteFileAtomic(dir + "/llh.conf", llh);
  const std::string program = FindProgram("rnx2rtkp");
  RunRnx2rtkp(program, dir, "mb.conf", "nav.rnx", {{"mb.pos", "ant2.obs", "ant1.obs", "mb.log", "pair 1-2"}}, 1);
  RunRnx2rtkp(program, dir, "xyz.conf", "nav.rnx", {{"xyz.pos", "ant1.obs", "", "xyz.log", "antenna 1"}}, 1);
  RunRnx2rtkp(program, dir, "llh.conf", "nav.rnx", {{"llh.pos", "ant1.obs", "", "llh.log", "antenna 1"}}, 1);

  const PosFile mb = ReadRtklibPos(dir + "/mb.pos");
  EXPECT_EQ(mb.format, PosFormat::kEnu);
  ASSERT_EQ(mb.records.size(), 5u);
  for (const PosRecord& r : mb.records) {
    EXPECT_EQ(r.q, kPosQFix);
    EXPECT_NEAR(r.value.x(), 2.8, 0.002);  // rover 2 is 2.8 m east of base 1 (W ~ local ENU)
    EXPECT_NEAR(r.value.y(), 0.0, 0.002);
    EXPECT_NEAR(r.value.z(), 0.0, 0.002);
    EXPECT_GE(r.ratio, 3.0);
  }
  const PosFile xyz = ReadRtklibPos(dir + "/xyz.pos");
  const PosFile llh_pos = ReadRtklibPos(dir + "/llh.pos");
  EXPECT_EQ(xyz.format, PosFormat::kXyz);
  EXPECT_EQ(llh_pos.format, PosFormat::kLlh);
  ASSERT_EQ(xyz.records.size(), 5u);
  ASSERT_EQ(llh_pos.records.size(), 5u);
  const Geodetic g = EcefToGeodetic(xyz.records[0].value);
  EXPECT_NEAR(llh_pos.records[0].value.x(), g.lat_rad * 180.0 / kPi, 1e-8);
  EXPECT_NEAR(llh_pos.records[0].value.y(), g.lon_rad * 180.0 / kPi, 1e-8);
  EXPECT_NEAR(llh_pos.records[0].value.z(), g.h_m, 2e-3);
}

}  // namespace
}  // namespace adt::io

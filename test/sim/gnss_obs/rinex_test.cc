// RINEX writer <-> RTKLIB's reader: rnx2rtkp single point on noise-free observations written by
// our NAV and OBS writers must land on the true antenna (proves orbits, clocks, atmosphere, time
// tags, signs and column layout agree with RTKLIB), plus the NAV reader's round trip and errors.
#include "sim/gnss_obs/rinex.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/csv.h"
#include "core/error.h"
#include "io/rtklib_pos.h"
#include "sim/gnss_obs/rtklib_runner.h"
#include "test/support/test_files.h"

namespace adt::gnss_obs {
namespace {

namespace fs = std::filesystem;

std::vector<TruthSample> StaticTruth(std::size_t epochs, double rate_hz) {
  std::vector<TruthSample> truths(epochs);
  for (std::size_t k = 0; k < epochs; ++k) {
    TruthSample& t = truths[k];
    t.t_sec = k / rate_hz;
    t.p_WA_W = {Eigen::Vector3d(0.6, 0.0, 3.7), Eigen::Vector3d(3.4, 0.0, 3.7), Eigen::Vector3d(-5.6, 0.0, 3.5),
                Eigen::Vector3d(-1.4, 0.0, 3.5)};
    t.X_WF.translation() = Eigen::Vector3d(0.0, 0.0, 1.2);
    t.X_WR.translation() = Eigen::Vector3d(0.0, 0.0, 1.2);
  }
  return truths;
}

TEST(RinexNav, ReaderReadsWhatTheWriterWrote) {
  const Constellation sky = MakeConstellation(ConstellationOptions{}, GpsTime{2300, 474600.0}, 3);
  const Constellation back = ParseNavText(NavFileText(sky, GpsTime{2300, 474600.0}), "nav.rnx");
  ASSERT_EQ(back.ephemerides.size(), sky.ephemerides.size());
  for (std::size_t i = 0; i < sky.ephemerides.size(); ++i) {
    const Ephemeris& a = sky.ephemerides[i];
    const Ephemeris& b = back.ephemerides[i];
    EXPECT_EQ(a.sat, b.sat);
    EXPECT_EQ(a.week, b.week);
    EXPECT_EQ(a.codes, b.codes);
    const GpsTime t{2300, 475300.0};
    EXPECT_NEAR((SatPositionClock(a, t).r_ecef - SatPositionClock(b, t).r_ecef).norm(), 0.0, 1e-6);
    EXPECT_NEAR(SatPositionClock(a, t).clock_sec, SatPositionClock(b, t).clock_sec, 1e-15);
  }
  for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(back.klobuchar[i], sky.klobuchar[i]);
}

TEST(RinexNav, SelectionKeepsOneRecordPerSatelliteNearestTheStart) {
  Constellation sky = MakeConstellation(ConstellationOptions{}, GpsTime{2300, 474600.0}, 3);
  Constellation later = MakeConstellation(ConstellationOptions{}, GpsTime{2300, 478800.0}, 4);
  for (const Ephemeris& e : later.ephemerides) sky.ephemerides.push_back(e);
  const Constellation chosen = SelectEphemerides(sky, GpsTime{2300, 475200.0});
  ASSERT_EQ(chosen.ephemerides.size(), 54u);
  for (const Ephemeris& e : chosen.ephemerides) EXPECT_EQ(e.toe_sec, 474600.0) << e.sat.Name();
  // A user's NAV file drives the emulation.
  const std::string dir = test::FreshTempDir("rinex_user_nav");
  WriteNavFile(dir + "/user.rnx", later, GpsTime{2300, 478800.0});
  ObservationOptions options;
  options.nav_file = dir + "/user.rnx";
  options.start_tow_sec = 479000.0;
  EmulationInputs in;
  in.noise_scale = 0.0;
  const ObservationSet obs = EmulateObservations(options, in, StaticTruth(2, 10.0));
  EXPECT_EQ(obs.sky.ephemerides.size(), 54u);
  EXPECT_GE(obs.receivers[0][0].sats.size(), 12u);
}

TEST(RinexNav, BadFilesNameFileAndLine) {
  const Constellation sky = MakeConstellation(ConstellationOptions{}, GpsTime{2300, 474600.0}, 3);
  std::string text = NavFileText(sky, GpsTime{2300, 474600.0});
  // Corrupt sqrt(A) of the first record (line 6 + 2 = its third line).
  std::string bad = text;
  std::size_t pos = 0;
  for (int line = 1; line < 8; ++line) pos = bad.find('\n', pos) + 1;
  bad.replace(pos + 4 + 19 * 3, 19, "       not-a-number");
  try {
    ParseNavText(bad, "user.nav");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("user.nav:8:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseNavText("hello\n", "x.nav"), InputError);
  // A record cut short.
  EXPECT_THROW(ParseNavText(text.substr(0, text.size() - 100), "cut.nav"), InputError);
}

TEST(RinexRtklib, SinglePointOnNoiseFreeObservationsLandsOnTheAntenna) {
  const std::string dir = test::FreshTempDir("rinex_spp");
  ObservationOptions options;
  options.body.clear();
  options.clock_offset_max_sec = 1e-4;  // 30 km of clock: tags minus clock must still match
  EmulationInputs in;
  in.rate_hz = 1.0;
  in.noise_scale = 0.0;
  const std::vector<TruthSample> truths = StaticTruth(10, in.rate_hz);
  const ObservationSet obs = EmulateObservations(options, in, truths);
  WriteNavFile(dir + "/nav.rnx", obs.sky, obs.start);
  WriteObsFile(dir + "/ant1.obs", obs, 0);
  WriteFileAtomic(dir + "/spp.conf", RtklibOptionsText(options, RtklibMode::kSingle));
  RunRnx2rtkp(FindProgram("rnx2rtkp"), dir, "spp.conf", "nav.rnx", {{"ant1.pos", "ant1.obs", "", "ant1.log", "antenna 1"}}, 1);
  const io::PosFile pos = io::ReadRtklibPos(dir + "/ant1.pos");
  ASSERT_EQ(pos.format, io::PosFormat::kXyz);
  ASSERT_EQ(pos.records.size(), 10u);
  const Eigen::Vector3d truth = obs.ToEcef(truths[0].p_WA_W[0]);
  double worst_m = 0.0;
  for (const io::PosRecord& r : pos.records) {
    worst_m = std::max(worst_m, (r.value - truth).norm());
    EXPECT_EQ(r.q, io::kPosQSingle);
    EXPECT_GE(r.ns, 15);
    EXPECT_LT((r.value - truth).norm(), 0.005) << "epoch " << r.tow_sec << " off by " << (r.value - truth).transpose();
    // RTKLIB's time is the tag minus its clock estimate.
    EXPECT_NEAR(r.tow_sec, obs.start.tow_sec + (r.line - pos.records.front().line) - obs.receivers[0][0].clock_sec, 2e-3);
  }
  std::printf("single point on noise-free observations: worst error %.2f mm\n", worst_m * 1e3);
}

}  // namespace
}  // namespace adt::gnss_obs

// `adtbench import` end to end on files in the real formats: observation-level RINEX of four
// antennas -> the real rnx2rtkp (moving base enu for the six pairs, single point llh and NMEA per
// antenna) -> import -> gnss.csv -> estimate; and the layout check on a swapped antenna order.
#include "bench/import.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sys/wait.h>
#include <sstream>

#include "bench/commands.h"
#include "bench/layout_check.h"
#include "bench/pipeline.h"
#include "bench/scenario.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/geodesy.h"
#include "core/truck_state.h"
#include "bench/eval/run_files.h"
#include "io/gnss_csv.h"
#include "io/importer.h"
#include "io/nmea.h"
#include "io/rtklib_pos.h"
#include "sim/gnss_obs/observations.h"
#include "sim/gnss_obs/rinex.h"
#include "sim/gnss_obs/rtklib_runner.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

// A parked truck at zero articulation, heading east: W = front frame, joint at the origin.
std::array<Eigen::Vector3d, kNumAntennas> ParkedAntennas() {
  const AntennaLayout layout;
  return {layout.p_JA(0), layout.p_JA(1), layout.p_JA(2), layout.p_JA(3)};
}

struct RealLogs {
  std::string dir;
  GeodeticPoint origin;
};

// Runs rnx2rtkp once per test process (ctest runs each test in its own; a directory of its own
// keeps parallel tests apart).
const RealLogs& Logs() {
  static const RealLogs logs = [] {
    using namespace gnss_obs;
    RealLogs r;
    r.dir = adt::test::FreshTempDir(std::string("import_real_") +
                                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
    ObservationOptions options;
    options.body.clear();
    EmulationInputs in;
    in.rate_hz = 5.0;
    in.noise_scale = 0.0;
    std::vector<TruthSample> truths(10);
    for (std::size_t k = 0; k < truths.size(); ++k) {
      truths[k].t_sec = static_cast<double>(k) / in.rate_hz;
      truths[k].p_WA_W = ParkedAntennas();
    }
    const ObservationSet obs = EmulateObservations(options, in, truths);
    r.origin = {options.origin_lat_deg, options.origin_lon_deg, options.origin_height_m};
    WriteNavFile(r.dir + "/nav.rnx", obs.sky, obs.start);
    for (int a = 0; a < kNumAntennas; ++a) WriteObsFile(r.dir + "/ant" + std::to_string(a + 1) + ".obs", obs, a);
    WriteFileAtomic(r.dir + "/mb.conf", RtklibOptionsText(options, RtklibMode::kMovingBase));
    std::string llh = RtklibOptionsText(options, RtklibMode::kSingle);
    llh.replace(llh.find("out-solformat      =1"), 21, "out-solformat      =0");
    WriteFileAtomic(r.dir + "/llh.conf", llh);
    std::string nmea = llh;
    nmea.replace(nmea.find("out-solformat      =0"), 21, "out-solformat      =3");
    WriteFileAtomic(r.dir + "/nmea.conf", nmea);
    std::vector<RtklibJob> mb, spp, nm;
    for (int m = 0; m < kNumPairs; ++m) {
      const AntennaPair p = kPairs[m];
      const std::string name = "pair" + std::to_string(p.base + 1) + std::to_string(p.rover + 1);
      mb.push_back({name + ".pos", "ant" + std::to_string(p.rover + 1) + ".obs", "ant" + std::to_string(p.base + 1) + ".obs",
                    name + ".log", name});
    }
    for (int a = 1; a <= kNumAntennas; ++a) {
      const std::string s = std::to_string(a);
      spp.push_back({"ant" + s + ".pos", "ant" + s + ".obs", "", "ant" + s + ".log", "antenna " + s});
    }
    const std::string program = FindProgram("rnx2rtkp");
    RunRnx2rtkp(program, r.dir, "mb.conf", "nav.rnx", mb, 2);
    RunRnx2rtkp(program, r.dir, "llh.conf", "nav.rnx", spp, 2);
    nm.push_back({"ant1.nmea", "ant1.obs", "", "ant1n.log", "antenna 1"});
    RunRnx2rtkp(program, r.dir, "nmea.conf", "nav.rnx", nm, 1);
    return r;
  }();
  return logs;
}

std::string F(const std::string& name) { return Logs().dir + "/" + name; }

ImportArgs AllFiles(const std::string& clas_ext) {
  ImportArgs a;
  for (int i = 1; i <= 4; ++i) a.clas.push_back(std::to_string(i) + "=" + F("ant" + std::to_string(i) + clas_ext));
  for (const char* p : {"12", "13", "14", "23", "24", "34"}) a.mb.push_back(std::string(p) + "=" + F(std::string("pair") + p + ".pos"));
  a.quiet = true;
  return a;
}

TEST(Import, RnxToRtkpRoundTripReproducesTheBaselinesToThePrintedPrecision) {
  ImportArgs args = AllFiles(".pos");
  const RealLogs& logs = Logs();
  args.origin = std::to_string(logs.origin.lat_deg) + "," + std::to_string(logs.origin.lon_deg) + "," +
                std::to_string(logs.origin.h_m);
  args.out = F("gnss.csv");
  ASSERT_EQ(CommandImport(args), 0);
  const std::vector<GnssEpoch> log = io::ReadGnssCsv(args.out);
  ASSERT_EQ(log.size(), 10u);
  EXPECT_DOUBLE_EQ(log[1].t_sec, 0.2);
  const auto p = ParkedAntennas();
  const LocalFrame W(logs.origin);
  double worst_truth = 0.0, worst_printed = 0.0;
  for (int m = 0; m < kNumPairs; ++m) {
    const AntennaPair pr = kPairs[m];
    const io::PosFile pos = io::ReadRtklibPos(F("pair" + std::to_string(pr.base + 1) + std::to_string(pr.rover + 1) + ".pos"));
    // What the run's own conversion gives: the printed ENU rotated at the true base position.
    const Eigen::Matrix3d R = W.RotationFrom(EcefToGeodetic(W.R_WEcef().transpose() * p[pr.base] + GeodeticToEcef(logs.origin)));
    for (std::size_t k = 0; k < log.size(); ++k) {
      const BaselineSolution& b = log[k].moving_base[m];
      ASSERT_EQ(b.status, FixStatus::kFix) << PairLabel(m) << " epoch " << k;
      worst_truth = std::max(worst_truth, (b.b_W - (p[pr.rover] - p[pr.base])).norm());
      worst_printed = std::max(worst_printed, (b.b_W - R * pos.records[k].value).cwiseAbs().maxCoeff());
      EXPECT_GE(b.ratio, 3.0);
    }
  }
  std::printf("round trip: worst baseline error vs truth %.3f mm, vs the printed values rotated at the true base %.4f mm\n",
              worst_truth * 1e3, worst_printed * 1e3);
  EXPECT_LT(worst_truth, 0.001);
  EXPECT_LT(worst_printed, 0.5e-4);  // half the printed 0.1 mm
  // Single-point CLAS stand-ins land on the antennas within the noise-free single point's metre.
  EXPECT_EQ(log[0].clas[0].status, FixStatus::kSingle);
  EXPECT_LT((log[0].clas[2].p_W - p[2]).norm(), 1.0);

  // Without a reference: statuses, availability and the figures that need no truth; the method
  // whose input the log lacks is skipped with one line.
  EstimateArgs est;
  est.gnss_csv = args.out;
  est.out_dir = F("estimate");
  testing::internal::CaptureStdout();
  ASSERT_EQ(CommandEstimate(est), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("skipping method rtk_reference: the log has no reference-station RTK solutions\n"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(F("estimate/estimates.csv")));
  const std::string status = adt::test::ReadFileText(F("estimate/status.md"));
  EXPECT_NE(status.find("| moving base 3-4 | 100.0 | 0.0 | 0.0 | 0.0 |"), std::string::npos) << status;
  EXPECT_NE(status.find("| CLAS 1 | 0.0 | 0.0 | 100.0 | 0.0 |"), std::string::npos) << status;
  EXPECT_EQ(status.find("RTK"), std::string::npos) << status;  // not in the log
  // Availability counted from estimates.csv by hand: the table must agree with it.
  const CsvTable estimates = CsvTable::Read(F("estimate/estimates.csv"));
  const std::string availability = adt::test::ReadFileText(F("estimate/availability.md"));
  for (const char* method : {"clas_only", "proposed"}) {
    int epochs = 0, heading = 0;
    for (std::size_t r = 0; r < estimates.rows(); ++r) {
      if (estimates.Text(r, estimates.Column("method")) != method) continue;
      ++epochs;
      heading += estimates.Text(r, estimates.Column("heading_valid")) == "1";
    }
    char row[96];
    std::snprintf(row, sizeof row, "| %s | %d | %.1f |", method, epochs, 100.0 * heading / epochs);
    EXPECT_EQ(epochs, 10) << method;
    EXPECT_NE(availability.find(row), std::string::npos) << row << "\n" << availability;
  }
  EXPECT_EQ(availability.find("rtk_reference"), std::string::npos) << availability;
  for (const char* figure : {"log_trajectory.png", "log_angles.png", "log_status.png"}) {
    EXPECT_GT(fs::file_size(F(std::string("estimate/plots/") + figure)), 10000u) << figure;
  }
  EXPECT_FALSE(fs::exists(F("estimate/metrics.json")));  // nothing to score against
}

TEST(Import, OriginFirstIsTheFirstClasPositionOfAntennaOne) {
  ImportArgs args = AllFiles(".pos");
  io::ImportOptions o;
  for (const auto& a : args.clas) o.inputs.push_back(io::ParseImportArgument(io::LogRole::kClas, a));
  const io::ImportResult r = io::ImportLogs(o);
  const io::PosFile pos = io::ReadRtklibPos(F("ant1.pos"));
  EXPECT_DOUBLE_EQ(r.origin.lat_deg, pos.records[0].value.x());
  EXPECT_NEAR(r.origin.h_m, pos.records[0].value.z(), 1e-6);
  EXPECT_LT(r.epochs[0].clas[0].p_W.norm(), 1e-6);
  EXPECT_EQ(r.epochs[0].clas[0].num_satellites, pos.records[0].ns);  // written as gnss.csv clas1_ns
}

TEST(Import, RealRtklibNmeaParsesToTheSameFixesAsItsLlhOutput) {
  const io::NmeaLog nmea = io::ReadNmea(F("ant1.nmea"));
  const io::PosFile llh = io::ReadRtklibPos(F("ant1.pos"));
  ASSERT_EQ(nmea.fixes.size(), llh.records.size());
  for (std::size_t k = 0; k < nmea.fixes.size(); ++k) {
    const io::NmeaFix& f = nmea.fixes[k];
    const io::PosRecord& r = llh.records[k];
    EXPECT_NEAR(f.gpst_sec, GpstFromWeekTow(r.gps_week, r.tow_sec), 1e-6);  // UTC + 18 s leap seconds
    EXPECT_EQ(f.quality, 1);                                                 // single point
    EXPECT_NEAR(f.position.lat_deg, r.value.x(), 1e-8);                      // GGA prints 1e-7 minutes
    EXPECT_NEAR(f.position.lon_deg, r.value.y(), 1e-8);
    EXPECT_NEAR(f.position.h_m, r.value.z(), 2e-3);                          // altitude + separation, 0.001 m each
    EXPECT_EQ(f.num_satellites, r.ns);
  }
  // The importer takes NMEA for CLAS like .pos, mixed across files, and aligns UTC with GPST.
  ImportArgs args = AllFiles(".pos");
  args.clas[0] = "1=" + F("ant1.nmea");
  args.out = F("gnss_nmea.csv");
  ASSERT_EQ(CommandImport(args), 0);
  const std::vector<GnssEpoch> log = io::ReadGnssCsv(args.out);
  ASSERT_EQ(log.size(), 10u);
  for (const GnssEpoch& e : log) EXPECT_LT((e.clas[0].p_W - e.clas[1].p_W).norm(), 3.0);  // same epoch, 2.8 m apart
}

// Samples written by a real tool (Debian's rnx2rtkp): every number the parsers return is the
// number printed in the file, field by field (.pos enu and llh with week/TOW, NMEA GGA including
// RTKLIB's "3460.0000000" = 34 deg 60 min for 35 deg).
TEST(Import, RealToolSamplesParseToTheValuesPrintedInThem) {
  auto data_lines = [](const std::string& path, char comment) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(adt::test::ReadFileText(path));
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == comment) continue;
      std::istringstream fields(line);
      std::vector<std::string> f;
      for (std::string x; fields >> x;) f.push_back(x);
      rows.push_back(f);
    }
    return rows;
  };
  auto num = [](const std::string& t) { return std::strtod(t.c_str(), nullptr); };
  for (const char* file : {"pair12.pos", "ant1.pos"}) {
    const io::PosFile pos = io::ReadRtklibPos(F(file));
    const auto rows = data_lines(F(file), '%');
    ASSERT_EQ(rows.size(), pos.records.size()) << file;
    ASSERT_EQ(rows.size(), 10u) << file;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const auto& f = rows[k];
      const io::PosRecord& r = pos.records[k];
      ASSERT_EQ(f.size(), 15u) << file;  // week tow x3 Q ns sd x3 cross x3 age ratio
      EXPECT_EQ(r.gps_week, std::stoi(f[0]));
      EXPECT_EQ(r.tow_sec, num(f[1]));
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(r.value[i], num(f[2 + i])) << file << " line " << r.line;
        EXPECT_EQ(r.sd[i], num(f[7 + i])) << file << " line " << r.line;
        EXPECT_EQ(r.cross[i], num(f[10 + i])) << file << " line " << r.line;
      }
      EXPECT_EQ(r.q, std::stoi(f[5]));
      EXPECT_EQ(r.ns, std::stoi(f[6]));
      EXPECT_EQ(r.age_sec, num(f[13]));
      EXPECT_EQ(r.ratio, num(f[14]));
    }
  }
  const io::NmeaLog nmea = io::ReadNmea(F("ant1.nmea"));
  std::vector<std::vector<std::string>> gga;
  std::istringstream in(adt::test::ReadFileText(F("ant1.nmea")));
  for (std::string line; std::getline(in, line);) {
    if (line.find("GGA,") != 3) continue;
    std::vector<std::string> f;
    std::istringstream fields(line.substr(0, line.find('*')));
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    gga.push_back(f);
  }
  ASSERT_EQ(gga.size(), nmea.fixes.size());
  ASSERT_EQ(gga.size(), 10u);
  for (std::size_t k = 0; k < gga.size(); ++k) {
    const auto& f = gga[k];  // $xxGGA time lat N/S lon E/W quality ns hdop alt M sep M age station
    const double lat = (num(f[2].substr(0, 2)) + num(f[2].substr(2)) / 60.0) * (f[3] == "S" ? -1 : 1);
    const double lon = (num(f[4].substr(0, 3)) + num(f[4].substr(3)) / 60.0) * (f[5] == "W" ? -1 : 1);
    EXPECT_DOUBLE_EQ(nmea.fixes[k].position.lat_deg, lat) << f[2];
    EXPECT_DOUBLE_EQ(nmea.fixes[k].position.lon_deg, lon) << f[4];
    EXPECT_DOUBLE_EQ(nmea.fixes[k].position.h_m, num(f[9]) + num(f[11]));
    EXPECT_EQ(nmea.fixes[k].quality, std::stoi(f[6]));
    EXPECT_EQ(nmea.fixes[k].num_satellites, std::stoi(f[7]));
    EXPECT_EQ(nmea.fixes[k].age_sec, num(f[13]));
  }
  EXPECT_EQ(gga[0][2], "3460.0000000");  // the sample really has the 60-minute form
  EXPECT_DOUBLE_EQ(nmea.fixes[0].position.lat_deg, 35.0);
}

TEST(Import, LayoutCheckCatchesSwappedAntennasThreeAndFourOnRealPosFiles) {
  // The files of antennas 3 and 4 given the other way round (as a wrong cable or label would).
  ImportArgs args;
  args.quiet = true;
  auto label = [](int a) { return a == 3 ? 4 : a == 4 ? 3 : a; };
  for (int i = 1; i <= 4; ++i) args.clas.push_back(std::to_string(label(i)) + "=" + F("ant" + std::to_string(i) + ".pos"));
  for (const char* p : {"12", "13", "14", "23", "24", "34"}) {
    args.mb.push_back(std::to_string(label(p[0] - '0')) + std::to_string(label(p[1] - '0')) + "=" + F(std::string("pair") + p + ".pos"));
  }
  args.out = F("swapped.csv");
  try {
    CommandImport(args);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pair 1-3 measures 2.010 m"), std::string::npos) << what;
    EXPECT_NE(what.find("antennas 3 and 4 look swapped"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(args.out));
  args.force = true;
  EXPECT_EQ(CommandImport(args), 0);
  EstimateArgs est;
  est.gnss_csv = args.out;
  est.out_dir = F("estimate_swapped");
  EXPECT_THROW(CommandEstimate(est), InputError);
}

// estimate --reference on a run's own gnss.csv and truth.csv evaluates exactly like the run did,
// and `adtbench plot` works on its output directory.
TEST(Import, EstimateWithReferenceReproducesTheRunsMetricsAndCanBePlotted) {
  const std::string dir = adt::test::FreshTempDir("estimate_reference");
  const Scenario s = LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/figure8.yaml",
                                      {"duration_sec=20", "output.plots=false"});
  RunConfig config;
  config.out_dir = dir + "/run";
  RunScenario(s, config);
  const std::string yaml = dir + "/run/resolved_scenario.yaml";
  EstimateArgs est;
  est.gnss_csv = dir + "/run/gnss.csv";
  est.reference = dir + "/run/truth.csv";
  est.truck_yaml = yaml;
  est.out_dir = dir + "/est";
  ASSERT_EQ(CommandEstimate(est), 0);
  EXPECT_EQ(adt::test::ReadFileText(dir + "/est/metrics.json"), adt::test::ReadFileText(dir + "/run/metrics.json"));
  EXPECT_EQ(adt::test::ReadFileText(dir + "/est/estimates.csv"), adt::test::ReadFileText(dir + "/run/estimates.csv"));
  EXPECT_EQ(adt::test::ReadFileText(dir + "/est/summary.md"), adt::test::ReadFileText(dir + "/run/summary.md"));
  EXPECT_TRUE(fs::exists(dir + "/est/resolved_scenario.yaml"));
  EXPECT_EQ(CommandPlot(dir + "/est"), 0);
  EXPECT_TRUE(fs::exists(dir + "/est/plots"));
  EXPECT_FALSE(fs::is_empty(dir + "/est/plots"));
}

// estimate --reference rtk: the reference is the four antennas' RTK fixes through
// core/truck_state, the RTK method is skipped (it would be scored against its own input), and the
// proposed method's error against it is the reference's own error against truth (RTK noise,
// ~10x the proposed method's). The same reference read from another gnss.csv gives the same
// metrics.
TEST(Import, EstimateAgainstReferenceStationRtkUsesTheFourFixedAntennas) {
  const std::string dir = adt::test::FreshTempDir("estimate_rtk_reference");
  const Scenario s = LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/figure8.yaml",
                                      {"duration_sec=20", "output.plots=false"});
  RunConfig config;
  config.out_dir = dir + "/run";
  RunScenario(s, config);
  EstimateArgs est;
  est.gnss_csv = dir + "/run/gnss.csv";
  est.reference = "rtk";
  est.truck_yaml = dir + "/run/resolved_scenario.yaml";
  est.out_dir = dir + "/est";
  testing::internal::CaptureStdout();
  ASSERT_EQ(CommandEstimate(est), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("skipping method rtk_reference: it uses reference-station RTK, which is the reference\n"), std::string::npos)
      << out;

  // The reference rows: exactly the epochs with four RTK fixes, and truck_state of their positions.
  const std::vector<GnssEpoch> log = io::ReadGnssCsv(est.gnss_csv);
  const std::vector<TruthSample> truth = eval::ReadTruthCsv(dir + "/run/truth.csv");
  const std::vector<TruthSample> reference = eval::ReadTruthCsv(dir + "/est/truth.csv");
  std::size_t expected_rows = 0, k_ref = 0;
  double sum_sq_ref_heading_deg = 0.0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    bool all_fix = true;
    std::array<Eigen::Vector3d, kNumAntennas> p;
    for (int a = 0; a < kNumAntennas; ++a) {
      all_fix &= log[k].rtk[a].status == FixStatus::kFix;
      p[a] = log[k].rtk[a].p_W;
    }
    if (!all_fix) continue;
    ++expected_rows;
    ASSERT_LT(k_ref, reference.size());
    const TruthSample& r = reference[k_ref++];
    const TruckState ts = TruckStateFromAntennas(p, s.truck.antennas, ControlPointRotation::kYawTilt);
    EXPECT_DOUBLE_EQ(r.t_sec, log[k].t_sec);
    EXPECT_NEAR(r.heading_rad, ts.heading_rad, 1e-12);
    EXPECT_NEAR(r.articulation_rad, ts.articulation_rad, 1e-12);
    EXPECT_LT((r.p_WC_W - ts.p_WC_W).norm(), 1e-9);
    const double d = (r.heading_rad - truth[k].heading_rad) * 180.0 / M_PI;
    sum_sq_ref_heading_deg += d * d;
  }
  ASSERT_GT(expected_rows, 100u);
  EXPECT_EQ(reference.size(), expected_rows);
  const double ref_rms_deg = std::sqrt(sum_sq_ref_heading_deg / static_cast<double>(expected_rows));
  auto metric = [](const std::string& csv, const std::string& key) {
    const CsvTable t = CsvTable::Read(csv);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (t.Text(r, 0) == key) return t.Number(r, 1);
    }
    ADD_FAILURE() << "no " << key << " in " << csv;
    return 0.0;
  };
  const double proposed_rms_deg = metric(dir + "/est/metrics.csv", "truth.proposed.heading_deg.rms");
  const double proposed_true_rms_deg = metric(dir + "/run/metrics.csv", "truth.proposed.heading_deg.rms");
  std::printf("heading RMS: RTK reference vs truth %.4f deg, proposed vs RTK reference %.4f deg, proposed vs truth %.4f deg\n",
              ref_rms_deg, proposed_rms_deg, proposed_true_rms_deg);
  // Independent errors add in quadrature: sqrt(ref^2 + proposed^2) within 20 %.
  const double expected = std::hypot(ref_rms_deg, proposed_true_rms_deg);
  EXPECT_NEAR(proposed_rms_deg, expected, 0.2 * expected);
  EXPECT_EQ(adt::test::ReadFileText(dir + "/est/estimates.csv").find("rtk_reference"), std::string::npos);
  EXPECT_EQ(CommandPlot(dir + "/est"), 0);

  // The same RTK from a separate gnss.csv (as `import --rtk` of the reference receivers writes).
  est.reference = dir + "/run/gnss.csv";
  est.out_dir = dir + "/est_file";
  testing::internal::CaptureStdout();
  ASSERT_EQ(CommandEstimate(est), 0);
  testing::internal::GetCapturedStdout();
  EXPECT_EQ(adt::test::ReadFileText(dir + "/est_file/metrics.json"), adt::test::ReadFileText(dir + "/est/metrics.json"));

  // Estimating again without a reference into the same directory leaves no stale evaluation.
  est.reference.clear();
  est.out_dir = dir + "/est";
  testing::internal::CaptureStdout();
  ASSERT_EQ(CommandEstimate(est), 0);
  testing::internal::GetCapturedStdout();
  for (const char* stale : {"metrics.json", "summary.md", "truth.csv", "plots/errors_vs_time.png"}) {
    EXPECT_FALSE(fs::exists(dir + "/est/" + stale)) << stale;
  }
  EXPECT_TRUE(fs::exists(dir + "/est/availability.md"));

  // A log without RTK cannot be its own reference: one sentence saying what to do.
  est.gnss_csv = F("gnss.csv");
  est.truck_yaml.clear();
  est.reference = "rtk";
  est.out_dir = dir + "/est_none";
  ImportArgs args = AllFiles(".pos");
  args.out = est.gnss_csv;
  ASSERT_EQ(CommandImport(args), 0);
  try {
    CommandEstimate(est);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--reference rtk: no epoch has all four antennas' reference-station RTK fixed "
                                         "(import them with --rtk 1=FILE .. --rtk 4=FILE)"),
              std::string::npos) << e.what();
  }
}

#ifdef ADTBENCH_EXE
// Bad input through the binary, on copies of the real samples: one sentence on stderr naming the
// file and line, exit status 2, and no output file.
TEST(Import, BadRealFilesAreOneSentenceWithFileAndLineAndExitTwo) {
  const std::string dir = adt::test::FreshTempDir("import_bad_cli");
  auto run = [&](const std::string& args, std::string* err) {
    const int status = std::system((std::string(ADTBENCH_EXE) + " " + args + " >/dev/null 2>" + dir + "/err").c_str());
    *err = adt::test::ReadFileText(dir + "/err");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  auto lines_of = [](const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) {
      if (!l.empty() && l.back() == '\r') l.pop_back();  // RTKLIB ends NMEA sentences with CRLF
      lines.push_back(l);
    }
    return lines;
  };
  auto write_lines = [](const std::string& path, const std::vector<std::string>& lines) {
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    WriteFileAtomic(path, text);
  };
  std::string base;
  for (int i = 1; i <= 4; ++i) base += " --clas " + std::to_string(i) + "=" + F("ant" + std::to_string(i) + ".pos");
  for (const char* p : {"13", "14", "23", "24", "34"}) base += std::string(" --mb ") + p + "=" + F(std::string("pair") + p + ".pos");
  std::string err;
  {  // A .pos data line cut short.
    auto lines = lines_of(adt::test::ReadFileText(F("pair12.pos")));
    std::size_t k = 0;
    while (lines[k][0] == '%') ++k;
    lines[k + 3] = lines[k + 3].substr(0, 40);
    write_lines(dir + "/cut.pos", lines);
    EXPECT_EQ(run("import" + base + " --mb 12=" + dir + "/cut.pos --out " + dir + "/g1.csv", &err), 2);
    EXPECT_EQ(err.rfind("adtbench: " + dir + "/cut.pos:" + std::to_string(k + 4) + ": ", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(dir + "/g1.csv"));
  }
  {  // An NMEA sentence whose checksum does not match.
    auto lines = lines_of(adt::test::ReadFileText(F("ant1.nmea")));
    lines[3][lines[3].size() - 1] = lines[3].back() == '0' ? '1' : '0';
    write_lines(dir + "/sum.nmea", lines);
    EXPECT_EQ(run("import --clas 1=" + dir + "/sum.nmea --out " + dir + "/g2.csv", &err), 2);
    EXPECT_NE(err.find(dir + "/sum.nmea:4: wrong checksum"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
  {  // Not a receiver log at all.
    WriteFileAtomic(dir + "/notes.txt", "antenna 1 was on the cab\n");
    EXPECT_EQ(run("import --clas 1=" + dir + "/notes.txt --out " + dir + "/g3.csv", &err), 2);
    EXPECT_NE(err.find(dir + "/notes.txt: unknown format"), std::string::npos) << err;
  }
  {  // estimate on a gnss.csv whose pair is written base-last.
    ImportArgs good = AllFiles(".pos");
    good.out = dir + "/good.csv";
    ASSERT_EQ(CommandImport(good), 0);
    auto lines = lines_of(adt::test::ReadFileText(good.out));
    ASSERT_FALSE(lines.empty());
    for (std::size_t p = lines[0].find("mb12_"); p != std::string::npos; p = lines[0].find("mb12_", p)) lines[0].replace(p, 4, "mb21");
    write_lines(dir + "/mb21.csv", lines);
    EXPECT_EQ(run("estimate " + dir + "/mb21.csv --out " + dir + "/est", &err), 2);
    EXPECT_NE(err.find(dir + "/mb21.csv:1: unknown column 'mb21_e_m'"), std::string::npos) << err;
    EXPECT_NE(err.find("did you mean 'mb12_e_m'?"), std::string::npos) << err;
  }
}
#endif

}  // namespace
}  // namespace adt::bench

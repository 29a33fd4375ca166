#include "bench/eval/run_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "test/support/test_files.h"
#include "core/rng.h"

namespace adt::eval {
namespace {

namespace fs = std::filesystem;
using adt::test::FreshTempDir;
using adt::test::ReadFileText;

// Samples with every array member explicitly zero (core/types.h zeroes them too since the bug
// this file's first version found; kept explicit so the tests do not depend on it).
TruthSample ZeroTruth(double t_sec = 0.0) {
  TruthSample s;
  s.t_sec = t_sec;
  for (auto& p : s.p_WA_W) p.setZero();
  return s;
}

StateEstimate ZeroEstimate(double t_sec = 0.0) {
  StateEstimate e;
  e.t_sec = t_sec;
  for (auto& p : e.p_WA_W) p.setZero();
  return e;
}

Eigen::Vector3d RandomVector(RandomStream& rng, double scale) {
  return Eigen::Vector3d(rng.Normal(0, scale), rng.Normal(0, scale), rng.Normal(0, scale));
}

Eigen::Isometry3d RandomPose(RandomStream& rng) {
  Eigen::Quaterniond q(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal());
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = RandomVector(rng, 100.0);
  return X;
}

TruthSample RandomTruth(RandomStream& rng, double t_sec) {
  TruthSample s;
  s.t_sec = t_sec;
  s.X_WF = RandomPose(rng);
  s.X_WR = RandomPose(rng);
  s.articulation_rad = rng.Uniform(-0.8, 0.8);
  s.heading_rad = rng.Uniform(-3.2, 3.2);
  s.heading_rear_rad = rng.Uniform(-3.2, 3.2);
  for (auto& p : s.p_WA_W) p = RandomVector(rng, 50.0);
  s.p_WC_W = RandomVector(rng, 50.0);
  s.v_WF_W = RandomVector(rng, 3.0);
  s.speed_mps = rng.Normal(0, 3.0);
  s.antenna_azimuth_12_rad = rng.Uniform(-3.2, 3.2);
  s.antenna_azimuth_diff_rad = rng.Uniform(-3.2, 3.2);
  return s;
}

StateEstimate RandomEstimate(RandomStream& rng, double t_sec) {
  StateEstimate e;
  e.t_sec = t_sec;
  for (int i = 0; i < kNumAntennas; ++i) {
    e.p_WA_W[i] = RandomVector(rng, 50.0);
    e.antenna_valid[i] = rng.Bernoulli(0.5);
  }
  e.heading_valid = rng.Bernoulli(0.5);
  e.articulation_valid = rng.Bernoulli(0.5);
  e.control_point_valid = rng.Bernoulli(0.5);
  e.heading_rad = rng.Uniform(-3.2, 3.2);
  e.articulation_rad = rng.Uniform(-0.8, 0.8);
  e.p_WC_W = RandomVector(rng, 50.0);
  e.heading_var_rad2 = rng.Exponential(1e-6);
  e.articulation_var_rad2 = rng.Exponential(1e-6);
  e.cov_WC_W = Eigen::Matrix3d::NullaryExpr([&rng](Eigen::Index, Eigen::Index) { return rng.Normal(0, 1e-3); });
  e.report.iterations = static_cast<int>(rng.UniformInt(20));
  e.report.initial_cost = rng.Exponential(10.0);
  e.report.final_cost = rng.Exponential(1.0);
  e.report.termination = static_cast<SolveTermination>(rng.UniformInt(4));
  e.report.solve_time_us = 12.5;  // never written: reads back as 0
  for (auto& v : e.clas_verdict) v = static_cast<FactorVerdict>(rng.UniformInt(4));
  for (auto& v : e.moving_base_verdict) v = static_cast<FactorVerdict>(rng.UniformInt(4));
  for (auto& v : e.length_verdict) v = static_cast<FactorVerdict>(rng.UniformInt(4));
  for (auto& v : e.rtk_verdict) v = static_cast<FactorVerdict>(rng.UniformInt(4));
  e.antenna_azimuth_12_rad = rng.Uniform(-3.2, 3.2);
  e.antenna_azimuth_diff_rad = rng.Bernoulli(0.5) ? rng.Uniform(-3.2, 3.2) : std::nan("");
  return e;
}

void ExpectSameTruth(const TruthSample& a, const TruthSample& b) {
  EXPECT_EQ(a.t_sec, b.t_sec);
  EXPECT_TRUE(a.X_WF.matrix() == b.X_WF.matrix());
  EXPECT_TRUE(a.X_WR.matrix() == b.X_WR.matrix());
  EXPECT_EQ(a.articulation_rad, b.articulation_rad);
  EXPECT_EQ(a.heading_rad, b.heading_rad);
  EXPECT_EQ(a.heading_rear_rad, b.heading_rear_rad);
  for (int i = 0; i < kNumAntennas; ++i) EXPECT_TRUE(a.p_WA_W[i] == b.p_WA_W[i]);
  EXPECT_TRUE(a.p_WC_W == b.p_WC_W);
  EXPECT_TRUE(a.v_WF_W == b.v_WF_W);
  EXPECT_EQ(a.speed_mps, b.speed_mps);
  EXPECT_EQ(a.antenna_azimuth_12_rad, b.antenna_azimuth_12_rad);
  EXPECT_EQ(a.antenna_azimuth_diff_rad, b.antenna_azimuth_diff_rad);
}

void ExpectSameEstimate(const StateEstimate& a, const StateEstimate& b) {
  EXPECT_EQ(a.t_sec, b.t_sec);
  for (int i = 0; i < kNumAntennas; ++i) {
    EXPECT_TRUE(a.p_WA_W[i] == b.p_WA_W[i]);
    EXPECT_EQ(a.antenna_valid[i], b.antenna_valid[i]);
  }
  EXPECT_EQ(a.heading_valid, b.heading_valid);
  EXPECT_EQ(a.articulation_valid, b.articulation_valid);
  EXPECT_EQ(a.control_point_valid, b.control_point_valid);
  EXPECT_EQ(a.heading_rad, b.heading_rad);
  EXPECT_EQ(a.articulation_rad, b.articulation_rad);
  EXPECT_TRUE(a.p_WC_W == b.p_WC_W);
  EXPECT_EQ(a.heading_var_rad2, b.heading_var_rad2);
  EXPECT_EQ(a.articulation_var_rad2, b.articulation_var_rad2);
  EXPECT_TRUE(a.cov_WC_W == b.cov_WC_W);
  EXPECT_EQ(a.report.iterations, b.report.iterations);
  EXPECT_EQ(a.report.initial_cost, b.report.initial_cost);
  EXPECT_EQ(a.report.final_cost, b.report.final_cost);
  EXPECT_EQ(a.report.termination, b.report.termination);
  EXPECT_EQ(a.clas_verdict, b.clas_verdict);
  EXPECT_EQ(a.moving_base_verdict, b.moving_base_verdict);
  EXPECT_EQ(a.length_verdict, b.length_verdict);
  EXPECT_EQ(a.rtk_verdict, b.rtk_verdict);
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };  // NaN: not computed
  EXPECT_TRUE(same(a.antenna_azimuth_12_rad, b.antenna_azimuth_12_rad));
  EXPECT_TRUE(same(a.antenna_azimuth_diff_rad, b.antenna_azimuth_diff_rad));
}

TEST(TruthCsv, RoundTripIsBitExactAndByteIdentical) {
  const std::string dir = FreshTempDir("adt_eval_run_files_truth");
  RandomStream rng(7, "truth");
  std::vector<TruthSample> samples;
  for (int k = 0; k < 200; ++k) samples.push_back(RandomTruth(rng, 0.05 * k + 1e-13 * k));
  for (const std::string name : {"a.csv", "b.csv"}) {
    TruthCsvWriter w(dir + "/" + name);
    for (const auto& s : samples) w.Write(s);
    w.Commit();
  }
  EXPECT_EQ(ReadFileText(dir + "/a.csv"), ReadFileText(dir + "/b.csv"));
  const std::vector<TruthSample> back = ReadTruthCsv(dir + "/a.csv");
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) ExpectSameTruth(samples[k], back[k]);
}

TEST(TruthCsv, YawPitchRollColumnsDescribeThePose) {
  TruthSample s = ZeroTruth();
  s.X_WF.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  const std::string path = FreshTempDir("adt_eval_run_files_ypr") + "/truth.csv";
  TruthCsvWriter w(path);
  w.Write(s);
  w.Commit();
  const CsvTable t = CsvTable::Read(path);
  EXPECT_NEAR(t.Number(0, t.Column("f_yaw_rad")), 0.3, 1e-12);
  EXPECT_NEAR(t.Number(0, t.Column("f_pitch_rad")), -0.1, 1e-12);
  EXPECT_NEAR(t.Number(0, t.Column("f_roll_rad")), 0.05, 1e-12);
  EXPECT_NEAR(t.Number(0, t.Column("r_yaw_rad")), 0.0, 1e-15);
}

TEST(EstimatesCsv, RoundTripIsBitExactWithInterleavedMethods) {
  const std::string path = FreshTempDir("adt_eval_run_files_estimates") + "/estimates.csv";
  RandomStream rng(7, "estimates");
  const std::vector<std::string> methods = {"clas_only", "proposed", "rtk_reference"};
  std::vector<std::vector<StateEstimate>> written(3);
  {
    EstimatesCsvWriter w(path);
    for (int k = 0; k < 100; ++k) {
      for (int m = 0; m < 3; ++m) {
        written[m].push_back(RandomEstimate(rng, 0.05 * k));
        w.Write(methods[m], written[m].back());
      }
    }
    w.Commit();
  }
  const MethodEstimates back = ReadEstimatesCsv(path);
  EXPECT_EQ(back.methods, methods);
  ASSERT_EQ(back.estimates.size(), 3u);
  for (int m = 0; m < 3; ++m) {
    ASSERT_EQ(back.estimates[m].size(), written[m].size());
    for (std::size_t k = 0; k < written[m].size(); ++k) {
      ExpectSameEstimate(written[m][k], back.estimates[m][k]);
      EXPECT_EQ(back.estimates[m][k].report.solve_time_us, 0.0);
    }
  }
  EXPECT_EQ(ReadFileText(path).find("solve_time"), std::string::npos);
}

TEST(RunFiles, NoFileWithoutCommit) {
  const std::string dir = FreshTempDir("adt_eval_run_files_uncommitted");
  {
    TruthCsvWriter t(dir + "/truth.csv");
    t.Write(ZeroTruth());
    EstimatesCsvWriter e(dir + "/estimates.csv");
    e.Write("proposed", ZeroEstimate());
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

// One valid estimates file with a single row, as text, for the error tests below.
std::string OneRowEstimates() {
  const std::string path = FreshTempDir("adt_eval_run_files_one_row") + "/estimates.csv";
  EstimatesCsvWriter w(path);
  w.Write("proposed", ZeroEstimate());
  w.Commit();
  return ReadFileText(path);
}

std::string ReplaceCell(const std::string& text, const std::string& column, const std::string& value) {
  const CsvTable t = CsvTable::Parse(text, "x");
  const std::size_t c = t.Column(column);
  std::string out;
  for (std::size_t i = 0; i < t.header().size(); ++i) out += (i ? "," : "") + t.header()[i];
  out += "\n";
  for (std::size_t i = 0; i < t.header().size(); ++i) out += (i ? "," : "") + (i == c ? value : t.Text(0, i));
  return out + "\n";
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseEstimatesCsv(text, "est.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatesCsv, ErrorsNameFileLineAndColumn) {
  const std::string good = OneRowEstimates();
  EXPECT_EQ(ErrorOf(good), "");
  EXPECT_EQ(ErrorOf(ReplaceCell(good, "heading_rad", "abc")), "est.csv:2: column 'heading_rad': 'abc' is not a number");
  EXPECT_EQ(ErrorOf(ReplaceCell(good, "heading_valid", "2")), "est.csv:2: column 'heading_valid': '2' is not 0 or 1");
  EXPECT_EQ(ErrorOf(ReplaceCell(good, "iterations", "3.5")), "est.csv:2: column 'iterations': '3.5' is not an integer");
  EXPECT_NE(ErrorOf(ReplaceCell(good, "mb13_verdict", "maybe")).find("est.csv:2: column 'mb13_verdict': 'maybe'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(ReplaceCell(good, "termination", "done")).find("est.csv:2: column 'termination': 'done'"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(ReplaceCell(good, "method", "")), "est.csv:2: column 'method': empty method name");
  // A file without one of the columns.
  std::string missing = good;
  missing.replace(missing.find("len34_verdict"), 13, "len34_verdicx");
  EXPECT_EQ(ErrorOf(missing), "est.csv: missing column 'len34_verdict'");
  // A column this version does not write (another version's file): refused, not ignored.
  std::string extra = good;
  extra.insert(extra.find('\n'), ",bogus");
  extra.insert(extra.find('\n', extra.find('\n') + 1), ",1");
  EXPECT_EQ(ErrorOf(extra), "est.csv:1: unknown column 'bogus' (column " + std::to_string(EstimatesColumns().size() + 1) +
                                " of the header): not a column adtbench writes");
}

TEST(TruthCsv, ErrorsNameFileLineAndColumn) {
  const std::string dir = FreshTempDir("adt_eval_run_files_truth_errors");
  {
    TruthCsvWriter w(dir + "/truth.csv");
    w.Write(ZeroTruth());
    w.Write(ZeroTruth());
    w.Commit();
  }
  std::string text = ReadFileText(dir + "/truth.csv");
  const std::size_t third_line = text.find('\n', text.find('\n') + 1) + 1;
  text[third_line] = 'x';  // t_sec of the second data row ("0" -> "x")
  try {
    ParseTruthCsv(text, "truth.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "truth.csv:3: column 't_sec': 'x' is not a number");
  }
  // The yaw/pitch/roll columns the writer adds are known; a column it does not write is refused.
  std::string good = ReadFileText(dir + "/truth.csv");
  EXPECT_EQ(ParseTruthCsv(good, "truth.csv").size(), 2u);
  std::string extra;
  for (std::size_t start = 0, end; start < good.size(); start = end + 1) {
    end = good.find('\n', start);
    extra += good.substr(start, end - start) + (start == 0 ? ",bogus" : ",0") + "\n";
  }
  try {
    ParseTruthCsv(extra, "truth.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "truth.csv:1: unknown column 'bogus' (column " +
                                         std::to_string(TruthColumns().size() + 1) +
                                         " of the header): not a column adtbench writes");
  }
}

TEST(RunFiles, ReadRunFilesChecksAlignment) {
  const std::string dir = FreshTempDir("adt_eval_run_files_run");
  {
    TruthCsvWriter t(dir + "/truth.csv");
    EstimatesCsvWriter e(dir + "/estimates.csv");
    for (int k = 0; k < 3; ++k) {
      TruthSample s = ZeroTruth(0.05 * k);
      t.Write(s);
      StateEstimate est = ZeroEstimate(s.t_sec);
      e.Write("clas_only", est);
      if (k < 2) e.Write("proposed", est);
    }
    t.Commit();
    e.Commit();
  }
  RunData run;
  try {
    ReadRunFiles(dir, &run);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("method 'proposed' has 2 epochs"), std::string::npos) << e.what();
  }
  {
    EstimatesCsvWriter e(dir + "/estimates.csv");
    for (int k = 0; k < 3; ++k) {
      StateEstimate est = ZeroEstimate(0.05 * k);
      e.Write("clas_only", est);
    }
    e.Commit();
  }
  ReadRunFiles(dir, &run);
  EXPECT_EQ(run.truth.size(), 3u);
  EXPECT_EQ(run.methods, std::vector<std::string>{"clas_only"});
  ASSERT_EQ(run.estimates.size(), 1u);
  EXPECT_EQ(run.estimates[0][2].t_sec, 0.1);
}

}  // namespace
}  // namespace adt::eval

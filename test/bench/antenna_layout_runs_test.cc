// Whole runs with antennas off the centreline: the truck's heading, articulation and control point
// must come out for any layout (lateral offsets both ways, heights 1 m apart, pairs at +-40 deg to
// the axis, antenna 3 ahead of 4), for every method, and noise must cost what the baseline lengths
// predict.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bench/eval/run_files.h"
#include "bench/pipeline.h"
#include "bench/scenario.h"
#include "core/angles.h"
#include "core/error.h"
#include "core/truck_state.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

struct NamedLayout {
  const char* name;
  AntennaLayout layout;
};

AntennaLayout Layout(std::array<double, 3> a1, std::array<double, 3> a2, std::array<double, 3> a3,
                     std::array<double, 3> a4) {
  AntennaLayout l;
  l.p_JA1_F_m = a1;
  l.p_JA2_F_m = a2;
  l.p_JA3_R_m = a3;
  l.p_JA4_R_m = a4;
  return l;
}

const std::vector<NamedLayout>& AsymmetricLayouts() {
  const double c = std::cos(DegToRad(40)), s = std::sin(DegToRad(40));
  static const std::vector<NamedLayout> layouts = {
      {"offset_left_front_right_rear", Layout({0.6, 0.8, 2.5}, {3.4, 0.8, 2.5}, {-5.6, -0.9, 2.3}, {-1.4, -0.9, 2.3})},
      {"heights_1m_apart", Layout({0.6, 0.3, 2.0}, {3.4, -0.2, 3.0}, {-5.6, 0.0, 3.3}, {-1.4, 0.4, 2.3})},
      {"pairs_plus_minus_40deg", Layout({1.0, -0.9, 2.5}, {1.0 + 2.8 * c, -0.9 + 2.8 * s, 2.5}, {-4.5, 1.35, 2.3},
                                        {-4.5 + 4.2 * c, 1.35 - 4.2 * s, 2.3})},
      {"minus40_heights_3_ahead_of_4", Layout({1.0, 0.9, 2.0}, {1.0 + 2.8 * c, 0.9 - 2.8 * s, 3.0}, {-1.3, -1.35, 2.3},
                                              {-1.3 - 4.2 * c, -1.35 + 4.2 * s, 3.3})},
      {"cab_corners_body_rail", Layout({2.0, 1.1, 2.6}, {3.4, -1.1, 2.6}, {-5.5, 1.3, 1.9}, {-2.0, 1.3, 2.9})},
  };
  return layouts;
}

Scenario Figure8(const AntennaLayout& layout, std::vector<std::string> overrides) {
  overrides.push_back("output.plots=false");
  Scenario s = LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/figure8.yaml", overrides);
  s.truck.antennas = layout;
  std::string why;
  EXPECT_TRUE(s.truck.IsValid(&why)) << why;
  return s;
}

RunData RunAndRead(const Scenario& s, const std::string& name) {
  RunConfig config;
  config.out_dir = test::FreshTempDir("adt_layout_runs_" + name);
  RunScenario(s, config);
  RunData run;
  eval::ReadRunFiles(config.out_dir, &run);
  return run;
}

double Horizontal(const AntennaLayout& l, int section) {
  return (l.p_JA(2 * section + 1) - l.p_JA(2 * section)).head<2>().norm();
}

double YawOfXAxis(const Eigen::Isometry3d& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }

// Every factor but the hinge is exact on zero-noise data, so those methods recover the truck to
// rounding. The hinge (proposed_robust's joint factor) puts each section's joint with the section
// level; the compliant truck's tilts move the two joints apart by centimetres, which its weight
// carries as model error. On exact data that mismatch is a small bias, and the test bounds it by
// what the method itself reports: below 5 % of its 1-sigma at every epoch (it then moves a NEES by
// well under 1 %).
TEST(AntennaLayoutRuns, ZeroNoiseRecoversTheTruckForEveryLayoutAndMethod) {
  constexpr double kHingeBiasOfSigma = 0.05;
  for (const NamedLayout& nl : AsymmetricLayouts()) {
    SCOPED_TRACE(nl.name);
    Scenario s = Figure8(nl.layout, {"duration_sec=40", "gnss.noise_scale=0"});
    s.estimator.methods.push_back(est::ProposedRobustMethod());
    const RunData run = RunAndRead(s, nl.name);
    ASSERT_EQ(run.methods.size(), 4u);
    double worst_heading_deg = 0, worst_articulation_deg = 0, worst_cp_m = 0, worst_cp_model_m = 0;
    double worst_hinge_bias_of_sigma = 0;
    for (std::size_t m = 0; m < run.methods.size(); ++m) {
      SCOPED_TRACE(run.methods[m]);
      const bool hinge = s.estimator.methods[m].use_hinge;
      for (std::size_t k = 0; k < run.truth.size(); ++k) {
        const TruthSample& t = run.truth[k];
        const StateEstimate& e = run.estimates[m][k];
        ASSERT_TRUE(e.heading_valid && e.articulation_valid && e.control_point_valid);
        const double heading_err = WrapToPi(e.heading_rad - t.heading_rad);
        const double articulation_err = WrapToPi(e.articulation_rad - t.articulation_rad);
        // The raw antenna angles travel beside the truck's (each is one of them plus a constant).
        const double azimuth_12_err = WrapToPi(e.antenna_azimuth_12_rad - t.antenna_azimuth_12_rad);
        const double azimuth_diff_err = WrapToPi(e.antenna_azimuth_diff_rad - t.antenna_azimuth_diff_rad);
        // The control-point formula on the TRUE antennas is what a perfect estimator outputs; its
        // distance to the joint is the formula's own model error (yaw-only lever arms, tilt).
        const Eigen::Vector3d formula =
            TruckStateFromAntennas(t.p_WA_W, nl.layout, ControlPointRotation::kYaw).p_WC_W;
        worst_cp_m = std::max(worst_cp_m, (e.p_WC_W - formula).norm());
        worst_cp_model_m = std::max(worst_cp_model_m, (formula - t.p_WC_W).norm());
        if (hinge) {
          const double heading_sd = std::sqrt(e.heading_var_rad2), articulation_sd = std::sqrt(e.articulation_var_rad2);
          ASSERT_TRUE(heading_sd > 0.0 && articulation_sd > 0.0) << "epoch " << k;  // NaN fails too
          worst_hinge_bias_of_sigma = std::max({worst_hinge_bias_of_sigma, std::abs(heading_err) / heading_sd,
                                                std::abs(articulation_err) / articulation_sd,
                                                std::abs(azimuth_12_err) / heading_sd});
          ASSERT_LT(std::abs(azimuth_diff_err), kHingeBiasOfSigma * (heading_sd + articulation_sd)) << "epoch " << k;
        } else {
          worst_heading_deg = std::max(worst_heading_deg, std::abs(RadToDeg(heading_err)));
          worst_articulation_deg = std::max(worst_articulation_deg, std::abs(RadToDeg(articulation_err)));
          ASSERT_NEAR(azimuth_12_err, 0.0, 1e-6) << "epoch " << k;
          ASSERT_NEAR(azimuth_diff_err, 0.0, 1e-6) << "epoch " << k;
        }
      }
    }
    EXPECT_LT(worst_heading_deg, 1e-3);
    EXPECT_LT(worst_articulation_deg, 1e-3);
    EXPECT_LT(worst_hinge_bias_of_sigma, kHingeBiasOfSigma);
    EXPECT_LT(worst_cp_m, 1e-4);
    // |lever arm| <= 6 m x tilt (compliant truck: front roll <= 1.4 deg, pitch <= 0.75 deg), averaged.
    EXPECT_LT(worst_cp_model_m, 0.06);
    std::printf("[measured] %-30s zero noise: exact methods max |heading err| %.2e deg, |articulation err| %.2e deg; "
                "hinge bias <= %.3f sigma; |control point - formula| %.2e m; formula model error %.4f m\n",
                nl.name, worst_heading_deg, worst_articulation_deg, worst_hinge_bias_of_sigma, worst_cp_m,
                worst_cp_model_m);
  }
}

// With the attitude control point (each section's pitch and roll, the rolls from the shared
// joint) the estimate is the true joint itself, not the formula's: the lever arms' model error is
// gone wherever the rolls are observable, which they are for these off-centreline layouts.
TEST(AntennaLayoutRuns, ZeroNoiseAttitudeControlPointIsTheTrueJointForEveryLayoutAndMethod) {
  for (const NamedLayout& nl : AsymmetricLayouts()) {
    SCOPED_TRACE(nl.name);
    Scenario s = Figure8(nl.layout, {"duration_sec=40", "gnss.noise_scale=0", "estimator.control_point_model=attitude"});
    s.estimator.methods.push_back(est::ProposedRobustMethod());
    const RunData run = RunAndRead(s, std::string(nl.name) + "_attitude");
    ASSERT_EQ(run.methods.size(), 4u);
    double worst_cp_m = 0;
    for (std::size_t m = 0; m < run.methods.size(); ++m) {
      for (std::size_t k = 0; k < run.truth.size(); ++k) {
        const StateEstimate& e = run.estimates[m][k];
        ASSERT_TRUE(e.control_point_valid) << run.methods[m];
        worst_cp_m = std::max(worst_cp_m, (e.p_WC_W - run.truth[k].p_WC_W).norm());
      }
    }
    EXPECT_LT(worst_cp_m, 1e-4);
    std::printf("[measured] %-30s zero noise, 4 methods, attitude control point: max |C - J| %.2e m\n", nl.name,
                worst_cp_m);
  }
}

// The definition against the section poses: exact up to second order in the tilt for a pair at
// one height, first order (dh x tilt / horizontal separation) for a pair whose antennas differ
// in height by dh: two antennas cannot see the section's roll about their baseline.
TEST(AntennaLayoutRuns, DefinitionFollowsTheSectionPosesWithinTheStatedModelError) {
  for (const NamedLayout& nl : AsymmetricLayouts()) {
    SCOPED_TRACE(nl.name);
    const RunData run = RunAndRead(Figure8(nl.layout, {"duration_sec=40", "gnss.noise_scale=0"}), std::string(nl.name) + "_poses");
    double worst_ratio = 0.0, worst_deg = 0.0;
    for (const TruthSample& t : run.truth) {
      for (int s = 0; s < 2; ++s) {
        const Eigen::Isometry3d& X = s == 0 ? t.X_WF : t.X_WR;
        const double tilt = std::acos(std::clamp(X.linear()(2, 2), -1.0, 1.0));
        const Eigen::Vector3d delta = nl.layout.p_JA(2 * s + 1) - nl.layout.p_JA(2 * s);
        const double bound = std::abs(delta.z()) * tilt / delta.head<2>().norm() + tilt * tilt + 1e-12;
        const double error = std::abs(WrapToPi((s == 0 ? t.heading_rad : t.heading_rear_rad) - YawOfXAxis(X)));
        worst_ratio = std::max(worst_ratio, error / bound);
        worst_deg = std::max(worst_deg, RadToDeg(error));
      }
    }
    EXPECT_LE(worst_ratio, 1.0);
    std::printf("[measured] %-30s definition vs section-pose yaw: max %.4f deg (%.2f of the stated bound)\n", nl.name,
                worst_deg, worst_ratio);
  }
}

TEST(AntennaLayoutRuns, DefaultNoiseCostsWhatTheBaselineLengthsPredict) {
  const std::vector<std::string> overrides = {"duration_sec=120"};
  const AntennaLayout centre;
  auto proposed = [](const RunResult& r) { return r.metrics.vs_truth[eval::FindMethod(r.metrics.vs_truth, "proposed")]; };
  auto run = [&](const AntennaLayout& l, const std::string& name) {
    RunConfig config;
    config.out_dir = test::FreshTempDir("adt_layout_noise_" + name);
    return RunScenario(Figure8(l, overrides), config);
  };
  const eval::MethodMetrics c = proposed(run(centre, "centreline"));
  const double c_h = c.heading_deg.stats.rms, c_a = c.articulation_deg.stats.rms;
  ASSERT_GT(c_h, 0.0);
  auto articulation_scale = [](const AntennaLayout& l) {
    return std::hypot(1.0 / Horizontal(l, 0), 1.0 / Horizontal(l, 1));
  };
  std::printf("[measured] centreline: proposed heading RMS %.4f deg, articulation RMS %.4f deg\n", c_h, c_a);
  for (const NamedLayout& nl : AsymmetricLayouts()) {
    SCOPED_TRACE(nl.name);
    const eval::MethodMetrics m = proposed(run(nl.layout, nl.name));
    const double h_ratio = m.heading_deg.stats.rms / (c_h * Horizontal(centre, 0) / Horizontal(nl.layout, 0));
    const double a_ratio = m.articulation_deg.stats.rms / (c_a * articulation_scale(nl.layout) / articulation_scale(centre));
    EXPECT_LE(h_ratio, 1.5);
    EXPECT_LE(a_ratio, 1.5);
    EXPECT_LT(std::abs(m.articulation_deg.stats.mean), 3.0 * c_a);  // no constant bias
    std::printf("[measured] %-30s proposed heading RMS %.4f deg (%.2f x centreline scaled), articulation RMS %.4f deg "
                "(%.2f x), articulation mean %.4f deg\n",
                nl.name, m.heading_deg.stats.rms, h_ratio, m.articulation_deg.stats.rms, a_ratio,
                m.articulation_deg.stats.mean);
  }
}

TEST(AntennaLayoutRuns, DegenerateLayoutFailsAtLoadNamingTheKey) {
  const std::string file = std::string(ADT_SOURCE_DIR) + "/scenarios/figure8.yaml";
  for (const auto& [override_text, key, reason] :
       std::vector<std::array<std::string, 3>>{{"truck.antennas.p_JA2_F_m=[0.7, 0.1, 2.5]", "p_JA2_F_m", "nearly coincide"},
                                               {"truck.antennas.p_JA4_R_m=[-5.6, 0.0, 4.0]", "p_JA4_R_m", "one above the other"},
                                               {"truck.antennas.p_JA1_F_m=[600, 0, 2500]", "p_JA1_F_m", ""}}) {
    try {
      LoadScenarioFile(file, {override_text});
      ADD_FAILURE() << "accepted " << override_text;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("truck.antennas"), std::string::npos) << what;
      EXPECT_NE(what.find(key), std::string::npos) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace adt::bench

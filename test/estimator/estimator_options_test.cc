// Options: defaults, validation, enum names and field reflection.
#include "estimator/estimator_options.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "bench/scenario.h"
#include "core/angles.h"
#include "sim/truck/truck_simulation.h"

namespace adt::est {
namespace {

struct KeyCollector {
  std::set<std::string> keys;
  template <class T>
  void operator()(std::string_view key, T&, const FieldInfo&) {
    keys.insert(std::string(key));
  }
};

TEST(EstimatorOptionsTest, DefaultsAreTheThreePaperMethodsAndValid) {
  const EstimatorOptions options;
  std::string why;
  EXPECT_TRUE(options.IsValid(&why)) << why;
  ASSERT_EQ(options.methods.size(), 3u);
  EXPECT_EQ(options.methods[0].name, "clas_only");
  EXPECT_EQ(options.methods[1].name, "proposed");
  EXPECT_EQ(options.methods[2].name, "rtk_reference");
  EXPECT_TRUE(options.methods[1].use_clas && options.methods[1].use_moving_base &&
              options.methods[1].use_baseline_length && !options.methods[1].use_rtk);
  EXPECT_TRUE(options.methods[2].use_rtk && !options.methods[2].use_clas);
  EXPECT_EQ(options.methods[1].clas_loss, RobustLoss::kHuber);
  EXPECT_DOUBLE_EQ(options.methods[1].clas_loss_sigmas, 2.8);
  EXPECT_DOUBLE_EQ(options.baseline_length_sigma_m, 0.01);
}

TEST(EstimatorOptionsTest, InvalidCombinationsAreRefusedWithAReason) {
  std::string why;
  EstimatorOptions options;
  options.methods.push_back(ProposedMethod());
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("twice"), std::string::npos);
  MethodOptions m = ProposedMethod();
  m.use_clas = false;
  EXPECT_FALSE(m.IsValid(&why));
  m = ProposedMethod();
  m.name.clear();
  EXPECT_FALSE(m.IsValid(&why));
  m = ProposedMethod();
  m.clas_loss_sigmas = 0.0;
  EXPECT_FALSE(m.IsValid(&why));
  options = EstimatorOptions();
  options.sigma_floor_m = 2e3;  // above max_sigma_m
  EXPECT_FALSE(options.IsValid(&why));
}

TEST(EstimatorOptionsTest, EnumNamesRoundTrip) {
  for (const auto& e : EnumNames(RobustLoss{})) {
    RobustLoss back;
    ASSERT_TRUE(EnumFromString(e.name, &back));
    EXPECT_EQ(back, e.value);
  }
  Solver s;
  EXPECT_TRUE(EnumFromString("tiny_solver", &s));
  EXPECT_EQ(s, Solver::kTinySolver);
  EXPECT_EQ(EnumToString(Solver::kGaussNewton), "gauss_newton");
  EXPECT_EQ(EnumToString(RobustLoss::kGemanMcClure), "geman_mcclure");
}

TEST(EstimatorOptionsTest, VisitFieldsListsEveryKeyOnce) {
  EstimatorOptions options;
  KeyCollector c;
  options.VisitFields(c);
  EXPECT_EQ(c.keys.size(), 23u);  // + smoother (smoother_options.h), + the attitude control point's two, + 3 tilt, + hinge_sigma_m
  EXPECT_TRUE(c.keys.count("attitude_roll_prior_sigma_rad") && c.keys.count("attitude_joint_mismatch_sigma_m"));
  EXPECT_TRUE(c.keys.count("control_point_tilt_sigma_rad") && c.keys.count("control_point_tilt_sigma_moving_rad") &&
              c.keys.count("control_point_tilt_correlation") && c.keys.count("hinge_sigma_m"));
  EXPECT_TRUE(c.keys.count("methods") && c.keys.count("solver") && c.keys.count("baseline_length_sigma_m") && c.keys.count("smoother"));
  MethodOptions m;
  KeyCollector cm;
  m.VisitFields(cm);
  EXPECT_EQ(cm.keys.size(), 45u);  // + search_hold_compensation, use_float_baselines, use_hinge
  EXPECT_TRUE(cm.keys.count("use_float_baselines") && cm.keys.count("use_hinge"));
  EXPECT_TRUE(cm.keys.count("clas_loss_sigmas"));
}


TEST(EstimatorOptionsTest, ClasVarianceSplitHasTheClosedForm) {
  // 0.9 of 1 cm^2 correlated common, 0.1 per antenna, 1 mm white; moving: common x2 in sd, per
  // antenna x3 in sd, site multipath 2 in sd: per antenna 0.1 * (4 + 9 - 1) = 1.2 cm^2.
  const ClasErrorModel m{0.01, 0.9, 0.001, 2.0, 3.0};
  const ClasVarianceSplit still = SplitClasVariance(m, 0.0);
  EXPECT_NEAR(still.common_m2, 0.9e-4, 1e-15);
  EXPECT_NEAR(still.antenna_m2, 0.1e-4, 1e-15);
  EXPECT_NEAR(still.white_m2, 1e-6, 1e-15);
  EXPECT_NEAR(still.SharedFraction(), 0.9e-4 / 1.01e-4, 1e-12);
  const ClasVarianceSplit moving = SplitClasVariance(m, 1.0, 2.0);
  EXPECT_NEAR(moving.common_m2, 3.6e-4, 1e-15);
  EXPECT_NEAR(moving.antenna_m2, 1.2e-4, 1e-15);
  EXPECT_NEAR(moving.white_m2, 1e-6, 1e-15);  // white noise does not grow
  EXPECT_NEAR(SplitClasVariance(m, 0.5).common_m2, 0.9e-4 * 1.5 * 1.5, 1e-15);
  // The inverse: the share of the correlated part back from the share of the total.
  EXPECT_NEAR(SharedFractionOfCorrelated(still.SharedFraction(), m.correlated_sigma_m, m.white_sigma_m), 0.9, 1e-12);
  const EstimatorOptions defaults;
  EXPECT_NEAR(SharedFractionOfCorrelated(defaults.clas_shared_fraction, kDefaultScenarioClasHorizontal.correlated_sigma_m,
                                         kDefaultScenarioClasHorizontal.white_sigma_m),
              kDefaultScenarioClasHorizontal.shared_fraction, 1e-12);
}

// The estimator's CLAS fractions are derived from the default scenarios' calibration; the two
// scenario files must still carry it (one gnss.clas block for both, the paper's receivers).
TEST(EstimatorOptionsTest, SharedFractionDefaultsMatchTheDefaultScenariosCalibration) {
  const EstimatorOptions defaults;
  for (const char* name : {"figure8", "static"}) {
    const bench::Scenario s = bench::LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    const auto& c = s.gnss.clas;
    const ClasErrorModel& k = kDefaultScenarioClasHorizontal;
    EXPECT_DOUBLE_EQ(c.correlated_sigma_h_m, k.correlated_sigma_m) << name;
    EXPECT_DOUBLE_EQ(c.shared_fraction, k.shared_fraction) << name;
    EXPECT_DOUBLE_EQ(c.white_sigma_h_m, k.white_sigma_m) << name;
    EXPECT_DOUBLE_EQ(c.moving_common_factor_h, k.moving_common_factor) << name;
    EXPECT_DOUBLE_EQ(c.moving_independent_factor_h, k.moving_independent_factor) << name;
    EXPECT_DOUBLE_EQ(c.moving_speed_mps, defaults.clas_moving_speed_mps) << name;
    // The fraction is that of the best antenna (smallest multipath scale).
    double best_scale = c.multipath_scale[0];
    for (double x : c.multipath_scale) best_scale = std::min(best_scale, x);
    EXPECT_DOUBLE_EQ(best_scale, 1.0) << name;
    // The fraction the scenario implies, from its own numbers, against the estimator's defaults.
    const ClasErrorModel from_file{c.correlated_sigma_h_m, c.shared_fraction, c.white_sigma_h_m,
                                   c.moving_common_factor_h, c.moving_independent_factor_h};
    EXPECT_NEAR(SplitClasVariance(from_file, 0.0, best_scale).SharedFraction(), defaults.clas_shared_fraction, 1e-12);
    EXPECT_NEAR(SplitClasVariance(from_file, 1.0, best_scale).SharedFraction(), defaults.clas_shared_fraction_moving,
                1e-12);
  }
  EXPECT_NEAR(defaults.clas_shared_fraction, 0.9703, 1e-4);
  EXPECT_NEAR(defaults.clas_shared_fraction_moving, 0.3639, 1e-4);
}

// The control-point model error's tilt defaults are the default scenarios' truck: simulate it
// (truth only, 120 s at 20 Hz) and compare the RMS roll and pitch of each section. Tolerance
// 5 % of the value or 0.01 deg, whichever is larger (the physics is deterministic).
TEST(EstimatorOptionsTest, TiltDefaultsMatchTheDefaultScenariosTruck) {
  const EstimatorOptions defaults;
  for (const char* name : {"static", "figure8"}) {
    const bench::Scenario s = bench::LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    sim::TruckSimulation truck(s.truck, s.terrain, s.route);
    std::array<double, 4> sum2{};
    int n = 0;
    for (int k = 0; k <= 2400; ++k) {
      truck.AdvanceTo(0.05 * k);
      const TruthSample t = truck.Truth();
      const Eigen::Matrix3d r[2] = {t.X_WF.linear(), t.X_WR.linear()};
      for (int sec = 0; sec < 2; ++sec) {
        const Eigen::Matrix3d& m = r[sec];
        const double roll = std::atan2(m(2, 1), m(2, 2));
        const double pitch = std::asin(std::clamp(-m(2, 0), -1.0, 1.0));
        sum2[2 * sec] += roll * roll;
        sum2[2 * sec + 1] += pitch * pitch;
      }
      ++n;
    }
    const bool moving = std::string(name) == "figure8";
    const SectionTiltSigmas& expected =
        moving ? defaults.control_point_tilt_sigma_moving_rad : defaults.control_point_tilt_sigma_rad;
    for (int q = 0; q < 4; ++q) {
      const double rms = std::sqrt(sum2[q] / n);
      EXPECT_NEAR(rms, expected[q], std::max(0.05 * expected[q], DegToRad(0.01))) << name << " entry " << q;
    }
  }
}

}  // namespace
}  // namespace adt::est

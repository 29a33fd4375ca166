// Options: defaults, validation, enum names and field reflection.
#include "estimator/estimator_options.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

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
  EXPECT_EQ(c.keys.size(), 19u);  // + smoother (smoother_options.h), + the attitude control point's two
  EXPECT_TRUE(c.keys.count("attitude_roll_prior_sigma_rad") && c.keys.count("attitude_joint_mismatch_sigma_m"));
  EXPECT_TRUE(c.keys.count("methods") && c.keys.count("solver") && c.keys.count("baseline_length_sigma_m") && c.keys.count("smoother"));
  MethodOptions m;
  KeyCollector cm;
  m.VisitFields(cm);
  EXPECT_EQ(cm.keys.size(), 41u);
  EXPECT_TRUE(cm.keys.count("clas_loss_sigmas"));
}

}  // namespace
}  // namespace adt::est

#include "core/antenna_layout.h"

#include <gtest/gtest.h>

#include <string>

namespace adt {
namespace {

TEST(AntennaLayout, DefaultAndAsymmetricLayoutsAreValid) {
  std::string why;
  AntennaLayout l;
  EXPECT_TRUE(l.IsValid(&why)) << why;
  l.p_JA1_F_m = {1.0, -0.9, 2.0};  // pair at 40 deg, 1 m height difference
  l.p_JA2_F_m = {3.1, 0.9, 3.0};
  l.p_JA3_R_m = {-1.4, 0.0, 2.3};  // antenna 3 ahead of 4
  l.p_JA4_R_m = {-5.6, 0.0, 2.3};
  EXPECT_TRUE(l.IsValid(&why)) << why;
  EXPECT_NEAR(l.length_12_m(), std::sqrt(2.1 * 2.1 + 1.8 * 1.8 + 1.0), 1e-12);
}

TEST(AntennaLayout, CoincidentFrontPairNamesKeyAndReason) {
  AntennaLayout l;
  l.p_JA2_F_m = {0.7, 0.1, 2.5};  // 0.14 m from antenna 1
  std::string why;
  ASSERT_FALSE(l.IsValid(&why));
  EXPECT_EQ(why.rfind("p_JA2_F_m: antennas 1 and 2 are ", 0), 0u) << why;
  EXPECT_NE(why.find("nearly coincide"), std::string::npos) << why;
  EXPECT_NE(why.find("at least 0.3 m"), std::string::npos) << why;
}

TEST(AntennaLayout, StackedRearPairNamesKeyAndReason) {
  AntennaLayout l;
  l.p_JA4_R_m = {-5.5, 0.1, 3.5};  // above antenna 3: 1.2 m apart, 0.14 m horizontally
  std::string why;
  ASSERT_FALSE(l.IsValid(&why));
  EXPECT_EQ(why.rfind("p_JA4_R_m: antennas 3 and 4 are ", 0), 0u) << why;
  EXPECT_NE(why.find("one above the other"), std::string::npos) << why;
  EXPECT_NE(why.find("rear heading"), std::string::npos) << why;
}

TEST(AntennaLayout, SeparationJustAboveTheMinimumIsAccepted) {
  AntennaLayout l;
  l.p_JA2_F_m = {0.6, AntennaLayout::kMinPairSeparationM + 1e-9, 2.5};  // purely lateral pair
  std::string why;
  EXPECT_TRUE(l.IsValid(&why)) << why;
  l.p_JA2_F_m = {0.6, AntennaLayout::kMinPairSeparationM - 1e-9, 2.5};
  EXPECT_FALSE(l.IsValid(&why));
}

}  // namespace
}  // namespace adt

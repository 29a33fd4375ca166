#include "core/angles.h"

#include <gtest/gtest.h>

namespace adt {
namespace {

TEST(Angles, DegreesAndRadians) {
  EXPECT_EQ(DegToRad(180.0), kPi);
  EXPECT_DOUBLE_EQ(RadToDeg(kPi / 2.0), 90.0);
  EXPECT_DOUBLE_EQ(RadToDeg(DegToRad(37.5)), 37.5);
}

TEST(Angles, WrapToPiIsHalfOpenAtMinusPi) {
  EXPECT_EQ(WrapToPi(kPi), kPi);
  EXPECT_EQ(WrapToPi(-kPi), kPi);  // (-pi, pi]: -pi maps to +pi
  EXPECT_EQ(WrapToPi(0.0), 0.0);
  EXPECT_EQ(WrapToPi(1.25), 1.25);  // inside the range: unchanged, exactly
  EXPECT_EQ(WrapToPi(-3.0), -3.0);
  EXPECT_NEAR(WrapToPi(3.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(WrapToPi(-3.0 * kPi / 2.0), kPi / 2.0, 1e-15);
  EXPECT_NEAR(WrapToPi(DegToRad(-179.9) - DegToRad(179.9)), DegToRad(0.2), 1e-12);
  EXPECT_NEAR(WrapToPi(2.0 * kPi * 1000.0 + 0.5), 0.5, 1e-9);
  for (double a = -20.0; a < 20.0; a += 0.01) {
    const double w = WrapToPi(a);
    ASSERT_GT(w, -kPi);
    ASSERT_LE(w, kPi);
    ASSERT_NEAR(std::remainder(w - a, 2.0 * kPi), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace adt

#include "core/truck_state.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/angles.h"
#include "core/rng.h"

namespace adt {
namespace {

AntennaLayout Layout(std::array<double, 3> a1, std::array<double, 3> a2, std::array<double, 3> a3,
                     std::array<double, 3> a4) {
  AntennaLayout l;
  l.p_JA1_F_m = a1;
  l.p_JA2_F_m = a2;
  l.p_JA3_R_m = a3;
  l.p_JA4_R_m = a4;
  return l;
}

// Asymmetric layouts: lateral offsets both ways, heights 1 m apart, pairs at +-40 deg to the
// axis, antenna 3 ahead of 4.
std::vector<AntennaLayout> AsymmetricLayouts() {
  const double c = std::cos(DegToRad(40)), s = std::sin(DegToRad(40));
  return {
      Layout({0.6, 0.8, 2.5}, {3.4, 0.8, 2.5}, {-5.6, -0.9, 2.3}, {-1.4, -0.9, 2.3}),
      Layout({0.6, 0.3, 2.0}, {3.4, -0.2, 3.0}, {-5.6, 0.0, 3.3}, {-1.4, 0.4, 2.3}),
      Layout({1.0, -0.9, 2.5}, {1.0 + 2.8 * c, -0.9 + 2.8 * s, 2.5}, {-4.5, 1.35, 2.3},
             {-4.5 + 4.2 * c, 1.35 - 4.2 * s, 2.3}),
      Layout({1.0, 0.9, 2.0}, {1.0 + 2.8 * c, 0.9 - 2.8 * s, 3.0}, {-1.3, -1.35, 2.3},
             {-1.3 - 4.2 * c, -1.35 + 4.2 * s, 3.3}),
  };
}

struct Pose {
  Eigen::Vector3d p_WJ_W = Eigen::Vector3d(12.0, -40.0, 1.2);
  Eigen::Matrix3d R_WF = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_WR = Eigen::Matrix3d::Identity();
};

std::array<Eigen::Vector3d, kNumAntennas> Antennas(const AntennaLayout& layout, const Pose& pose) {
  std::array<Eigen::Vector3d, kNumAntennas> p;
  for (int i = 0; i < kNumAntennas; ++i) {
    p[i] = pose.p_WJ_W + (AntennaLayout::OnFront(i) ? pose.R_WF : pose.R_WR) * layout.p_JA(i);
  }
  return p;
}

Eigen::Matrix3d Rz(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
double YawOfXAxis(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

TEST(TruckState, LevelSectionsAnyLayoutRecoverTheSectionsExactly) {
  RandomStream rng(7, "truck_state_level");
  for (const AntennaLayout& layout : AsymmetricLayouts()) {
    for (int k = 0; k < 50; ++k) {
      const double yaw_f = rng.Uniform(-kPi, kPi), gamma = rng.Uniform(-DegToRad(45), DegToRad(45));
      Pose pose;
      pose.R_WF = Rz(yaw_f);
      pose.R_WR = Rz(yaw_f - gamma);
      for (ControlPointRotation r : {ControlPointRotation::kYaw, ControlPointRotation::kYawTilt}) {
        const TruckState s = TruckStateFromAntennas(Antennas(layout, pose), layout, r);
        ASSERT_TRUE(s.front_valid && s.rear_valid);
        EXPECT_NEAR(WrapToPi(s.heading_rad - yaw_f), 0.0, 1e-12);
        EXPECT_NEAR(WrapToPi(s.heading_rear_rad - (yaw_f - gamma)), 0.0, 1e-12);
        EXPECT_NEAR(WrapToPi(s.articulation_rad - gamma), 0.0, 1e-12);
        EXPECT_LT((s.p_WC_W - pose.p_WJ_W).norm(), 1e-12);
        // The raw antenna angle keeps the pair's in-section angle; the truck's does not.
        EXPECT_NEAR(WrapToPi(s.antenna_azimuth_12_rad - yaw_f - InSectionAngle(layout, 0)), 0.0, 1e-12);
        EXPECT_NEAR(WrapToPi(s.antenna_azimuth_diff_rad - gamma - InSectionAngle(layout, 0) + InSectionAngle(layout, 1)),
                    0.0, 1e-12);
      }
    }
  }
}

TEST(TruckState, CentrelineLayoutIsThePapersFormulaBitForBit) {
  const AntennaLayout layout;  // antennas on the centreline at one height per section
  RandomStream rng(8, "truck_state_paper");
  for (int k = 0; k < 100; ++k) {
    std::array<Eigen::Vector3d, kNumAntennas> p;
    for (auto& v : p) v = Eigen::Vector3d(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-1, 1));
    const TruckState s = TruckStateFromAntennas(p, layout, ControlPointRotation::kYaw);
    const double theta12 = std::atan2(p[1].y() - p[0].y(), p[1].x() - p[0].x());
    const double theta34 = std::atan2(p[3].y() - p[2].y(), p[3].x() - p[2].x());
    EXPECT_EQ(s.heading_rad, theta12);
    EXPECT_EQ(s.heading_rear_rad, theta34);
    EXPECT_EQ(s.articulation_rad, WrapToPi(theta12 - theta34));
    EXPECT_EQ(s.antenna_azimuth_12_rad, s.heading_rad);
    EXPECT_EQ(s.antenna_azimuth_diff_rad, s.articulation_rad);
  }
}

TEST(TruckState, PairNotAlongTheAxisRemovesItsInSectionAngle) {
  // Front pair at +30 deg, rear pair pointing backwards (antenna 3 ahead of 4): truck straight
  // east, so the truck's heading and articulation are 0 while the raw angles are 30 and -150 deg.
  const AntennaLayout layout = Layout({1.0, -0.5, 2.5}, {1.0 + 2.0 * std::cos(DegToRad(30)), -0.5 + 2.0 * std::sin(DegToRad(30)), 2.5},
                                      {-1.4, 0.0, 2.3}, {-5.6, 0.0, 2.3});
  const TruckState s = TruckStateFromAntennas(Antennas(layout, Pose()), layout, ControlPointRotation::kYaw);
  EXPECT_NEAR(RadToDeg(s.antenna_azimuth_12_rad), 30.0, 1e-12);
  EXPECT_NEAR(RadToDeg(s.antenna_azimuth_diff_rad), -150.0, 1e-12);
  EXPECT_NEAR(s.heading_rad, 0.0, 1e-15);
  EXPECT_NEAR(s.heading_rear_rad, 0.0, 1e-15);
  EXPECT_NEAR(s.articulation_rad, 0.0, 1e-15);
}

// A section rotated by tilt about the horizontal axis perpendicular to its pair: the kYawTilt
// lever-arm rotation is then exact (for a pair along x this is the section's pitch).
TEST(TruckState, YawTiltControlPointIsExactForTiltAlongThePair) {
  RandomStream rng(9, "truck_state_tilt");
  for (const AntennaLayout& layout : AsymmetricLayouts()) {
    for (int k = 0; k < 20; ++k) {
      Pose pose;
      Eigen::Matrix3d R[2];
      double yaw[2];
      yaw[0] = rng.Uniform(-kPi, kPi);
      yaw[1] = yaw[0] - rng.Uniform(-0.7, 0.7);
      for (int s = 0; s < 2; ++s) {
        const Eigen::Vector3d delta = layout.p_JA(2 * s + 1) - layout.p_JA(2 * s);
        const Eigen::Vector3d axis = Eigen::Vector3d(-delta.y(), delta.x(), 0).normalized();
        R[s] = Rz(yaw[s]) * Eigen::AngleAxisd(rng.Uniform(-0.1, 0.1), axis).toRotationMatrix();
      }
      pose.R_WF = R[0];
      pose.R_WR = R[1];
      const TruckState t = TruckStateFromAntennas(Antennas(layout, pose), layout, ControlPointRotation::kYawTilt);
      EXPECT_LT((t.p_WC_W - pose.p_WJ_W).norm(), 1e-12);
      EXPECT_NEAR(WrapToPi(t.heading_rad - yaw[0]), 0.0, 1e-12);
      // The yaw-only rotation errs by about |lever arm| x tilt (2.5 m x 0.1 rad at most here).
      const TruckState y = TruckStateFromAntennas(Antennas(layout, pose), layout, ControlPointRotation::kYaw);
      EXPECT_LT((y.p_WC_W - pose.p_WJ_W).norm(), 0.6);
    }
  }
}

// The stated model error: a section that rolls by phi shifts the heading by about
// dh * phi * dx / |delta_xy|^2 (dh: the pair's height difference); at one height only second order.
TEST(TruckState, RollModelErrorIsFirstOrderInHeightDifferenceOnly) {
  const double phi = DegToRad(0.4);
  for (double dh : {0.0, 0.5, 1.0}) {
    const AntennaLayout layout = Layout({1.0, -0.9, 2.5 - 0.5 * dh}, {1.0 + 2.8 * std::cos(DegToRad(40)), -0.9 + 2.8 * std::sin(DegToRad(40)), 2.5 + 0.5 * dh},
                                        {-5.6, 0, 2.3}, {-1.4, 0, 2.3});
    Pose pose;
    pose.R_WF = Rz(0.3) * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    pose.R_WR = Rz(0.3);
    const TruckState s = TruckStateFromAntennas(Antennas(layout, pose), layout, ControlPointRotation::kYaw);
    const double error = WrapToPi(s.heading_rad - YawOfXAxis(pose.R_WF));
    const Eigen::Vector3d delta = layout.p_JA(1) - layout.p_JA(0);
    const double first_order = -dh * phi * delta.x() / delta.head<2>().squaredNorm();
    EXPECT_NEAR(error, first_order, phi * phi) << "dh " << dh;
  }
}

TEST(TruckState, JacobianMatchesCentralDifferences) {
  RandomStream rng(10, "truck_state_jacobian");
  for (const AntennaLayout& layout : AsymmetricLayouts()) {
    for (ControlPointRotation r : {ControlPointRotation::kYaw, ControlPointRotation::kYawTilt}) {
      Pose pose;
      pose.R_WF = Rz(rng.Uniform(-kPi, kPi)) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
      pose.R_WR = Rz(rng.Uniform(-kPi, kPi)) * Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitX()).toRotationMatrix();
      std::array<Eigen::Vector3d, kNumAntennas> p = Antennas(layout, pose);
      for (auto& v : p) v += Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 0.02;  // off the rigid set
      TruckStateJacobian jac;
      TruckStateFromAntennas(p, layout, r, &jac);
      const double h = 1e-6;
      for (int k = 0; k < 12; ++k) {
        auto plus = p, minus = p;
        plus[k / 3][k % 3] += h;
        minus[k / 3][k % 3] -= h;
        const TruckState a = TruckStateFromAntennas(plus, layout, r);
        const TruckState b = TruckStateFromAntennas(minus, layout, r);
        EXPECT_NEAR(jac.heading(k), WrapToPi(a.heading_rad - b.heading_rad) / (2 * h), 1e-7) << k;
        EXPECT_NEAR(jac.heading_rear(k), WrapToPi(a.heading_rear_rad - b.heading_rear_rad) / (2 * h), 1e-7) << k;
        EXPECT_NEAR(jac.articulation(k), WrapToPi(a.articulation_rad - b.articulation_rad) / (2 * h), 1e-7) << k;
        const Eigen::Vector3d dc = (a.p_WC_W - b.p_WC_W) / (2 * h);
        EXPECT_LT((jac.control_point.col(k) - dc).norm(), 1e-7) << k;
      }
    }
  }
}

TEST(TruckState, StackedAntennasLeaveTheSectionUndefined) {
  const AntennaLayout layout;
  std::array<Eigen::Vector3d, kNumAntennas> p = Antennas(layout, Pose());
  p[1] = p[0] + Eigen::Vector3d(0, 0, 2.8);  // antenna 2 measured straight above antenna 1
  TruckStateJacobian jac;
  const TruckState s = TruckStateFromAntennas(p, layout, ControlPointRotation::kYaw, &jac);
  EXPECT_FALSE(s.front_valid);
  EXPECT_TRUE(s.rear_valid);
  EXPECT_TRUE(std::isnan(s.heading_rad) && std::isnan(s.articulation_rad) && std::isnan(s.antenna_azimuth_12_rad));
  EXPECT_TRUE(std::isnan(s.p_WC_W.x()));
  EXPECT_TRUE(std::isnan(jac.heading(0)));
  EXPECT_FALSE(std::isnan(s.heading_rear_rad));
}

}  // namespace
}  // namespace adt

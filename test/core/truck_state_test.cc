#include "core/truck_state.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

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

// Each section puts the joint where it is on level sections of any layout, the kYaw control
// point is the mean of the two, and the Jacobian matches central differences off the rigid set.
TEST(TruckState, SectionJointIsWhereEachLevelSectionPutsTheJoint) {
  RandomStream rng(11, "truck_state_section_joint");
  for (const AntennaLayout& layout : AsymmetricLayouts()) {
    for (int k = 0; k < 20; ++k) {
      Pose pose;
      pose.R_WF = Rz(rng.Uniform(-kPi, kPi));
      pose.R_WR = Rz(rng.Uniform(-kPi, kPi));
      std::array<Eigen::Vector3d, kNumAntennas> p = Antennas(layout, pose);
      for (int s = 0; s < 2; ++s) {
        EXPECT_LT((SectionJoint(p[2 * s], p[2 * s + 1], layout, s) - pose.p_WJ_W).norm(), 1e-12) << s;
      }
      for (auto& v : p) v += Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 0.05;
      const Eigen::Vector3d mean = 0.5 * (SectionJoint(p[0], p[1], layout, 0) + SectionJoint(p[2], p[3], layout, 1));
      EXPECT_LT((mean - TruckStateFromAntennas(p, layout, ControlPointRotation::kYaw).p_WC_W).norm(), 1e-12);
      for (int s = 0; s < 2; ++s) {
        Eigen::Matrix<double, 3, 6> jac;
        SectionJoint(p[2 * s], p[2 * s + 1], layout, s, &jac);
        const double h = 1e-6;
        for (int c = 0; c < 6; ++c) {
          auto plus = p, minus = p;
          plus[2 * s + c / 3][c % 3] += h;
          minus[2 * s + c / 3][c % 3] -= h;
          const Eigen::Vector3d d = (SectionJoint(plus[2 * s], plus[2 * s + 1], layout, s) -
                                     SectionJoint(minus[2 * s], minus[2 * s + 1], layout, s)) / (2 * h);
          EXPECT_LT((jac.col(c) - d).norm(), 1e-7) << s << " " << c;
        }
      }
    }
  }
  // Coincident antennas (horizontally): undefined, NaN.
  const Eigen::Vector3d a(1.0, 2.0, 3.0);
  EXPECT_TRUE(SectionJoint(a, a + Eigen::Vector3d(0, 0, 1), AntennaLayout(), 0).hasNaN());
}

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

// A section's attitude: yaw, then pitch and roll of its own axes.
Eigen::Matrix3d Attitude(double yaw, double pitch, double roll) { return Rz(yaw) * Ry(pitch) * Rx(roll); }

// Asymmetric layouts, sections pitched and rolled independently (a free oscillation joint): where
// the joint sees both rolls the attitude form recovers the joint to 0.1 mm and the yaws of the x
// axes to 0.001 deg with the default (geometric) prior, down to the least observability these
// draws reach (~0.05 m/rad).
TEST(TruckState, AttitudeRecoversJointAndHeadingOnAsymmetricLayouts) {
  RandomStream rng(11, "truck_state_attitude");
  double worst_c = 0.0, worst_h = 0.0, worst_yaw_tilt_c = 0.0, min_obs = 1e9;
  for (const AntennaLayout& layout : AsymmetricLayouts()) {
    for (int k = 0; k < 100; ++k) {
      const double yaw_f = rng.Uniform(-kPi, kPi), gamma = rng.Uniform(-0.75, 0.75);
      const double lim = DegToRad(6.0);  // 8 % slope ~ 4.6 deg plus body motion
      Pose pose;
      pose.R_WF = Attitude(yaw_f, rng.Uniform(-lim, lim), rng.Uniform(-lim, lim));
      pose.R_WR = Attitude(yaw_f - gamma, rng.Uniform(-lim, lim), rng.Uniform(-lim, lim));
      TruckStateJacobian jac;
      const TruckState s = TruckStateFromAntennas(Antennas(layout, pose), layout, ControlPointRotation::kAttitude, &jac);
      const double c_err = (s.p_WC_W - pose.p_WJ_W).norm();
      min_obs = std::min(min_obs, s.roll_observability_m_per_rad);
      const double h_err = std::abs(WrapToPi(s.heading_rad - YawOfXAxis(pose.R_WF)));
      const double a_err = std::abs(WrapToPi(s.articulation_rad - (YawOfXAxis(pose.R_WF) - YawOfXAxis(pose.R_WR))));
      EXPECT_LT(c_err, 1e-4);
      EXPECT_LT(RadToDeg(h_err), 1e-3);
      EXPECT_LT(RadToDeg(a_err), 1e-3);
      EXPECT_LT((s.R_WF - pose.R_WF).norm(), 1e-4);
      EXPECT_LT(s.joint_mismatch_m, 1e-4);
      worst_c = std::max(worst_c, c_err);
      worst_h = std::max(worst_h, h_err);
      worst_yaw_tilt_c = std::max(
          worst_yaw_tilt_c,
          (TruckStateFromAntennas(Antennas(layout, pose), layout, ControlPointRotation::kYawTilt).p_WC_W - pose.p_WJ_W).norm());
    }
  }
  std::printf("[measured] attitude: worst joint %.3g m, heading %.3g deg, least observability %.3g m/rad "
              "(yaw_tilt joint %.3g m)\n", worst_c, RadToDeg(worst_h), min_obs, worst_yaw_tilt_c);
  // The same draws through the tilt-only form err by centimetres: the test sees the roll.
  EXPECT_GT(worst_yaw_tilt_c, 0.05);
}

// Centreline antennas, truck straight, both sections rolled by phi about x: every antenna lies in
// the x-z plane, the joint sees only 2.5 phi_F - 2.3 phi_R to first order (J's depths below the
// two baselines). With a prior stiffer than the second-order terms (3 mm against 0.1 rad) the
// rolls are the least-norm ones on that line. Hand calculation, c = 0.2 phi:
// phi_F = 2.5 c / (2.5^2 + 2.3^2), phi_R = -2.3 c / (2.5^2 + 2.3^2), so the joint errs sideways by
// 2.5 (phi - phi_F) = 2.392 phi, what the tilt-only form errs (2.4 phi). The default geometric
// prior lets the second-order (vertical) mismatch recover part of it at zero noise, never to
// 0.1 mm: between 1e-4 m and the tilt-only error.
TEST(TruckState, AttitudeCannotSeeRollOfAStraightCentrelineTruck) {
  const AntennaLayout layout;
  AttitudeOptions stiff;
  stiff.joint_mismatch_sigma_m = 3e-3;
  for (double phi_deg : {0.25, 0.5, 2.0}) {
    const double phi = DegToRad(phi_deg);
    Pose pose;
    pose.R_WF = Rz(0.4) * Rx(phi);
    pose.R_WR = Rz(0.4) * Rx(phi);
    const Eigen::Vector3d y_w = Rz(0.4).col(1);
    const TruckState s =
        TruckStateFromAntennas(Antennas(layout, pose), layout, ControlPointRotation::kAttitude, nullptr, stiff);
    EXPECT_LT(s.roll_observability_m_per_rad, 0.01);
    const double lateral = (s.p_WC_W - pose.p_WJ_W).dot(y_w);
    const double hand = 0.2 * 2.5 / (2.5 * 2.5 + 2.3 * 2.3);
    EXPECT_NEAR(std::abs(lateral), 2.5 * (1.0 - hand) * phi, 0.03 * 2.5 * phi) << phi_deg;
    // The heading is the pair's azimuth: untouched by a roll about the pair.
    EXPECT_NEAR(WrapToPi(s.heading_rad - 0.4), 0.0, 1e-12);
    const TruckState g = TruckStateFromAntennas(Antennas(layout, pose), layout, ControlPointRotation::kAttitude);
    const double err = (g.p_WC_W - pose.p_WJ_W).norm();
    std::printf("[measured] straight centreline truck rolled %.2f deg: joint error %.4f m (stiff prior), %.4f m "
                "(geometric prior), tilt-only %.4f m\n", phi_deg, std::abs(lateral), err, 2.4 * phi);
    EXPECT_GT(err, 1e-4);
    EXPECT_LT(err, 1.05 * 2.4 * phi);
  }
  // Articulated by 19 deg (the figure-8 lobes) the same layout sees both rolls.
  Pose pose;
  pose.R_WF = Attitude(0.4, 0.02, DegToRad(2.0));
  pose.R_WR = Attitude(0.4 - DegToRad(19.0), -0.01, DegToRad(-1.0));
  const TruckState s = TruckStateFromAntennas(Antennas(layout, pose), layout, ControlPointRotation::kAttitude);
  EXPECT_GT(s.roll_observability_m_per_rad, 0.5);
  EXPECT_LT((s.p_WC_W - pose.p_WJ_W).norm(), 1e-4);
}

// The antenna covariance sets the balance with the roll prior: antennas known to 1e-7 m give the
// geometric solution (the truck's joint), antennas known to 10 m leave the rolls at the prior
// (the least tilt, kYawTilt's joint) - to within the prior's share of each.
TEST(TruckState, AttitudeWeightsTheMismatchByTheAntennaCovariance) {
  const AntennaLayout layout = AsymmetricLayouts()[0];
  Pose pose;
  pose.R_WF = Attitude(0.3, 0.04, DegToRad(3.0));
  pose.R_WR = Attitude(0.3 - 0.4, -0.02, DegToRad(-2.0));
  const auto p = Antennas(layout, pose);
  const Eigen::Matrix<double, 12, 12> tight = 1e-14 * Eigen::Matrix<double, 12, 12>::Identity();
  const Eigen::Matrix<double, 12, 12> loose = 100.0 * Eigen::Matrix<double, 12, 12>::Identity();
  AttitudeOptions opt;
  opt.joint_mismatch_sigma_m = 1e-9;
  opt.antenna_covariance_m2 = &tight;
  const TruckState a = TruckStateFromAntennas(p, layout, ControlPointRotation::kAttitude, nullptr, opt);
  EXPECT_LT((a.p_WC_W - pose.p_WJ_W).norm(), 1e-6);
  opt.antenna_covariance_m2 = &loose;
  const TruckState b = TruckStateFromAntennas(p, layout, ControlPointRotation::kAttitude, nullptr, opt);
  const TruckState tilt = TruckStateFromAntennas(p, layout, ControlPointRotation::kYawTilt);
  EXPECT_GT((tilt.p_WC_W - pose.p_WJ_W).norm(), 0.04);
  EXPECT_LT((b.p_WC_W - tilt.p_WC_W).norm(), 0.01 * (tilt.p_WC_W - pose.p_WJ_W).norm());
}

// A straight centreline truck on a crossfall rolled 4.6 deg (8 %): the joint cannot see it, an
// inclinometer on each section can. With readings off by +-0.05 deg and that sigma the joint is
// found to about depth x reading error (2.5 m x 0.05 deg = 2.2 mm; 3 mm allowed), against
// 2.4 m x 0.08 rad = 19 cm without them. The Jacobian with inclinometers matches differences.
TEST(TruckState, InclinometersMakeTheUnseenRollObservable) {
  const AntennaLayout layout;
  const double phi = std::atan(0.08);
  Pose pose;
  pose.R_WF = Rz(0.4) * Rx(phi);
  pose.R_WR = Rz(0.4) * Rx(phi);
  const auto p = Antennas(layout, pose);
  AttitudeOptions opt;
  opt.inclinometer_sigma_rad = DegToRad(0.05);
  opt.inclinometer_roll_front_rad = phi + DegToRad(0.05);
  opt.inclinometer_roll_rear_rad = phi - DegToRad(0.05);
  TruckStateJacobian jac;
  const TruckState s = TruckStateFromAntennas(p, layout, ControlPointRotation::kAttitude, &jac, opt);
  const TruckState blind = TruckStateFromAntennas(p, layout, ControlPointRotation::kYawTilt);
  std::printf("[measured] 8 %% crossfall, straight centreline truck: joint error %.4f m with inclinometers, %.4f m "
              "tilt-only\n", (s.p_WC_W - pose.p_WJ_W).norm(), (blind.p_WC_W - pose.p_WJ_W).norm());
  EXPECT_LT((s.p_WC_W - pose.p_WJ_W).norm(), 3e-3);
  EXPECT_GT((blind.p_WC_W - pose.p_WJ_W).norm(), 0.15);
  const double h = 1e-6;
  for (int k = 0; k < 12; ++k) {
    auto plus = p, minus = p;
    plus[k / 3][k % 3] += h;
    minus[k / 3][k % 3] -= h;
    const TruckState a = TruckStateFromAntennas(plus, layout, ControlPointRotation::kAttitude, nullptr, opt);
    const TruckState b = TruckStateFromAntennas(minus, layout, ControlPointRotation::kAttitude, nullptr, opt);
    // Off r = 0 (the readings disagree with the geometry by 0.05 deg): Gauss-Newton's dropped terms.
    EXPECT_LT((jac.control_point.col(k) - (a.p_WC_W - b.p_WC_W) / (2 * h)).norm(), 2e-2) << k;
  }
}

TEST(TruckState, AttitudeJacobianMatchesCentralDifferences) {
  RandomStream rng(12, "truck_state_attitude_jacobian");
  for (const AntennaLayout& layout : AsymmetricLayouts()) {
    for (double off_rigid_m : {0.0, 1e-3}) {
      Pose pose;
      pose.R_WF = Attitude(rng.Uniform(-kPi, kPi), 0.05, -0.04);
      pose.R_WR = Attitude(rng.Uniform(-kPi, kPi), -0.03, 0.06);
      std::array<Eigen::Vector3d, kNumAntennas> p = Antennas(layout, pose);
      for (auto& v : p) v += Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * off_rigid_m;
      TruckStateJacobian jac;
      TruckStateFromAntennas(p, layout, ControlPointRotation::kAttitude, &jac);
      // Exact on a rigid truck; off it the Gauss-Newton derivative of the rolls drops terms of
      // order |r| / observability (1 mm here against >= 0.3 m/rad: a few 1e-3 relative).
      const double tol = off_rigid_m == 0.0 ? 1e-6 : 2e-2;
      // With a stiff prior the rolls sit off r = 0 even for a rigid truck (the same dropped terms).
      AttitudeOptions stiff;
      stiff.joint_mismatch_sigma_m = 3e-3;
      TruckStateJacobian jac_stiff;
      TruckStateFromAntennas(p, layout, ControlPointRotation::kAttitude, &jac_stiff, stiff);
      const double h = 1e-6;
      for (int k = 0; k < 12; ++k) {
        auto plus = p, minus = p;
        plus[k / 3][k % 3] += h;
        minus[k / 3][k % 3] -= h;
        const TruckState a = TruckStateFromAntennas(plus, layout, ControlPointRotation::kAttitude);
        const TruckState b = TruckStateFromAntennas(minus, layout, ControlPointRotation::kAttitude);
        EXPECT_NEAR(jac.heading(k), WrapToPi(a.heading_rad - b.heading_rad) / (2 * h), tol) << k;
        EXPECT_NEAR(jac.heading_rear(k), WrapToPi(a.heading_rear_rad - b.heading_rear_rad) / (2 * h), tol) << k;
        EXPECT_NEAR(jac.articulation(k), WrapToPi(a.articulation_rad - b.articulation_rad) / (2 * h), tol) << k;
        const Eigen::Vector3d dc = (a.p_WC_W - b.p_WC_W) / (2 * h);
        EXPECT_LT((jac.control_point.col(k) - dc).norm(), tol) << k;
        const TruckState as = TruckStateFromAntennas(plus, layout, ControlPointRotation::kAttitude, nullptr, stiff);
        const TruckState bs = TruckStateFromAntennas(minus, layout, ControlPointRotation::kAttitude, nullptr, stiff);
        EXPECT_LT((jac_stiff.control_point.col(k) - (as.p_WC_W - bs.p_WC_W) / (2 * h)).norm(), 2e-2) << k;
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

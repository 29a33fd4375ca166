#include "sim/truck/route.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"

namespace adt::sim {
namespace {

TEST(RouteTest, ArticulationForCurvatureInvertsTheSteadyTurn) {
  const double l_f = 3.4, l_r = 3.45;
  for (double gamma_deg : {-44.0, -30.0, -10.0, -1.0, 0.0, 1.0, 10.0, 30.0, 44.0}) {
    const double gamma = DegToRad(gamma_deg);
    const double kappa = CurvatureForArticulation(gamma, l_f, l_r);
    EXPECT_NEAR(ArticulationForCurvature(kappa, l_f, l_r), gamma, 1e-12) << gamma_deg;
    EXPECT_EQ(std::signbit(kappa), std::signbit(gamma)) << "positive articulation must turn left";
  }
  // Hand value: gamma = 90 deg gives R_f = l_r (cos 90 = 0).
  EXPECT_NEAR(CurvatureForArticulation(kPi / 2, l_f, l_r), 1.0 / l_r, 1e-12);
}

TEST(RouteTest, Figure8HasTheClosedFormLengthAndStartsHeadingAlongTheRoute) {
  RouteOptions route;
  route.kind = RouteKind::kFigure8;
  route.figure8_lobe_radius_m = 20.0;
  route.heading_deg = 30.0;
  route.start_x_m = 5.0;
  route.start_y_m = -2.0;
  const ReferencePath path = BuildReferencePath(route);
  EXPECT_TRUE(path.closed);
  // Four straights of length r and two 270-degree arcs.
  EXPECT_NEAR(path.length_m, (4.0 + 3.0 * kPi) * 20.0, 0.05);
  EXPECT_NEAR(path.start_heading_rad, DegToRad(30.0), 1e-9);
  EXPECT_NEAR(path.points_W.front().x(), 5.0, 1e-12);
  EXPECT_NEAR(path.points_W.front().y(), -2.0, 1e-12);
  for (std::size_t i = 1; i < path.points_W.size(); ++i) {
    EXPECT_LE((path.points_W[i] - path.points_W[i - 1]).norm(), 0.1 + 1e-9);
  }
  // The route crosses itself at the start: points of the second straight pass within 0.1 m.
  int crossings = 0;
  for (const auto& p : path.points_W) crossings += (p - path.points_W.front()).norm() < 0.06;
  EXPECT_GE(crossings, 2);
}

TEST(RouteTest, CircleIsAtConstantRadiusAndTurnsLeft) {
  RouteOptions route;
  route.kind = RouteKind::kCircle;
  route.circle_radius_m = 15.0;
  const ReferencePath path = BuildReferencePath(route);
  for (const auto& p : path.points_W) EXPECT_NEAR((p - Eigen::Vector2d(0.0, 15.0)).norm(), 15.0, 1e-9);
  EXPECT_NEAR(path.length_m, 2.0 * kPi * 15.0, 0.01);
  EXPECT_GT(path.points_W[10].y(), 0.0);  // left of the start heading (east)
}

TEST(RouteTest, DistanceToPathOfAnOpenPolyline) {
  RouteOptions route;
  route.kind = RouteKind::kWaypoints;
  route.waypoints = {{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}};
  const ReferencePath path = BuildReferencePath(route);
  EXPECT_FALSE(path.closed);
  EXPECT_NEAR(path.length_m, 20.0, 1e-9);
  EXPECT_NEAR(DistanceToPath(path, Eigen::Vector2d(5.0, 1.5)), 1.5, 1e-9);
  EXPECT_NEAR(DistanceToPath(path, Eigen::Vector2d(12.0, 5.0)), 2.0, 1e-9);
  EXPECT_NEAR(DistanceToPath(path, Eigen::Vector2d(-3.0, -4.0)), 5.0, 1e-9);
}

}  // namespace
}  // namespace adt::sim

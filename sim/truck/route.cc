#include "sim/truck/route.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/angles.h"

namespace adt::sim {
namespace {

constexpr double kSpacingM = 0.1;

// Appends a straight from `from` to `to`, excluding `from`. By value: callers pass out->back().
void AppendLine(Eigen::Vector2d from, Eigen::Vector2d to, std::vector<Eigen::Vector2d>* out) {
  const double length = (to - from).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(length / kSpacingM)));
  for (int i = 1; i <= n; ++i) out->push_back(from + (to - from) * (static_cast<double>(i) / n));
}

// Appends an arc about `centre` from angle a0 sweeping `sweep` (rad, + = CCW), excluding a0.
void AppendArc(const Eigen::Vector2d& centre, double radius, double a0, double sweep,
               std::vector<Eigen::Vector2d>* out) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) * radius / kSpacingM)));
  for (int i = 1; i <= n; ++i) {
    const double a = a0 + sweep * (static_cast<double>(i) / n);
    out->push_back(centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
}

}  // namespace

ReferencePath BuildReferencePath(const RouteOptions& route) {
  ReferencePath path;
  std::vector<Eigen::Vector2d> local;  // generated routes: start at origin heading +x
  local.emplace_back(0.0, 0.0);
  switch (route.kind) {
    case RouteKind::kStatic:
      AppendLine(local.back(), Eigen::Vector2d(10.0, 0.0), &local);
      break;
    case RouteKind::kStraight:
      AppendLine(local.back(), Eigen::Vector2d(route.straight_length_m, 0.0), &local);
      break;
    case RouteKind::kCircle: {
      const double r = route.circle_radius_m;
      AppendArc(Eigen::Vector2d(0.0, r), r, -kPi / 2.0, 2.0 * kPi, &local);
      local.pop_back();  // the closing point equals the first
      path.closed = true;
      break;
    }
    case RouteKind::kFigure8: {
      // Built with straights at +-45 deg through the origin and lobe centres at (+-sqrt(2) r, 0),
      // then rotated by -45 deg so the start heading is +x. First lobe turns right (clockwise).
      const double r = route.figure8_lobe_radius_m;
      const double a = std::sqrt(2.0) * r;
      std::vector<Eigen::Vector2d> p;
      p.emplace_back(0.0, 0.0);
      AppendLine(p.back(), Eigen::Vector2d(a / 2, a / 2), &p);
      AppendArc(Eigen::Vector2d(a, 0.0), r, 3.0 * kPi / 4.0, -1.5 * kPi, &p);  // to (a/2, -a/2)
      AppendLine(p.back(), Eigen::Vector2d(-a / 2, a / 2), &p);                // through the origin
      AppendArc(Eigen::Vector2d(-a, 0.0), r, kPi / 4.0, 1.5 * kPi, &p);        // to (-a/2, -a/2)
      AppendLine(p.back(), Eigen::Vector2d(0.0, 0.0), &p);
      p.pop_back();
      const Eigen::Rotation2Dd rot(-kPi / 4.0);
      local.clear();
      for (const auto& q : p) local.push_back(rot * q);
      path.closed = true;
      break;
    }
    case RouteKind::kWaypoints:
      local.clear();
      break;
  }

  if (route.kind == RouteKind::kWaypoints) {
    path.points_W.emplace_back(route.waypoints.front().x_m, route.waypoints.front().y_m);
    for (std::size_t i = 1; i < route.waypoints.size(); ++i) {
      AppendLine(path.points_W.back(), Eigen::Vector2d(route.waypoints[i].x_m, route.waypoints[i].y_m),
                 &path.points_W);
    }
  } else {
    const Eigen::Rotation2Dd rot(DegToRad(route.heading_deg));
    const Eigen::Vector2d start(route.start_x_m, route.start_y_m);
    for (const auto& q : local) path.points_W.push_back(start + rot * q);
  }
  const auto& pts = path.points_W;
  for (std::size_t i = 1; i < pts.size(); ++i) path.length_m += (pts[i] - pts[i - 1]).norm();
  if (path.closed) path.length_m += (pts.front() - pts.back()).norm();
  const Eigen::Vector2d d = pts[1] - pts[0];
  path.start_heading_rad = std::atan2(d.y(), d.x());
  return path;
}

double CurvatureForArticulation(double articulation_rad, double l_f_m, double l_r_m) {
  return std::sin(articulation_rad) / (l_f_m * std::cos(articulation_rad) + l_r_m);
}

double ArticulationForCurvature(double curvature_per_m, double l_f_m, double l_r_m) {
  const double k = std::abs(curvature_per_m);
  const double s = k * l_r_m / std::sqrt(1.0 + k * k * l_f_m * l_f_m);
  if (s > 1.0) return std::numeric_limits<double>::quiet_NaN();
  const double gamma = std::atan(k * l_f_m) + std::asin(s);
  return curvature_per_m < 0.0 ? -gamma : gamma;
}

double DistanceToPath(const ReferencePath& path, const Eigen::Vector2d& p_W, int* nearest_index) {
  const auto& pts = path.points_W;
  const int n = static_cast<int>(pts.size());
  const int segments = path.closed ? n : n - 1;
  double best = std::numeric_limits<double>::infinity();
  int best_index = 0;
  for (int i = 0; i < segments; ++i) {
    const Eigen::Vector2d& a = pts[i];
    const Eigen::Vector2d& b = pts[(i + 1) % n];
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p_W - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    const double d = (a + t * ab - p_W).norm();
    if (d < best) {
      best = d;
      best_index = t < 0.5 ? i : (i + 1) % n;
    }
  }
  if (nearest_index) *nearest_index = best_index;
  return best;
}

}  // namespace adt::sim

// Polyline helpers shared by the route follower (sim/truck) and the road metrics (bench/eval).
//
// Usage:
//   const double step_m = adt::MaxSegmentLength(path.points_W, path.closed);
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <vector>

namespace adt {

// Longest segment of the polyline (the closing segment last -> first included when `closed`), m:
// any two vertices i < j are then at most (j - i) times it apart, the bound the nearest-point
// searches skip far vertices by.
inline double MaxSegmentLength(const std::vector<Eigen::Vector2d>& pts, bool closed) {
  double longest = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) longest = std::max(longest, (pts[i] - pts[i - 1]).norm());
  if (closed && pts.size() > 1) longest = std::max(longest, (pts.front() - pts.back()).norm());
  return longest;
}

}  // namespace adt

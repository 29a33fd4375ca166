#include "bench/layout_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>

namespace adt::bench {

namespace {

// Length range of the pair of layout antennas (a, b) over articulations |phi| <= max (rotation of
// the front section about the joint's vertical axis).
void ExpectedRange(const AntennaLayout& layout, int a, int b, double max_rad, double* lo, double* hi) {
  const Eigen::Vector3d pa = layout.p_JA(a), pb = layout.p_JA(b);
  if (AntennaLayout::OnFront(a) == AntennaLayout::OnFront(b)) {
    *lo = *hi = (pa - pb).norm();
    return;
  }
  const Eigen::Vector3d pf = AntennaLayout::OnFront(a) ? pa : pb, pr = AntennaLayout::OnFront(a) ? pb : pa;
  *lo = 1e300;
  *hi = 0.0;
  constexpr int kSteps = 240;
  for (int i = 0; i <= kSteps; ++i) {
    const double phi = -max_rad + 2.0 * max_rad * i / kSteps;
    const Eigen::Vector3d rf(std::cos(phi) * pf.x() - std::sin(phi) * pf.y(), std::sin(phi) * pf.x() + std::cos(phi) * pf.y(), pf.z());
    const double d = (rf - pr).norm();
    *lo = std::min(*lo, d);
    *hi = std::max(*hi, d);
  }
}

}  // namespace

LayoutCheck CheckLayout(const std::vector<GnssEpoch>& log, const AntennaLayout& layout, const LayoutCheckOptions& options) {
  LayoutCheck out;
  const double max_rad = options.max_articulation_deg * M_PI / 180.0;
  std::array<double, kNumPairs> measured{};
  std::array<bool, kNumPairs> have{};
  for (int m = 0; m < kNumPairs; ++m) {
    std::vector<double> len;
    for (const GnssEpoch& e : log) {
      const BaselineSolution& b = e.moving_base[static_cast<std::size_t>(m)];
      if (b.status == FixStatus::kFix && b.b_W.allFinite()) len.push_back(b.b_W.norm());
    }
    if (static_cast<int>(len.size()) < options.min_fix_epochs) continue;
    std::nth_element(len.begin(), len.begin() + len.size() / 2, len.end());
    PairLengthCheck c;
    c.pair = m;
    c.fix_epochs = static_cast<int>(len.size());
    c.measured_m = measured[m] = len[len.size() / 2];
    have[m] = true;
    const AntennaPair p = kPairs[static_cast<std::size_t>(m)];
    ExpectedRange(layout, p.base, p.rover, max_rad, &c.expected_min_m, &c.expected_max_m);
    c.ok = c.measured_m >= c.expected_min_m - options.tolerance_m && c.measured_m <= c.expected_max_m + options.tolerance_m;
    out.ok &= c.ok;
    out.pairs.push_back(c);
  }
  if (out.ok) return out;
  // Which relabelling of the antennas would fit? (file antenna i is layout antenna perm[i])
  std::array<int, kNumAntennas> perm = {0, 1, 2, 3};
  std::string best;
  int best_moved = kNumAntennas + 1;
  while (std::next_permutation(perm.begin(), perm.end())) {
    bool fits = true;
    for (int m = 0; m < kNumPairs && fits; ++m) {
      if (!have[m]) continue;
      const AntennaPair p = kPairs[static_cast<std::size_t>(m)];
      double lo, hi;
      ExpectedRange(layout, perm[p.base], perm[p.rover], max_rad, &lo, &hi);
      fits = measured[m] >= lo - options.tolerance_m && measured[m] <= hi + options.tolerance_m;
    }
    int moved = 0;
    for (int i = 0; i < kNumAntennas; ++i) moved += perm[i] != i;
    if (!fits || moved >= best_moved) continue;
    best_moved = moved;
    std::ostringstream s;
    if (moved == 2) {
      std::vector<int> m;
      for (int i = 0; i < kNumAntennas; ++i)
        if (perm[i] != i) m.push_back(i + 1);
      s << "antennas " << m[0] << " and " << m[1] << " look swapped (the lengths fit the layout with them exchanged)";
    } else {
      s << "the antenna order looks permuted: the lengths fit the layout if file antennas 1 2 3 4 are layout antennas";
      for (int i = 0; i < kNumAntennas; ++i) s << ' ' << perm[i] + 1;
    }
    best = s.str();
  }
  out.likely_cause = !best.empty() ? best
                                   : "the layout does not describe this truck (check --truck and its truck.antennas), "
                                     "or a file is given for the wrong antenna or pair";
  return out;
}

std::string LayoutCheck::Message(const std::string& source) const {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << source << ": the baselines do not fit the truck layout:";
  for (const PairLengthCheck& c : pairs) {
    if (c.ok) continue;
    s << " pair " << PairLabel(c.pair) << " measures " << c.measured_m << " m (median of " << c.fix_epochs << " fixes), the layout ";
    if (c.expected_min_m == c.expected_max_m) {
      s << "says " << c.expected_min_m << " m;";
    } else {
      s << "allows " << c.expected_min_m << ".." << c.expected_max_m << " m;";
    }
  }
  s << " likely cause: " << likely_cause << ".";
  return s.str();
}

}  // namespace adt::bench

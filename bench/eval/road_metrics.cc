#include "bench/eval/road_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/angles.h"
#include "core/polyline.h"

namespace adt::eval {

namespace {

CrossTrackStats Stats(const std::vector<double>& xte) {
  CrossTrackStats s;
  if (xte.empty()) return s;
  std::vector<double> abs_values;
  abs_values.reserve(xte.size());
  double sum2 = 0.0;
  for (double e : xte) {
    sum2 += e * e;
    abs_values.push_back(std::abs(e));
  }
  s.rms_m = std::sqrt(sum2 / static_cast<double>(xte.size()));
  s.max_abs_m = *std::max_element(abs_values.begin(), abs_values.end());
  // Nearest-rank 95th percentile (selection: the same order statistic as a sort, in O(n)).
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(abs_values.size())));
  const auto at = abs_values.begin() + static_cast<std::ptrdiff_t>(std::max<std::size_t>(rank, 1) - 1);
  std::nth_element(abs_values.begin(), at, abs_values.end());
  s.p95_abs_m = *at;
  return s;
}

// Signed distance to segment i -> i+1 (left positive) and the unsigned one.
double SegmentSigned(const std::vector<Eigen::Vector2d>& pts, int i, int next, const Eigen::Vector2d& p, double* dist) {
  const Eigen::Vector2d& a = pts[i];
  const Eigen::Vector2d ab = pts[next] - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  const Eigen::Vector2d r = p - (a + t * ab);
  *dist = r.norm();
  const double cross = ab.x() * r.y() - ab.y() * r.x();
  return cross >= 0.0 ? *dist : -*dist;
}

}  // namespace

bool AnyInjectedFault(const GnssErrorTruth& e) {
  for (const auto& x : e.clas) {
    if (x.fault_id != 0) return true;
  }
  for (const auto& x : e.moving_base) {
    if (x.fault_id != 0) return true;
  }
  for (const auto& x : e.rtk) {
    if (x.fault_id != 0) return true;
  }
  return false;
}

bool RoadMetricsOptions::IsValid(std::string* why) const {
  for (double w : corridor_half_widths_m) {
    if (!(w > 0.0) || !std::isfinite(w)) {
      if (why) *why = "corridor_half_widths_m: every half-width must be a positive number of metres";
      return false;
    }
  }
  if (corridor_half_widths_m.size() > 8) {
    if (why) *why = "corridor_half_widths_m: at most 8 corridors";
    return false;
  }
  return true;
}

double SignedCrossTrack(const std::vector<Eigen::Vector2d>& pts, bool closed, const Eigen::Vector2d& p_W, int* hint,
                        double max_segment_m) {
  const int n = static_cast<int>(pts.size());
  if (n < 2) return n == 1 ? (p_W - pts[0]).norm() : 0.0;
  const int segments = closed ? n : n - 1;
  // `known_m`: a distance some segment of [from, to] has (infinity if none is known), the skip bound.
  auto search = [&](int from, int to, int* best_i, double known_m) {  // segment indices [from, to], wrapped if closed
    double best = std::numeric_limits<double>::infinity(), best_signed = 0.0;
    // In runs of consecutive segments (no modulo per segment: this runs twice per epoch over
    // 401 segments), in the order of [from, to] so the first of equal distances still wins.
    // With max_segment_m (L) far segments are skipped without changing the answer: every point
    // of segment i + m is within (m + 1) L of segment i's nearest point along the polyline, so
    // segment i + m is at least d_i - (m + 1) L from p; while that stays above the best so far or
    // known_m (1e-9 relative and 1e-9 m margins, far beyond rounding) it is not the nearest, nor
    // tied with it.
    const double step_m = max_segment_m * (1.0 + 1e-9);
    auto scan = [&](int lo, int hi) {  // segments [lo, hi), all valid
      for (int i = lo; i < hi; ++i) {
        const int next = i + 1 == n ? 0 : i + 1;
        double d = 0.0;
        const double s = SegmentSigned(pts, i, next, p_W, &d);
        if (d < best) {
          best = d;
          best_signed = s;
          *best_i = i;
        }
        if (!(step_m > 0.0)) continue;
        const double bound = std::min(best, known_m) * (1.0 + 1e-9) + 1e-9;
        const double skip = std::min((d - bound) / step_m - 2.0, static_cast<double>(hi - i));
        if (skip >= 1.0) i += static_cast<int>(skip);
      }
    };
    if (!closed) {
      scan(std::max(from, 0), std::min(to + 1, segments));
    } else {
      for (int k = from; k <= to;) {
        const int i = ((k % n) + n) % n;
        const int run = std::min(to + 1 - k, n - i);
        scan(i, i + run);
        k += run;
      }
    }
    return std::pair(best, best_signed);
  };
  int best_i = *hint;
  // 200 vertices (~20 m at the route's 0.1 m spacing) either side of the last answer.
  double known_m = std::numeric_limits<double>::infinity();  // the hint's own segment is in the window
  if (max_segment_m > 0.0 && *hint >= 0 && *hint < segments) {
    SegmentSigned(pts, *hint, *hint + 1 == n ? 0 : *hint + 1, p_W, &known_m);
  }
  auto [d, s] = search(*hint - 200, *hint + 200, &best_i, known_m);
  if (d > 0.5) std::tie(d, s) = search(0, segments - 1, &best_i, d);
  *hint = best_i;
  return s;
}

RoadMetricsAccumulator::RoadMetricsAccumulator(std::vector<Eigen::Vector2d> path_W, bool closed,
                                               RoadMetricsOptions options, double l_f_m, double l_r_m,
                                               double route_speed_mps)
    : path_W_(std::move(path_W)),
      closed_(closed),
      max_segment_m_(MaxSegmentLength(path_W_, closed_)),
      options_(std::move(options)),
      l_f_m_(l_f_m),
      l_r_m_(l_r_m) {
  m_.route_speed_mps = route_speed_mps;
  for (double w : options_.corridor_half_widths_m) m_.corridors.push_back({w, 0.0, 0.0, 0});
  outside_.assign(m_.corridors.size(), false);
}

void RoadMetricsAccumulator::Add(const TruthSample& truth, const RoadSample& sample) {
  // Axle centres in the E-N plane: front axle l_f ahead of the joint along the front section,
  // rear bogie centre l_r behind it along the rear section.
  const Eigen::Vector2d p_front = (truth.X_WF * Eigen::Vector3d(l_f_m_, 0.0, 0.0)).head<2>();
  const Eigen::Vector2d p_rear = (truth.X_WR * Eigen::Vector3d(-l_r_m_, 0.0, 0.0)).head<2>();
  const double e_front = SignedCrossTrack(path_W_, closed_, p_front, &hint_front_, max_segment_m_);
  const double e_rear = SignedCrossTrack(path_W_, closed_, p_rear, &hint_rear_, max_segment_m_);
  series_.t_sec.push_back(truth.t_sec);
  series_.front_xte_m.push_back(e_front);
  series_.rear_xte_m.push_back(e_rear);
  series_.p_front_W.push_back(p_front);
  series_.fault.push_back(sample.fault_active ? 1 : 0);
  series_.reacting.push_back(sample.reacting ? 1 : 0);

  const Eigen::Vector2d p = truth.p_WC_W.head<2>();
  const double dt = have_previous_ ? truth.t_sec - previous_t_sec_ : 0.0;
  const double ds = have_previous_ ? (p - previous_p_W_).norm() : 0.0;
  m_.distance_m += ds;
  speed_sum_ += truth.speed_mps;
  const double worst = std::max(std::abs(e_front), std::abs(e_rear));
  for (std::size_t c = 0; c < m_.corridors.size(); ++c) {
    const bool out = worst > m_.corridors[c].half_width_m;
    if (out) {
      m_.corridors[c].time_outside_sec += dt;
      m_.corridors[c].distance_outside_m += ds;
      if (!outside_[c]) ++m_.corridors[c].excursions;
    }
    outside_[c] = out;
  }
  m_.peak_articulation_rate_demand_deg_per_sec =
      std::max(m_.peak_articulation_rate_demand_deg_per_sec, RadToDeg(sample.peak_rate_demand_rad_per_sec));

  // Stops the safety reaction caused: moving -> standing while reacting.
  if (sample.reacting && reaction_start_sec_ < 0.0) reaction_start_sec_ = truth.t_sec;
  const bool standing = std::abs(truth.speed_mps) < options_.standstill_speed_mps;
  if (standing && !standing_ && sample.reacting && m_.route_speed_mps > 0.0) {
    ++m_.stops;
    m_.max_time_to_stop_sec = std::max(m_.max_time_to_stop_sec, truth.t_sec - reaction_start_sec_);
  }
  if (!sample.reacting) reaction_start_sec_ = -1.0;
  standing_ = standing;
  m_.reaction_events = sample.reaction_events;

  have_previous_ = true;
  previous_p_W_ = p;
  previous_t_sec_ = truth.t_sec;
  ++m_.epochs;
}

RoadMetrics RoadMetricsAccumulator::Finish() const {
  RoadMetrics m = m_;
  m.front = Stats(series_.front_xte_m);
  m.rear = Stats(series_.rear_xte_m);
  m.mean_speed_mps = m.epochs > 0 ? speed_sum_ / static_cast<double>(m.epochs) : 0.0;
  m.speed_loss_pct = m.route_speed_mps > 0.0 ? 100.0 * (1.0 - m.mean_speed_mps / m.route_speed_mps) : 0.0;
  return m;
}

std::vector<std::pair<std::string, double>> RoadMetricKeys(const RoadMetrics& m) {
  std::vector<std::pair<std::string, double>> out;
  auto xte = [&](const char* name, const CrossTrackStats& s) {
    out.emplace_back(std::string(name) + ".rms", s.rms_m);
    out.emplace_back(std::string(name) + ".p95", s.p95_abs_m);
    out.emplace_back(std::string(name) + ".max", s.max_abs_m);
  };
  xte("front_xte_m", m.front);
  xte("rear_xte_m", m.rear);
  for (const auto& c : m.corridors) {
    char name[48];
    std::snprintf(name, sizeof(name), "outside_%gm", c.half_width_m);
    for (char* q = name; *q != '\0'; ++q) {
      if (*q == '.') *q = 'p';  // dots separate the levels of a flat key: 0.5 m -> outside_0p5m
    }
    out.emplace_back(std::string(name) + ".time_sec", c.time_outside_sec);
    out.emplace_back(std::string(name) + ".distance_m", c.distance_outside_m);
    out.emplace_back(std::string(name) + ".excursions", c.excursions);
  }
  out.emplace_back("peak_rate_demand_deg_per_sec", m.peak_articulation_rate_demand_deg_per_sec);
  out.emplace_back("distance_m", m.distance_m);
  out.emplace_back("mean_speed_mps", m.mean_speed_mps);
  out.emplace_back("speed_loss_pct", m.speed_loss_pct);
  out.emplace_back("reaction_events", m.reaction_events);
  out.emplace_back("stops", m.stops);
  out.emplace_back("max_time_to_stop_sec", m.max_time_to_stop_sec);
  return out;
}

}  // namespace adt::eval

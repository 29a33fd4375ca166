// Road metrics of a run: what the truck actually did on the road, from truth only (evaluation;
// nothing here reaches a controller or an estimator). Meaningful open loop (the follower on
// truth) and closed loop (the follower on an estimate), so the two runs of one scenario and seed
// compare directly.
//
//  - cross-track error of the front axle centre and of the rear bogie centre against the route
//    (the front axle's reference path), signed left-positive, in the E-N plane: RMS, p95 of |e|,
//    max |e|. Where a route crosses itself (figure-8) the nearest branch counts: a wheel on the
//    other branch is still on the road;
//  - per corridor half-width: time and distance driven with either axle centre outside it, and
//    the number of excursions (entries);
//  - peak articulation-rate demand: the servo's rate request before the hydraulic limit;
//  - speed loss: 100 * (1 - mean speed / commanded route speed);
//  - closed loop: reaction events (safety reaction started), stops (the truck came to a standstill
//    while the route asked it to move) and the time from a reaction's start to its standstill.
//
// Usage:
//   eval::RoadMetricsAccumulator road(path_points_W, closed, options, l_f_m, l_r_m, route_speed_mps);
//   for (each epoch) road.Add(truth, sample);
//   eval::RoadMetrics m = road.Finish();
//   for (auto& [key, value] : eval::RoadMetricKeys(m)) ...   // "front_xte_m.rms", ...
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/fields.h"
#include "core/types.h"

namespace adt::eval {

struct RoadMetricsOptions {
  std::vector<double> corridor_half_widths_m = {1.0, 2.0, 4.0};
  double standstill_speed_mps = 0.05;  // slower than this counts as standing

  template <class V>
  void VisitFields(V& v) {
    v("corridor_half_widths_m", corridor_half_widths_m,
      Field("m", "road metrics: corridor half-widths around the route (e.g. 1 m tight, 2 m lane, 4 m road edge)"));
    v("standstill_speed_mps", standstill_speed_mps, Field("m/s", "road metrics: slower than this is a standstill").Positive());
  }
  bool IsValid(std::string* why) const;
};

// What the controllers did at one epoch (the simulation's readout), beside truth.
struct RoadSample {
  double speed_cmd_mps = 0.0;                 // the speed command after any safety limit
  double peak_rate_demand_rad_per_sec = 0.0;  // since the previous epoch
  bool reacting = false;                      // closed loop: the safety reaction is active
  int reaction_events = 0;                    // closed loop: cumulative count
  bool fault_active = false;                  // an injected fault is active (for the figure)
};

// An injected fault is active at this epoch (any stamped fault id).
bool AnyInjectedFault(const GnssErrorTruth& errors);

struct CrossTrackStats {
  double rms_m = 0.0;
  double p95_abs_m = 0.0;
  double max_abs_m = 0.0;
};

struct CorridorMetrics {
  double half_width_m = 0.0;
  double time_outside_sec = 0.0;
  double distance_outside_m = 0.0;
  int excursions = 0;
};

struct RoadMetrics {
  std::size_t epochs = 0;  // 0: not computed
  std::string feedback = "truth";  // what the route follower steered on (control.feedback)
  CrossTrackStats front;
  CrossTrackStats rear;
  std::vector<CorridorMetrics> corridors;
  double peak_articulation_rate_demand_deg_per_sec = 0.0;
  double distance_m = 0.0;
  double mean_speed_mps = 0.0;
  double route_speed_mps = 0.0;
  double speed_loss_pct = 0.0;
  int reaction_events = 0;
  int stops = 0;
  double max_time_to_stop_sec = 0.0;  // longest reaction start -> standstill (0 if none)
};

// Per-epoch cross-track series (for the figure), beside the metrics.
struct RoadSeries {
  std::vector<double> t_sec;
  std::vector<double> front_xte_m;
  std::vector<double> rear_xte_m;
  std::vector<Eigen::Vector2d> p_front_W;  // front axle centre (E, N)
  std::vector<char> fault;                 // 1 where an injected fault is active
  std::vector<char> reacting;              // 1 where the safety reaction is active
};

// Flat keys (prefix "road." in metrics.csv / FlattenMetrics): front_xte_m.<rms|p95|max>,
// rear_xte_m.<...>, outside_<w>m.<time_sec|distance_m|excursions>, peak_rate_demand_deg_per_sec,
// distance_m, mean_speed_mps, speed_loss_pct, reaction_events, stops, max_time_to_stop_sec.
std::vector<std::pair<std::string, double>> RoadMetricKeys(const RoadMetrics& m);

// Signed distance (left of the path direction positive) from p to a polyline; `hint` is the
// index of the nearest vertex last time (updated): a window around it is searched first and
// the whole polyline only when that window's answer is beyond 0.5 m. `max_segment_m` > 0 (the
// path's MaxSegmentLength, core/polyline.h) lets the search skip segments too far to be nearer;
// the answer is the same with or without it.
double SignedCrossTrack(const std::vector<Eigen::Vector2d>& path_W, bool closed, const Eigen::Vector2d& p_W, int* hint,
                        double max_segment_m = 0.0);

class RoadMetricsAccumulator {
 public:
  RoadMetricsAccumulator(std::vector<Eigen::Vector2d> path_W, bool closed, RoadMetricsOptions options, double l_f_m,
                         double l_r_m, double route_speed_mps);
  void Add(const TruthSample& truth, const RoadSample& sample);
  RoadMetrics Finish() const;
  const RoadSeries& series() const { return series_; }

 private:
  std::vector<Eigen::Vector2d> path_W_;
  bool closed_;
  double max_segment_m_;  // MaxSegmentLength of the path (the cross-track search's skip bound)
  RoadMetricsOptions options_;
  double l_f_m_, l_r_m_;
  RoadMetrics m_;
  RoadSeries series_;
  int hint_front_ = 0, hint_rear_ = 0;
  std::vector<bool> outside_;  // per corridor, at the previous epoch
  bool have_previous_ = false;
  Eigen::Vector2d previous_p_W_ = Eigen::Vector2d::Zero();
  double previous_t_sec_ = 0.0;
  double speed_sum_ = 0.0;
  bool standing_ = true;
  double reaction_start_sec_ = -1.0;  // start of the current reaction, -1 when none
};

}  // namespace adt::eval

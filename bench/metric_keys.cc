#include "bench/metric_keys.h"

#include <cmath>

namespace adt::bench {

namespace {

void AddQuantity(const std::string& prefix, const eval::QuantityMetrics& q, FlatMetrics* out) {
  // A quantity never estimated has no statistics: NaN, so nobody mistakes 0 for a perfect score.
  SampleStats s = q.stats;
  if (s.count == 0) {
    const double nan = std::nan("");
    s.mean = s.std = s.rms = s.p50 = s.p95 = s.max_abs = nan;
  }
  out->emplace_back(prefix + ".count", static_cast<double>(s.count));
  out->emplace_back(prefix + ".mean", s.mean);
  out->emplace_back(prefix + ".std", s.std);
  out->emplace_back(prefix + ".rms", s.rms);
  out->emplace_back(prefix + ".p50", s.p50);
  out->emplace_back(prefix + ".p95", s.p95);
  out->emplace_back(prefix + ".max", s.max_abs);
  out->emplace_back(prefix + ".availability_pct", q.availability_pct);
}

void AddMethod(const std::string& reference, const eval::MethodMetrics& m, bool with_nees, FlatMetrics* out) {
  const std::string p = reference + "." + m.method;
  AddQuantity(p + ".heading_deg", m.heading_deg, out);
  AddQuantity(p + ".articulation_deg", m.articulation_deg, out);
  AddQuantity(p + ".east_m", m.east_m, out);
  AddQuantity(p + ".north_m", m.north_m, out);
  AddQuantity(p + ".up_m", m.up_m, out);
  AddQuantity(p + ".horizontal_m", m.horizontal_m, out);
  AddQuantity(p + ".position_3d_m", m.position_3d_m, out);
  if (with_nees) {
    auto nees = [&](const char* name, const eval::NeesMetrics& n) {
      out->emplace_back(p + "." + name + ".mean", n.mean);
      out->emplace_back(p + "." + name + ".inside_95_pct", n.inside_95_pct);
    };
    nees("heading_nees", m.heading_nees);
    nees("articulation_nees", m.articulation_nees);
    nees("control_point_nees", m.control_point_nees);
  }
}

void AddRates(const std::string& prefix, const eval::StatusRates& r, FlatMetrics* out) {
  out->emplace_back(prefix + ".none_pct", r.none_pct);
  out->emplace_back(prefix + ".single_pct", r.single_pct);
  out->emplace_back(prefix + ".float_pct", r.float_pct);
  out->emplace_back(prefix + ".fix_pct", r.fix_pct);
}

}  // namespace

FlatMetrics FlattenMetrics(const eval::Metrics& metrics, const eval::FaultMetrics* faults) {
  FlatMetrics out;
  out.emplace_back("epochs", static_cast<double>(metrics.epochs));
  for (const auto& m : metrics.vs_truth) AddMethod("truth", m, true, &out);
  for (const auto& m : metrics.vs_reference) AddMethod("ref", m, false, &out);
  AddRates("inputs.clas_all", metrics.inputs.clas_all, &out);
  AddRates("inputs.moving_base_all", metrics.inputs.moving_base_all, &out);
  AddRates("inputs.rtk_all", metrics.inputs.rtk_all, &out);
  if (metrics.road.epochs > 0) {
    for (const auto& [key, v] : eval::RoadMetricKeys(metrics.road)) out.emplace_back("road." + key, v);
  }
  if (faults != nullptr) eval::AppendFaultMetricKeys(*faults, &out);
  return out;
}

bool FindMetric(const FlatMetrics& flat, const std::string& key, double* value) {
  for (const auto& [k, v] : flat) {
    if (k == key) {
      *value = v;
      return true;
    }
  }
  return false;
}

}  // namespace adt::bench

#include "bench/eval/fault_metrics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "bench/eval/json.h"
#include "core/angles.h"
#include "core/csv.h"
#include "core/error.h"

namespace adt::eval {
namespace {

bool Flagged(FactorVerdict v) { return v == FactorVerdict::kRejected || v == FactorVerdict::kDownWeighted; }

std::string AntennaName(int i) { return std::to_string(i + 1); }

// Target, index and label of a span from its kind and the measurements that carried it.
void Name(FaultSpan* s) {
  int first_clas = -1, first_pair = -1;
  for (int i = 0; i < kNumAntennas; ++i) {
    if (s->clas[i] && first_clas < 0) first_clas = i;
  }
  for (int m = 0; m < kNumPairs; ++m) {
    if (s->pairs[m] && first_pair < 0) first_pair = m;
  }
  // The antenna shared by every pair of the span (the base first, for a stale base).
  int shared = -1;
  for (int a = 0; a < kNumAntennas && shared < 0; ++a) {
    bool all = first_pair >= 0;
    for (int m = 0; m < kNumPairs; ++m) {
      if (s->pairs[m] && kPairs[m].base != a && (s->kind == FaultKind::kStaleBase || kPairs[m].rover != a)) all = false;
    }
    if (all) shared = a;
  }
  if (shared < 0 && first_pair >= 0) shared = kPairs[first_pair].base;
  switch (s->kind) {
    case FaultKind::kClasWrongFix:
    case FaultKind::kStuck:
    case FaultKind::kLatency:
    case FaultKind::kClasRefixBias: {
      s->target = FaultTarget::kClas;
      s->index = std::max(first_clas, 0);
      const char* prefix = s->kind == FaultKind::kClasWrongFix ? "clas_"
                           : s->kind == FaultKind::kStuck      ? "stuck_"
                           : s->kind == FaultKind::kLatency    ? "latency_"
                                                               : "clas_refix_";
      s->label = prefix + AntennaName(s->index);
      return;
    }
    case FaultKind::kPairWrongFix:
      s->target = FaultTarget::kMovingBase;
      s->index = std::max(first_pair, 0);
      s->label = "pair_" + std::string(PairLabel(s->index));
      return;
    case FaultKind::kClasJumpCommon:
      s->target = FaultTarget::kClasCommon;
      s->index = 0;
      s->label = "clas_common";
      return;
    case FaultKind::kAntennaWrongFix:
    case FaultKind::kAntennaSlip:
    case FaultKind::kStaleBase: {
      s->target = FaultTarget::kAntenna;
      s->index = std::max(shared, 0);
      const char* prefix = s->kind == FaultKind::kAntennaWrongFix ? "antenna_"
                           : s->kind == FaultKind::kAntennaSlip   ? "slip_"
                                                                  : "stale_base_";
      s->label = prefix + AntennaName(s->index);
      return;
    }
    default:
      s->target = first_pair >= 0 ? FaultTarget::kMovingBase : FaultTarget::kClas;
      s->index = std::max(first_pair >= 0 ? first_pair : first_clas, 0);
      s->label = std::string(ToString(s->kind)) + "_" + std::to_string(s->fault_id);
      return;
  }
}

}  // namespace

void FaultMetricsAccumulator::PeakSum::Add(double v) {
  if (!std::isfinite(v)) return;
  ++count;
  max_abs = std::max(max_abs, std::abs(v));
  sum_sq += v * v;
}

ErrorPeak FaultMetricsAccumulator::PeakSum::Get() const {
  ErrorPeak p;
  p.count = count;
  p.max_abs = count > 0 ? max_abs : std::nan("");
  p.rms = count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : std::nan("");
  return p;
}

FaultMetricsAccumulator::FaultMetricsAccumulator(std::vector<std::string> methods) : methods_(std::move(methods)) {
  clean_.resize(methods_.size());
  pooled_.resize(methods_.size());
}

void FaultMetricsAccumulator::Add(const TruthSample& truth, const GnssEpoch& gnss, const GnssErrorTruth& errors,
                                  const std::vector<StateEstimate>& per_method) {
  ADT_CHECK(per_method.size() == methods_.size());
  (void)gnss;
  const double t = truth.t_sec;
  if (epochs_ > 0 && t > last_t_sec_) interval_sec_ = t - last_t_sec_;
  last_t_sec_ = t;
  ++epochs_;

  // The spans active at this epoch, with the measurements that carry each (CLAS i, pair m).
  struct Here {
    std::size_t span;
    std::array<bool, kNumAntennas> clas{};
    std::array<bool, kNumPairs> pairs{};
  };
  std::vector<Here> active;
  bool clean = true;
  auto note = [&](const InjectedError& e, int clas, int pair) {
    if (e.is_wrong_fix) clean = false;
    if (e.fault_id == 0) return;
    clean = false;
    if (e.fault_kind == FaultKind::kDropout || (clas < 0 && pair < 0)) return;  // nothing to detect
    auto it = span_of_id_.find(e.fault_id);
    if (it == span_of_id_.end()) {
      FaultSpan s;
      s.fault_id = e.fault_id;
      s.kind = e.fault_kind;
      s.start_sec = t;
      s.size_m = e.fault.norm();
      it = span_of_id_.emplace(e.fault_id, spans_.size()).first;
      spans_.push_back(s);
      responses_.emplace_back(methods_.size());
    }
    auto here = std::find_if(active.begin(), active.end(), [&](const Here& h) { return h.span == it->second; });
    if (here == active.end()) {
      active.push_back({it->second});
      here = active.end() - 1;
      FaultSpan& s = spans_[it->second];
      s.end_sec = t;
      ++s.epochs;
    }
    FaultSpan& s = spans_[it->second];
    if (clas >= 0) here->clas[clas] = s.clas[clas] = true;
    if (pair >= 0) here->pairs[pair] = s.pairs[pair] = true;
  };
  for (int i = 0; i < kNumAntennas; ++i) note(errors.clas[i], i, -1);
  for (int m = 0; m < kNumPairs; ++m) note(errors.moving_base[m], -1, m);
  for (int i = 0; i < kNumAntennas; ++i) note(errors.rtk[i], -1, -1);

  for (std::size_t k = 0; k < methods_.size(); ++k) {
    const StateEstimate& e = per_method[k];
    const double heading_deg = e.heading_valid ? RadToDeg(WrapToPi(e.heading_rad - truth.heading_rad)) : std::nan("");
    const double articulation_deg =
        e.articulation_valid ? RadToDeg(WrapToPi(e.articulation_rad - truth.articulation_rad)) : std::nan("");
    const double horizontal_m = e.control_point_valid ? (e.p_WC_W - truth.p_WC_W).head<2>().norm() : std::nan("");
    if (clean) {
      Clean& c = clean_[k];
      ++c.epochs;
      auto count = [&](FactorVerdict v) {
        if (v == FactorVerdict::kAbsent) return;
        ++c.factors;
        c.flagged += Flagged(v);
        c.rejected += v == FactorVerdict::kRejected;
      };
      for (FactorVerdict v : e.clas_verdict) count(v);
      for (FactorVerdict v : e.rtk_verdict) count(v);
      for (FactorVerdict v : e.moving_base_verdict) count(v);
      c.heading.Add(heading_deg);
      c.articulation.Add(articulation_deg);
      c.horizontal.Add(horizontal_m);
      continue;
    }
    if (active.empty()) continue;  // faulty but nothing detectable (a dropout)
    Response& pooled = pooled_[k];
    pooled.heading.Add(heading_deg);
    pooled.articulation.Add(articulation_deg);
    pooled.horizontal.Add(horizontal_m);
    for (const Here& h : active) {
      Response& r = responses_[h.span][k];
      bool flagged = false, rejected = false;
      for (int i = 0; i < kNumAntennas; ++i) {
        if (!h.clas[i]) continue;
        flagged = flagged || Flagged(e.clas_verdict[i]);
        rejected = rejected || e.clas_verdict[i] == FactorVerdict::kRejected;
      }
      for (int m = 0; m < kNumPairs; ++m) {
        if (!h.pairs[m]) continue;
        flagged = flagged || Flagged(e.moving_base_verdict[m]);
        rejected = rejected || e.moving_base_verdict[m] == FactorVerdict::kRejected;
      }
      if (flagged && !r.r.detected) {
        r.r.detected = true;
        r.r.time_to_detection_sec = t - spans_[h.span].start_sec;
      }
      r.r.flagged_epochs += flagged;
      r.r.rejected_epochs += rejected;
      pooled.r.rejected_epochs += rejected;
      pooled.r.flagged_epochs += 1;  // faulty epochs counted per span
      r.heading.Add(heading_deg);
      r.articulation.Add(articulation_deg);
      r.horizontal.Add(horizontal_m);
    }
  }
}

FaultMetrics FaultMetricsAccumulator::Finish() const {
  FaultMetrics f;
  f.methods = methods_;
  f.epoch_interval_sec = interval_sec_;
  f.spans = spans_;
  for (FaultSpan& s : f.spans) Name(&s);
  for (const auto& per_span : responses_) {
    std::vector<FaultResponse> row;
    for (const Response& r : per_span) {
      FaultResponse out = r.r;
      out.excluded_sec = static_cast<double>(out.rejected_epochs) * interval_sec_;
      out.heading_deg = r.heading.Get();
      out.articulation_deg = r.articulation.Get();
      out.horizontal_m = r.horizontal.Get();
      row.push_back(out);
    }
    f.responses.push_back(row);
  }
  for (std::size_t k = 0; k < methods_.size(); ++k) {
    MethodFaultSummary s;
    s.method = methods_[k];
    s.spans = spans_.size();
    double ttd_sum = 0.0;
    for (std::size_t j = 0; j < spans_.size(); ++j) {
      if (f.responses[j][k].detected) {
        ++s.detected;
        ttd_sum += f.responses[j][k].time_to_detection_sec;
      }
    }
    s.detected_pct = s.spans > 0 ? 100.0 * static_cast<double>(s.detected) / static_cast<double>(s.spans) : 0.0;
    s.mean_time_to_detection_sec = s.detected > 0 ? ttd_sum / static_cast<double>(s.detected) : -1.0;
    const Response& p = pooled_[k];
    s.excluded_pct = p.r.flagged_epochs > 0
                         ? 100.0 * static_cast<double>(p.r.rejected_epochs) / static_cast<double>(p.r.flagged_epochs)
                         : 0.0;
    s.heading_deg = p.heading.Get();
    s.articulation_deg = p.articulation.Get();
    s.horizontal_m = p.horizontal.Get();
    const Clean& c = clean_[k];
    s.clean.epochs = c.epochs;
    s.clean.factors = c.factors;
    s.clean.flagged = c.flagged;
    s.clean.rejected = c.rejected;
    const double n = static_cast<double>(c.factors);
    s.clean.false_flag_pct = c.factors > 0 ? 100.0 * static_cast<double>(c.flagged) / n : 0.0;
    s.clean.false_reject_pct = c.factors > 0 ? 100.0 * static_cast<double>(c.rejected) / n : 0.0;
    s.clean.heading_deg = c.heading.Get();
    s.clean.articulation_deg = c.articulation.Get();
    s.clean.horizontal_m = c.horizontal.Get();
    f.summary.push_back(s);
  }
  return f;
}

void AppendFaultMetricKeys(const FaultMetrics& f, std::vector<std::pair<std::string, double>>* out) {
  out->emplace_back("faults.spans", static_cast<double>(f.spans.size()));
  // Labels in first-appearance order.
  std::vector<std::string> labels;
  for (const FaultSpan& s : f.spans) {
    if (std::find(labels.begin(), labels.end(), s.label) == labels.end()) labels.push_back(s.label);
  }
  for (std::size_t k = 0; k < f.summary.size(); ++k) {
    const MethodFaultSummary& s = f.summary[k];
    const std::string p = "faults." + s.method;
    out->emplace_back(p + ".detected_pct", s.detected_pct);
    out->emplace_back(p + ".mean_time_to_detection_sec", s.mean_time_to_detection_sec);
    out->emplace_back(p + ".excluded_pct", s.excluded_pct);
    auto peak = [&](const std::string& name, const ErrorPeak& e) {
      out->emplace_back(p + "." + name + ".max", e.max_abs);
      out->emplace_back(p + "." + name + ".rms", e.rms);
    };
    peak("heading_deg", s.heading_deg);
    peak("articulation_deg", s.articulation_deg);
    peak("horizontal_m", s.horizontal_m);
    out->emplace_back(p + ".clean.false_flag_pct", s.clean.false_flag_pct);
    out->emplace_back(p + ".clean.false_reject_pct", s.clean.false_reject_pct);
    out->emplace_back(p + ".clean.heading_deg.rms", s.clean.heading_deg.rms);
    out->emplace_back(p + ".clean.articulation_deg.rms", s.clean.articulation_deg.rms);
    out->emplace_back(p + ".clean.horizontal_m.rms", s.clean.horizontal_m.rms);
    for (const std::string& label : labels) {
      std::size_t n = 0, detected = 0;
      double ttd = 0.0, h = 0.0, a = 0.0, c = 0.0;
      for (std::size_t j = 0; j < f.spans.size(); ++j) {
        if (f.spans[j].label != label) continue;
        const FaultResponse& r = f.responses[j][k];
        ++n;
        if (r.detected) {
          ++detected;
          if (ttd >= 0.0) ttd = std::max(ttd, r.time_to_detection_sec);
        } else {
          ttd = -1.0;
        }
        auto mx = [](double acc, const ErrorPeak& e) { return e.count > 0 ? std::max(acc, e.max_abs) : acc; };
        h = mx(h, r.heading_deg);
        a = mx(a, r.articulation_deg);
        c = mx(c, r.horizontal_m);
      }
      const std::string q = p + "." + label;
      out->emplace_back(q + ".spans", static_cast<double>(n));
      out->emplace_back(q + ".detected_pct", 100.0 * static_cast<double>(detected) / static_cast<double>(n));
      out->emplace_back(q + ".time_to_detection_sec", ttd);
      out->emplace_back(q + ".heading_deg.max", h);
      out->emplace_back(q + ".articulation_deg.max", a);
      out->emplace_back(q + ".horizontal_m.max", c);
    }
  }
}

std::string FaultMetricsJson(const FaultMetrics& f) {
  std::vector<std::pair<std::string, double>> flat;
  AppendFaultMetricKeys(f, &flat);
  Json j = Json::object();
  for (const auto& [key, value] : flat) j[key] = value;
  return JsonText(j);
}

}  // namespace adt::eval

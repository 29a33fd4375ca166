#include "bench/eval/metrics.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "core/angles.h"
#include "core/csv.h"
#include "core/error.h"

namespace adt::eval {

namespace {

enum Quantity { kHeading = 0, kArticulation, kEast, kNorth, kUp, kHorizontal, kPosition3d };
constexpr double kTimeToleranceSec = 1e-6;

QuantityMetrics MakeQuantity(const std::vector<double>& values, std::size_t epochs) {
  QuantityMetrics q;
  q.stats = ComputeStats(values);
  std::vector<double> magnitudes(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) magnitudes[i] = std::abs(values[i]);
  q.p95_abs = Percentile(std::move(magnitudes), 0.95);
  q.epochs = epochs;
  q.availability_pct = epochs > 0 ? 100.0 * static_cast<double>(values.size()) / static_cast<double>(epochs) : 0.0;
  return q;
}

StatusRates Rates(const std::array<std::size_t, 4>& by_status) {
  StatusRates r;
  for (std::size_t n : by_status) r.count += n;
  if (r.count == 0) return r;
  const double scale = 100.0 / static_cast<double>(r.count);
  r.none_pct = scale * static_cast<double>(by_status[static_cast<int>(FixStatus::kNone)]);
  r.single_pct = scale * static_cast<double>(by_status[static_cast<int>(FixStatus::kSingle)]);
  r.float_pct = scale * static_cast<double>(by_status[static_cast<int>(FixStatus::kFloat)]);
  r.fix_pct = scale * static_cast<double>(by_status[static_cast<int>(FixStatus::kFix)]);
  return r;
}

}  // namespace

int FindMethod(const std::vector<MethodMetrics>& list, std::string_view method) {
  for (std::size_t k = 0; k < list.size(); ++k) {
    if (list[k].method == method) return static_cast<int>(k);
  }
  return -1;
}

MetricsAccumulator::MetricsAccumulator(std::vector<std::string> methods) : methods_(std::move(methods)) {
  for (std::size_t k = 0; k < methods_.size(); ++k) {
    for (std::size_t j = 0; j < k; ++j) ADT_CHECK(methods_[j] != methods_[k]);
    if (methods_[k] == kReferenceMethod) reference_index_ = static_cast<int>(k);
  }
  vs_truth_.resize(methods_.size());
  vs_reference_.resize(methods_.size());
  nees_.resize(methods_.size());
  reasons_.resize(methods_.size());
  degraded_.resize(methods_.size());
}

void MetricsAccumulator::AddErrors(const StateEstimate& e, bool heading_valid, double heading_ref_rad,
                                   bool articulation_valid, double articulation_ref_rad, bool position_valid,
                                   const Eigen::Vector3d& p_ref_W, ErrorSeries* series) {
  if (heading_valid) series->values[kHeading].push_back(RadToDeg(WrapToPi(e.heading_rad - heading_ref_rad)));
  if (articulation_valid) {
    series->values[kArticulation].push_back(RadToDeg(WrapToPi(e.articulation_rad - articulation_ref_rad)));
  }
  if (position_valid) {
    const Eigen::Vector3d d = e.p_WC_W - p_ref_W;
    series->values[kEast].push_back(d.x());
    series->values[kNorth].push_back(d.y());
    series->values[kUp].push_back(d.z());
    series->values[kHorizontal].push_back(d.head<2>().norm());
    series->values[kPosition3d].push_back(d.norm());
  }
}

void MetricsAccumulator::Add(const TruthSample& truth, const GnssEpoch& gnss,
                             const std::vector<StateEstimate>& per_method) {
  ADT_CHECK(per_method.size() == methods_.size());
  for (std::size_t k = 0; k < methods_.size(); ++k) {
    if (std::abs(per_method[k].t_sec - truth.t_sec) > kTimeToleranceSec) {
      throw InputError("estimate of method '" + methods_[k] + "' at t_sec " + FormatDouble(per_method[k].t_sec) +
                       " is paired with truth at t_sec " + FormatDouble(truth.t_sec));
    }
  }
  ++epochs_;
  for (std::size_t k = 0; k < methods_.size(); ++k) {
    const StateEstimate& e = per_method[k];
    AddErrors(e, e.heading_valid, truth.heading_rad, e.articulation_valid, truth.articulation_rad,
              e.control_point_valid, truth.p_WC_W, &vs_truth_[k]);

    auto count = [&](const auto& reasons) {
      for (FactorReason r : reasons) {
        if (r != FactorReason::kNone) ++reasons_[k][static_cast<int>(r)];
      }
    };
    count(e.clas_reason);
    count(e.moving_base_reason);
    count(e.length_reason);
    count(e.rtk_reason);
    degraded_[k] += e.degraded;

    // NEES against truth.
    auto add_scalar = [](NeesSum* sum, bool valid, double error, double variance, double bound) {
      if (!valid) return;
      if (!(variance > 0.0) || !std::isfinite(variance)) {
        ++sum->no_covariance;
        return;
      }
      const double nees = error * error / variance;
      ++sum->count;
      sum->sum += nees;
      if (nees <= bound) ++sum->inside;
    };
    add_scalar(&nees_[k][0], e.heading_valid, WrapToPi(e.heading_rad - truth.heading_rad), e.heading_var_rad2,
               kChiSquare95Dof1);
    add_scalar(&nees_[k][1], e.articulation_valid, WrapToPi(e.articulation_rad - truth.articulation_rad),
               e.articulation_var_rad2, kChiSquare95Dof1);
    if (e.control_point_valid) {
      NeesSum& sum = nees_[k][2];
      const Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (e.cov_WC_W + e.cov_WC_W.transpose()));
      if (llt.info() != Eigen::Success || !e.cov_WC_W.allFinite()) {
        ++sum.no_covariance;
      } else {
        const Eigen::Vector3d d = e.p_WC_W - truth.p_WC_W;
        const double nees = d.dot(llt.solve(d));
        ++sum.count;
        sum.sum += nees;
        if (nees <= kChiSquare95Dof3) ++sum.inside;
      }
    }
  }
  if (reference_index_ >= 0) {
    const StateEstimate& ref = per_method[reference_index_];
    for (std::size_t k = 0; k < methods_.size(); ++k) {
      if (static_cast<int>(k) == reference_index_) continue;
      const StateEstimate& e = per_method[k];
      AddErrors(e, e.heading_valid && ref.heading_valid, ref.heading_rad,
                e.articulation_valid && ref.articulation_valid, ref.articulation_rad,
                e.control_point_valid && ref.control_point_valid, ref.p_WC_W, &vs_reference_[k]);
    }
  }
  for (int i = 0; i < kNumAntennas; ++i) {
    ++clas_[i].by_status[static_cast<int>(gnss.clas[i].status)];
    ++rtk_[i].by_status[static_cast<int>(gnss.rtk[i].status)];
  }
  for (int m = 0; m < kNumPairs; ++m) ++moving_base_[m].by_status[static_cast<int>(gnss.moving_base[m].status)];
}

MethodMetrics MetricsAccumulator::Summarise(const ErrorSeries& s, std::size_t epochs) {
  MethodMetrics m;
  m.heading_deg = MakeQuantity(s.values[kHeading], epochs);
  m.articulation_deg = MakeQuantity(s.values[kArticulation], epochs);
  m.east_m = MakeQuantity(s.values[kEast], epochs);
  m.north_m = MakeQuantity(s.values[kNorth], epochs);
  m.up_m = MakeQuantity(s.values[kUp], epochs);
  m.horizontal_m = MakeQuantity(s.values[kHorizontal], epochs);
  m.position_3d_m = MakeQuantity(s.values[kPosition3d], epochs);
  return m;
}

Metrics MetricsAccumulator::Finish() const {
  Metrics out;
  out.epochs = epochs_;
  out.methods = methods_;
  auto nees = [](const NeesSum& s, int dof, double bound) {
    NeesMetrics n;
    n.dof = dof;
    n.count = s.count;
    n.no_covariance = s.no_covariance;
    n.bound_95 = bound;
    if (s.count > 0) {
      n.mean = s.sum / static_cast<double>(s.count);
      n.inside_95_pct = 100.0 * static_cast<double>(s.inside) / static_cast<double>(s.count);
    }
    return n;
  };
  for (std::size_t k = 0; k < methods_.size(); ++k) {
    MethodMetrics m = Summarise(vs_truth_[k], epochs_);
    m.method = methods_[k];
    m.reference = "truth";
    m.heading_nees = nees(nees_[k][0], 1, kChiSquare95Dof1);
    m.articulation_nees = nees(nees_[k][1], 1, kChiSquare95Dof1);
    m.control_point_nees = nees(nees_[k][2], 3, kChiSquare95Dof3);
    m.factor_reasons = reasons_[k];
    m.degraded_epochs = degraded_[k];
    out.vs_truth.push_back(std::move(m));
  }
  if (reference_index_ >= 0) {
    for (std::size_t k = 0; k < methods_.size(); ++k) {
      if (static_cast<int>(k) == reference_index_) continue;
      MethodMetrics m = Summarise(vs_reference_[k], epochs_);
      m.method = methods_[k];
      m.reference = std::string(kReferenceMethod);
      m.heading_nees = nees({}, 1, kChiSquare95Dof1);
      m.articulation_nees = nees({}, 1, kChiSquare95Dof1);
      m.control_point_nees = nees({}, 3, kChiSquare95Dof3);
      out.vs_reference.push_back(std::move(m));
    }
  }
  std::array<std::size_t, 4> clas_all{}, mb_all{}, rtk_all{};
  for (int i = 0; i < kNumAntennas; ++i) {
    out.inputs.clas[i] = Rates(clas_[i].by_status);
    out.inputs.rtk[i] = Rates(rtk_[i].by_status);
    for (int s = 0; s < 4; ++s) {
      clas_all[s] += clas_[i].by_status[s];
      rtk_all[s] += rtk_[i].by_status[s];
    }
  }
  for (int m = 0; m < kNumPairs; ++m) {
    out.inputs.moving_base[m] = Rates(moving_base_[m].by_status);
    for (int s = 0; s < 4; ++s) mb_all[s] += moving_base_[m].by_status[s];
  }
  out.inputs.clas_all = Rates(clas_all);
  out.inputs.moving_base_all = Rates(mb_all);
  out.inputs.rtk_all = Rates(rtk_all);
  return out;
}

}  // namespace adt::eval

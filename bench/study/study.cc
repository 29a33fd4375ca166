#include "bench/study/study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include "bench/eval/fault_metrics.h"
#include "bench/pipeline.h"
#include "bench/scenario.h"
#include "core/angles.h"
#include "core/csv.h"
#include "core/error.h"
#include "estimator/epoch_estimator.h"
#include "render/figure.h"
#include "sim/gnss/gnss_emulator.h"
#include "sim/truck/truck_simulation.h"

namespace adt::bench {
namespace fs = std::filesystem;
namespace {

// The defence configurations, each a method beside the others on the same epochs.
std::vector<est::MethodOptions> Defences() {
  std::vector<est::MethodOptions> d;
  d.push_back(est::ProposedMethod());  // the paper: Huber on CLAS only
  auto add = [&](const std::string& name, auto edit) {
    est::MethodOptions m = est::ProposedMethod();
    m.name = name;
    edit(m);
    d.push_back(m);
  };
  add("mb_huber", [](est::MethodOptions& m) { m.moving_base_loss = est::RobustLoss::kHuber; });
  add("mb_cauchy", [](est::MethodOptions& m) { m.moving_base_loss = est::RobustLoss::kCauchy; });
  add("mb_dcs", [](est::MethodOptions& m) { m.moving_base_loss = est::RobustLoss::kDcs; });
  add("gate", [](est::MethodOptions& m) { m.chi2_gate = true; });
  add("consistency", [](est::MethodOptions& m) {
    m.check_baseline_length = m.check_loop_closure = m.check_hinge_radius = true;
  });
  add("temporal", [](est::MethodOptions& m) { m.check_temporal = true; });
  d.push_back(est::ProposedRobustMethod());
  return d;
}

const std::vector<double> kRocFalseAlarms = {1e-1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-9, 1e-12};

std::vector<est::MethodOptions> RocMethods() {
  std::vector<est::MethodOptions> d;
  for (std::size_t k = 0; k < kRocFalseAlarms.size(); ++k) {
    est::MethodOptions g = est::ProposedMethod();
    g.name = "roc_gate_" + std::to_string(k);
    g.chi2_gate = true;
    g.gate_false_alarm = kRocFalseAlarms[k];
    d.push_back(g);
    est::MethodOptions c = est::ProposedMethod();
    c.name = "roc_consistency_" + std::to_string(k);
    c.check_baseline_length = c.check_loop_closure = c.check_hinge_radius = true;
    c.consistency_false_alarm = kRocFalseAlarms[k];
    d.push_back(c);
  }
  return d;
}

struct RunOut {
  eval::FaultMetrics faults;
  std::vector<std::string> methods;
  std::vector<double> rms_heading_deg, rms_articulation_deg, rms_horizontal_m;  // all valid epochs
  std::vector<double> t_sec;                             // timeline (if kept)
  std::vector<std::vector<double>> heading_err_deg;      // [method][epoch]
  std::vector<std::vector<int>> pair_verdict;            // [method][epoch] verdict of timeline_pair
};

RunOut Simulate(Scenario s, const std::vector<est::MethodOptions>& methods, int timeline_pair,
                const std::atomic<bool>* cancel) {
  s.estimator.methods = methods;
  std::string why;
  if (!s.IsValid(&why)) throw InputError("study scenario '" + s.name + "': " + why);
  sim::TruckSimulation truck(s.truck, s.terrain, s.route);
  gnss::GnssEmulator emulator(s.gnss, s.seed);
  std::vector<est::EpochEstimator> estimators;
  RunOut out;
  for (const auto& m : methods) {
    estimators.emplace_back(m, s.estimator, s.truck.antennas);
    out.methods.push_back(m.name);
  }
  eval::FaultMetricsAccumulator acc(out.methods);
  const std::size_t n = methods.size();
  std::vector<double> sh(n), sa(n), sc(n);
  std::vector<std::size_t> nh(n), na(n), nc(n);
  out.heading_err_deg.resize(n);
  out.pair_verdict.resize(n);
  const std::size_t epochs = static_cast<std::size_t>(std::floor(s.duration_sec * s.gnss.rate_hz + 1e-9)) + 1;
  GnssEpoch epoch;
  GnssErrorTruth errors;
  std::vector<StateEstimate> est(n);
  for (std::size_t k = 0; k < epochs; ++k) {
    if (cancel != nullptr && cancel->load()) throw RunError("study interrupted");
    const double t = static_cast<double>(k) / s.gnss.rate_hz;
    truck.AdvanceTo(t);
    TruthSample truth = truck.Truth();
    truth.t_sec = t;
    emulator.Measure(truth, &epoch, &errors);
    for (std::size_t m = 0; m < n; ++m) {
      est[m] = estimators[m].Solve(epoch);
      const StateEstimate& e = est[m];
      const double h = e.heading_valid ? RadToDeg(WrapToPi(e.heading_rad - truth.heading_rad)) : std::nan("");
      if (e.heading_valid) sh[m] += h * h, ++nh[m];
      if (e.articulation_valid) {
        const double a = RadToDeg(WrapToPi(e.articulation_rad - truth.articulation_rad));
        sa[m] += a * a, ++na[m];
      }
      if (e.control_point_valid) sc[m] += (e.p_WC_W - truth.p_WC_W).head<2>().squaredNorm(), ++nc[m];
      if (timeline_pair >= 0) {
        out.heading_err_deg[m].push_back(h);
        out.pair_verdict[m].push_back(static_cast<int>(e.moving_base_verdict[timeline_pair]));
      }
    }
    if (timeline_pair >= 0) out.t_sec.push_back(t);
    acc.Add(truth, epoch, errors, est);
  }
  for (std::size_t m = 0; m < n; ++m) {
    auto rms = [](double s2, std::size_t c) { return c > 0 ? std::sqrt(s2 / static_cast<double>(c)) : std::nan(""); };
    out.rms_heading_deg.push_back(rms(sh[m], nh[m]));
    out.rms_articulation_deg.push_back(rms(sa[m], na[m]));
    out.rms_horizontal_m.push_back(rms(sc[m], nc[m]));
  }
  out.faults = acc.Finish();
  return out;
}

std::string F(double v, int digits = 3) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

void FaultTable(const std::string& title, const RunOut& r, std::ostringstream& md) {
  md << "### " << title << "\n\n";
  if (r.faults.spans.empty()) {
    md << "No fault span was injected in this run (the emulator drew none).\n\n";
    return;
  }
  md << "Spans: ";
  for (std::size_t j = 0; j < r.faults.spans.size() && j < 8; ++j) {
    const auto& s = r.faults.spans[j];
    md << (j ? ", " : "") << s.label << " " << F(s.start_sec, 2) << "-" << F(s.end_sec, 2) << " s (" << F(100 * s.size_m, 1)
       << " cm)";
  }
  if (r.faults.spans.size() > 8) md << ", ... (" << r.faults.spans.size() << " in all)";
  md << "\n\n| method | detected % | mean time to detection s | excluded % of faulty epochs | heading max / rms deg "
        "| articulation max / rms deg | control point horizontal max / rms cm |\n|---|---|---|---|---|---|---|\n";
  for (const auto& s : r.faults.summary) {
    md << "| " << s.method << " | " << F(s.detected_pct, 1) << " | "
       << (s.mean_time_to_detection_sec >= 0 ? F(s.mean_time_to_detection_sec, 2) : "-") << " | "
       << F(s.excluded_pct, 1) << " | " << F(s.heading_deg.max_abs) << " / " << F(s.heading_deg.rms) << " | "
       << F(s.articulation_deg.max_abs) << " / " << F(s.articulation_deg.rms) << " | "
       << F(100 * s.horizontal_m.max_abs, 1) << " / " << F(100 * s.horizontal_m.rms, 1) << " |\n";
  }
  md << "\n";
}

render::Colour Colour(std::size_t k) { return render::MethodColour(static_cast<int>(k)); }

void LineFigure(const std::string& path, const std::string& title, const std::vector<std::string>& names,
                const std::vector<double>& x, const std::vector<std::vector<double>>& y, const render::AxisSpec& xs,
                const render::AxisSpec& ys) {
  render::Canvas canvas(900, 560);
  render::Axes ax(canvas, {70, 40, 800, 480}, xs, ys);
  ax.DrawFrame();
  ax.Title(title);
  std::vector<render::LegendEntry> legend;
  for (std::size_t k = 0; k < names.size(); ++k) {
    render::LineStyle st{Colour(k), 2.0, k >= 6};
    ax.Line(x, y[k], st);
    ax.Points(x, y[k], Colour(k), 3.0);
    legend.push_back({names[k], Colour(k), render::LegendEntry::Kind::kLine, k >= 6});
  }
  render::DrawLegend(canvas, ax.plot_rect(), legend, render::Corner::kTopLeft);
  render::WritePngAtomic(canvas.ToImage(), path);
}

double MaxFinite(const std::vector<std::vector<double>>& y, double floor) {
  double m = floor;
  for (const auto& row : y) {
    for (double v : row) {
      if (std::isfinite(v)) m = std::max(m, v);
    }
  }
  return m;
}

}  // namespace

int CommandStudy(const StudyArgs& args, const std::atomic<bool>* cancel) {
  try {
    if (args.study != "ambiguity") throw InputError("unknown study '" + args.study + "' (known: ambiguity)");
    PrepareOutputDirectory(args.out_dir);
    fs::create_directories(fs::path(args.out_dir) / "plots");
    const std::vector<est::MethodOptions> defences = Defences();
    std::vector<std::string> names;
    for (const auto& d : defences) names.push_back(d.name);
    auto load = [&](const std::string& name, std::vector<std::string> overrides = {}) {
      return LoadScenarioFile((fs::path(args.scenario_dir) / (name + ".yaml")).string(), overrides);
    };
    std::ostringstream md, json, findings;
    std::vector<std::pair<std::string, double>> flat;
    md << "# Ambiguity-failure study (issue 7)\n\n"
       << "Generated by `adtbench study ambiguity" << (args.quick ? " --quick" : "") << "`. Each scenario of `"
       << args.scenario_dir << "` is simulated once; every defence configuration estimates the same epochs. "
       << "Defences: `proposed` (the paper: Huber 2.8 on CLAS, none on the moving base), `mb_huber` / `mb_cauchy` / "
       << "`mb_dcs` (kernel 2.8 sigma on the moving-base blocks too; DCS is the closed form of switchable "
       << "constraints), `gate` (chi-square gate 1e-4 per factor, re-solve), `consistency` (baseline length + loop "
       << "closure + hinge radius, 1e-6 per check), `temporal` (baseline jump against the last accepted value), "
       << "`proposed_robust` (all checks + gate). A fault counts as detected when the faulty factor's verdict is "
       << "rejected or down-weighted at one epoch of the span or more.\n\n";
    const std::string header = md.str();
    md.str("");

    // 1. Scheduled and random faults.
    const std::vector<std::pair<std::string, std::string>> fault_runs = {
        {"wrong_fix_pair_12", "single wrong fix, front pair 1-2"},
        {"wrong_fix_pair_34", "single wrong fix, rear pair 3-4"},
        {"wrong_fix_pair_13", "single wrong fix, cross pair 1-3"},
        {"wrong_fix_clas_3", "wrong CLAS fix, 1 L1 cycle, antenna 3"},
        {"wrong_fix_clas_3_x4", "wrong CLAS fix, 4 L1 cycles, antenna 3"},
        {"wrong_fix_clas_two", "wrong CLAS fixes on antennas 1 and 4"},
        {"clas_jump_common", "common-mode CLAS jump 30 cm"},
        {"burst_after_reinit", "wrong-fix bursts after re-initialisation"},
        {"long_float", "long CLAS float periods"},
        {"mb_loss", "loss of all moving-base fixes 60-90 s"},
    };
    md << "## Faults\n\n";
    RunOut timeline;
    for (const auto& [name, title] : fault_runs) {
      const RunOut r = Simulate(load(name), defences, name == "wrong_fix_pair_12" ? 0 : -1, cancel);
      if (name == "wrong_fix_pair_12") timeline = r;
      FaultTable(title + " (`" + name + "`)", r, md);
      if (!r.faults.spans.empty()) {
        // The defence with the smallest worst-case heading + articulation error during the fault.
        std::size_t best = 0;
        auto worst = [&](std::size_t k) {
          const auto& m = r.faults.summary[k];
          return std::max(m.heading_deg.max_abs, m.articulation_deg.max_abs);
        };
        for (std::size_t k = 1; k < r.faults.summary.size(); ++k) {
          if (worst(k) < worst(best) - 1e-9) best = k;
        }
        const auto& b = r.faults.summary[best];
        const auto& p = r.faults.summary[0];
        if (worst(best) > 0.99 * worst(0)) {
          findings << "- " << title << ": no defence improves on the paper's `" << p.method << "` by 1 % or more "
                   << "(worst heading/articulation error " << F(worst(0)) << " deg, control point "
                   << F(100 * p.horizontal_m.max_abs, 1) << " cm; detected by `" << p.method << "`: "
                   << F(p.detected_pct, 0) << " %).\n";
        } else {
          findings << "- " << title << ": best `" << b.method << "` (detected " << F(b.detected_pct, 0)
                   << " %, worst heading/articulation error " << F(worst(best)) << " deg, control point "
                   << F(100 * b.horizontal_m.max_abs, 1) << " cm) against the paper's `" << p.method << "` ("
                   << F(worst(0)) << " deg, " << F(100 * p.horizontal_m.max_abs, 1) << " cm).\n";
        }
      }
      std::vector<std::pair<std::string, double>> keys;
      eval::AppendFaultMetricKeys(r.faults, &keys);
      for (auto& [k, v] : keys) flat.emplace_back(name + "." + k, v);
      if (name == "mb_loss" || name == "long_float") {
        md << "RMS over the whole run (all valid epochs), heading / articulation deg, horizontal cm: ";
        for (std::size_t k = 0; k < r.methods.size(); ++k) {
          md << (k ? "; " : "") << r.methods[k] << " " << F(r.rms_heading_deg[k]) << " / " << F(r.rms_articulation_deg[k])
             << " / " << F(100 * r.rms_horizontal_m[k], 1);
        }
        md << "\n\n";
      }
      std::printf("study: %-22s %zu spans\n", name.c_str(), r.faults.spans.size());
    }

    // 2. Clean data: false rejections and accuracy cost.
    const double clean_sec = args.quick ? 120.0 : 600.0;
    const RunOut clean = Simulate(load("clean", {"duration_sec=" + F(clean_sec, 0)}), defences, -1, cancel);
    md << "## Clean figure-8 (" << F(clean_sec, 0) << " s, no injected fault)\n\n"
       << "| method | factors | false flag % (rejected or down-weighted) | false reject % | heading rms deg | "
          "articulation rms deg | horizontal rms cm | heading rms vs proposed % |\n|---|---|---|---|---|---|---|---|\n";
    const double ref_h = clean.faults.summary[0].clean.heading_deg.rms;
    for (const auto& s : clean.faults.summary) {
      md << "| " << s.method << " | " << s.clean.factors << " | " << F(s.clean.false_flag_pct, 3) << " | "
         << F(s.clean.false_reject_pct, 3) << " | " << F(s.clean.heading_deg.rms, 4) << " | "
         << F(s.clean.articulation_deg.rms, 4) << " | " << F(100 * s.clean.horizontal_m.rms, 2) << " | "
         << F(100.0 * (s.clean.heading_deg.rms / ref_h - 1.0), 1) << " |\n";
      flat.emplace_back("clean." + s.method + ".false_flag_pct", s.clean.false_flag_pct);
      flat.emplace_back("clean." + s.method + ".false_reject_pct", s.clean.false_reject_pct);
      flat.emplace_back("clean." + s.method + ".heading_deg.rms", s.clean.heading_deg.rms);
    }
    {
      double worst_flag = 0.0, worst_change = 0.0;
      std::string worst_flag_name, worst_change_name;
      for (const auto& c : clean.faults.summary) {
        const double change = std::abs(c.clean.heading_deg.rms / ref_h - 1.0) * 100.0;
        if (c.clean.false_flag_pct >= worst_flag) worst_flag = c.clean.false_flag_pct, worst_flag_name = c.method;
        if (change >= worst_change) worst_change = change, worst_change_name = c.method;
      }
      findings << "- Cost on clean data (" << F(clean_sec, 0) << " s figure-8): at most " << F(worst_flag, 3)
               << " % of factors flagged (`" << worst_flag_name << "`), heading RMS changed by at most "
               << F(worst_change, 1) << " % (`" << worst_change_name << "`).\n";
    }
    md << "\nThe reported CLAS covariance includes the error common to all antennas, which the solution absorbs, "
          "so whitened CLAS residuals stay small and the Huber kernel rarely activates on clean data.\n\n";

    // 3. Error vs wrong-fix rate.
    const std::vector<double> rates = args.quick ? std::vector<double>{0.0, 0.1, 0.3}
                                                 : std::vector<double>{0.0, 0.02, 0.05, 0.1, 0.2, 0.3};
    const int seeds = args.quick ? 1 : 3;
    std::vector<std::vector<double>> rate_h(defences.size(), std::vector<double>(rates.size(), 0.0));
    std::vector<std::vector<double>> rate_a = rate_h;
    for (std::size_t i = 0; i < rates.size(); ++i) {
      for (int s = 0; s < seeds; ++s) {
        const std::string p = F(rates[i], 3);
        const RunOut r = Simulate(load("random_wrong_fix", {"gnss.faults.clas_wrong_fix_probability=" + p,
                                                            "gnss.faults.mb_wrong_fix_probability=" + p,
                                                            "seed=" + std::to_string(900 + 17 * s)}),
                                  defences, -1, cancel);
        for (std::size_t k = 0; k < defences.size(); ++k) {
          rate_h[k][i] += r.rms_heading_deg[k] / seeds;
          rate_a[k][i] += r.rms_articulation_deg[k] / seeds;
        }
      }
    }
    md << "## Error vs wrong-fix rate\n\nRandom wrong fixes on CLAS and the moving base with the given probability "
          "per fix event (three sky losses force re-fixes), mean over " << seeds << " seed(s); whole-run RMS "
          "heading / articulation error in deg (`plots/error_vs_wrong_fix_rate.png`).\n\n| method |";
    for (double r : rates) md << " p=" << F(r, 2) << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < rates.size(); ++i) md << "---|";
    md << "\n";
    for (std::size_t k = 0; k < defences.size(); ++k) {
      md << "| " << names[k] << " |";
      for (std::size_t i = 0; i < rates.size(); ++i) md << " " << F(rate_h[k][i]) << " / " << F(rate_a[k][i]) << " |";
      md << "\n";
    }
    md << "\n";
    {
      const std::size_t last = rates.size() - 1;
      std::size_t best = 0;
      for (std::size_t k = 1; k < defences.size(); ++k) {
        if (rate_h[k][last] < rate_h[best][last]) best = k;
      }
      findings << "- Random wrong fixes at p = " << F(rates[last], 2) << " per fix event: best `" << names[best]
               << "` (heading RMS " << F(rate_h[best][last]) << " deg) against `" << names[0] << "` ("
               << F(rate_h[0][last]) << " deg)";
      for (std::size_t k = 0; k < defences.size(); ++k) {
        if (names[k] == "proposed_robust") findings << ", `proposed_robust` " << F(rate_h[k][last]) << " deg";
      }
      findings << ".\n";
    }
    LineFigure((fs::path(args.out_dir) / "plots" / "error_vs_wrong_fix_rate.png").string(),
               "Heading RMS vs wrong-fix probability per fix event", names, rates, rate_h,
               {0.0, rates.back(), "wrong-fix probability per fix event [-]"},
               {0.0, MaxFinite(rate_h, 0.2) * 1.05, "heading RMS [deg]"});

    // 4. ROC over thresholds: detection on the random-fault run vs false flags on the clean run.
    const std::vector<est::MethodOptions> roc = RocMethods();
    const RunOut roc_fault = Simulate(load("random_wrong_fix", {"gnss.faults.clas_wrong_fix_probability=0.2",
                                                                "gnss.faults.mb_wrong_fix_probability=0.2"}),
                                      roc, -1, cancel);
    const RunOut roc_clean = Simulate(load("clean", {"duration_sec=" + F(clean_sec, 0)}), roc, -1, cancel);
    std::vector<double> gx, gy, cx, cy;
    md << "## ROC over false-alarm thresholds\n\nDetection % of wrong-fix spans (random faults, p = 0.2) vs false "
          "flags % of clean factors (`plots/roc.png`). Clean false-flag rates include the CLAS Huber "
          "down-weighting, so the x axis starts at that floor.\n\n| false alarm | gate detected % | gate clean flag % | "
          "consistency detected % | consistency clean flag % |\n|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < kRocFalseAlarms.size(); ++k) {
      const auto& fg = roc_fault.faults.summary[2 * k];
      const auto& fc = roc_fault.faults.summary[2 * k + 1];
      const auto& cg = roc_clean.faults.summary[2 * k];
      const auto& cc = roc_clean.faults.summary[2 * k + 1];
      gx.push_back(cg.clean.false_flag_pct);
      gy.push_back(fg.detected_pct);
      cx.push_back(cc.clean.false_flag_pct);
      cy.push_back(fc.detected_pct);
      char pf[32];
      std::snprintf(pf, sizeof(pf), "%.0e", kRocFalseAlarms[k]);
      md << "| " << pf << " | " << F(fg.detected_pct, 1) << " | " << F(cg.clean.false_flag_pct, 3) << " | "
         << F(fc.detected_pct, 1) << " | " << F(cc.clean.false_flag_pct, 3) << " |\n";
    }
    md << "\n";
    {
      double xmax = 0.0;
      for (double v : gx) xmax = std::max(xmax, v);
      for (double v : cx) xmax = std::max(xmax, v);
      render::Canvas canvas(900, 560);
      render::Axes ax(canvas, {70, 40, 800, 480}, {0.0, xmax * 1.05 + 1e-3, "clean factors flagged [%]"},
                      {0.0, 100.0, "wrong-fix spans detected [%]"});
      ax.DrawFrame();
      ax.Title("ROC over false-alarm thresholds (1e-1 ... 1e-12)");
      ax.Line(gx, gy, {Colour(0), 2.0, false});
      ax.Points(gx, gy, Colour(0), 4.0);
      ax.Line(cx, cy, {Colour(1), 2.0, false});
      ax.Points(cx, cy, Colour(1), 4.0);
      render::DrawLegend(canvas, ax.plot_rect(), {{"chi-square gate", Colour(0)}, {"consistency checks", Colour(1)}},
                         render::Corner::kBottomRight);
      render::WritePngAtomic(canvas.ToImage(), (fs::path(args.out_dir) / "plots" / "roc.png").string());
    }

    // 5. Timeline of the 1-2 wrong fix.
    {
      render::Canvas canvas(1000, 600);
      std::vector<double> xs, ys;
      render::Axes ax(canvas, {70, 40, 900, 520}, {50.0, 100.0, "time [s]"}, {-1.0, 1.0, "heading error [deg]"});
      ax.DrawFrame();
      ax.Title("Wrong fix on pair 1-2 (60-90 s): heading error per defence; ticks = 1-2 rejected");
      ax.SpanX(60.0, 90.0, render::kGrey.WithAlpha(0.2));
      std::vector<render::LegendEntry> legend;
      for (std::size_t k = 0; k < timeline.methods.size(); ++k) {
        std::vector<double> t, h;
        for (std::size_t e = 0; e < timeline.t_sec.size(); ++e) {
          if (timeline.t_sec[e] < 50.0 || timeline.t_sec[e] > 100.0) continue;
          t.push_back(timeline.t_sec[e]);
          h.push_back(std::clamp(timeline.heading_err_deg[k][e], -0.99, 0.99));
          // A rejection tick row per method along the bottom.
          if (timeline.pair_verdict[k][e] >= static_cast<int>(FactorVerdict::kDownWeighted)) {
            const double y0 = 0.02 + 0.02 * static_cast<double>(k);
            ax.SpanX(timeline.t_sec[e], timeline.t_sec[e] + 0.05, Colour(k), y0, y0 + 0.015);
          }
        }
        ax.Line(t, h, {Colour(k), 1.3, k >= 6});
        legend.push_back({timeline.methods[k], Colour(k), render::LegendEntry::Kind::kLine, k >= 6});
      }
      render::DrawLegend(canvas, ax.plot_rect(), legend, render::Corner::kTopRight);
      render::WritePngAtomic(canvas.ToImage(), (fs::path(args.out_dir) / "plots" / "timeline_pair_12.png").string());
    }

    md << "## Figures\n\n![error vs rate](plots/error_vs_wrong_fix_rate.png)\n\n![ROC](plots/roc.png)\n\n"
          "![timeline](plots/timeline_pair_12.png)\n";
    json << "{\n";
    for (std::size_t i = 0; i < flat.size(); ++i) {
      const double v = flat[i].second;
      json << "  \"" << flat[i].first << "\": " << (std::isfinite(v) ? FormatDouble(v) : std::string("null"))
           << (i + 1 < flat.size() ? ",\n" : "\n");
    }
    json << "}\n";
    WriteFileAtomic((fs::path(args.out_dir) / "study.json").string(), json.str());
    WriteFileAtomic((fs::path(args.out_dir) / "report.md").string(),
                    header + "## Findings (computed from the tables below)\n\n" + findings.str() + "\n" + md.str());
    std::printf("study: report in %s\n", (fs::path(args.out_dir) / "report.md").string().c_str());
    return 0;
  } catch (const RunError& e) {
    const bool cancelled = cancel != nullptr && cancel->load();
    std::fprintf(stderr, "adtbench study: %s\n", e.what());
    return cancelled ? 130 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adtbench study: %s\n", e.what());
    return 1;
  }
}

}  // namespace adt::bench

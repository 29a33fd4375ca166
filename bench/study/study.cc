#include "bench/study/study.h"
#include "bench/study/closed_loop_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "bench/eval/fault_metrics.h"
#include "bench/eval/json.h"
#include "bench/metric_keys.h"
#include "bench/pipeline.h"
#include "bench/scenario.h"
#include "bench/yaml_fields.h"
#include "core/angles.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/stats.h"
#include "estimator/epoch_estimator.h"
#include "render/figure.h"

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


// One seed of one scenario, estimated by every method through the bench's epoch loop (RunScenario,
// the loop `adtbench run` uses) with only its small metric files written.
struct SeedRun {
  std::uint64_t seed = 0;
  eval::FaultMetrics faults;
  FlatMetrics flat;
  std::vector<std::string> methods;
  std::vector<double> t_sec;                         // timeline (if kept)
  std::vector<std::vector<double>> heading_err_deg;  // [method][epoch]
  std::vector<std::vector<int>> pair_verdict;        // [method][epoch] verdict of timeline_pair
};

SeedRun Simulate(Scenario s, const std::vector<est::MethodOptions>& methods, int timeline_pair,
                 const std::string& scratch_dir, const std::atomic<bool>* cancel) {
  s.estimator.methods = methods;
  s.output.write_truth = s.output.write_gnss = s.output.write_estimates = s.output.plots = false;
  std::string why;
  if (!s.IsValid(&why)) throw InputError("study scenario '" + s.name + "': " + why);
  SeedRun out;
  out.seed = s.seed;
  for (const auto& m : methods) out.methods.push_back(m.name);
  out.heading_err_deg.resize(methods.size());
  out.pair_verdict.resize(methods.size());
  RunConfig config;
  config.out_dir = scratch_dir;
  config.allow_plots = false;
  config.cancel = cancel;
  if (timeline_pair >= 0) {
    config.on_epoch = [&](const TruthSample& truth, const GnssEpoch&, const GnssErrorTruth&,
                          const std::vector<StateEstimate>& est) {
      out.t_sec.push_back(truth.t_sec);
      for (std::size_t m = 0; m < est.size(); ++m) {
        const StateEstimate& e = est[m];
        out.heading_err_deg[m].push_back(e.heading_valid ? RadToDeg(WrapToPi(e.heading_rad - truth.heading_rad))
                                                         : std::nan(""));
        out.pair_verdict[m].push_back(static_cast<int>(e.moving_base_verdict[timeline_pair]));
      }
    };
  }
  const RunResult r = RunScenario(s, config);
  out.faults = r.faults;
  out.flat = FlattenMetrics(r.metrics, &r.faults);
  return out;
}

std::string F(double v, int digits = 3) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// "mean [lo, hi]" of the finite values (95 % Student interval), "n k" appended when asked.
std::string Cell(const std::vector<double>& values, int digits, double scale = 1.0, bool with_n = false) {
  std::vector<double> v;
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(scale * x);
  }
  if (v.empty()) return "-";
  const MeanInterval m = ComputeMeanInterval(v);
  std::string text = F(m.mean, digits);
  if (m.n > 1) text += " [" + F(m.lo, digits) + ", " + F(m.hi, digits) + "]";
  if (with_n) text += " (n " + std::to_string(m.n) + ")";
  return text;
}

// Paired comparison of a defence with the reference over the same seeds: the 95 % interval of the
// mean difference (defence - reference). Worse / better only when the interval excludes zero.
struct Comparison {
  MeanInterval diff;
  int sign = 0;  // +1 significantly larger (worse for errors), -1 significantly smaller, 0 neither
};

Comparison Compare(const std::vector<double>& defence, const std::vector<double>& reference) {
  std::vector<double> d;
  for (std::size_t i = 0; i < defence.size() && i < reference.size(); ++i) {
    if (std::isfinite(defence[i]) && std::isfinite(reference[i])) d.push_back(defence[i] - reference[i]);
  }
  Comparison c;
  c.diff = ComputeMeanInterval(d);
  if (c.diff.n >= 2) {
    if (c.diff.lo > 0) c.sign = 1;
    if (c.diff.hi < 0) c.sign = -1;
  } else if (c.diff.n == 1 && c.diff.mean != 0) {
    c.sign = 0;  // one seed: no interval, no claim
  }
  return c;
}

std::string DiffText(const Comparison& c, int digits, const char* unit, double scale = 1.0) {
  return (c.diff.mean * scale >= 0 ? "+" : "") + F(c.diff.mean * scale, digits) + " " + unit + " [" +
         F(c.diff.lo * scale, digits) + ", " + F(c.diff.hi * scale, digits) + "]";
}

// What a defence is, from its resolved options (so the prose follows the configuration).
std::string Describe(const est::MethodOptions& m) {
  auto loss = [](est::RobustLoss l) {
    for (const auto& e : EnumNames(l)) {
      if (e.value == l) return std::string(e.name);
    }
    return std::string("?");
  };
  std::vector<std::string> parts;
  parts.push_back("CLAS " + loss(m.clas_loss) + (m.clas_loss != est::RobustLoss::kNone ? " " + F(m.clas_loss_sigmas, 1) + " sigma" : ""));
  parts.push_back("moving base " + loss(m.moving_base_loss) +
                  (m.moving_base_loss != est::RobustLoss::kNone ? " " + F(m.moving_base_loss_sigmas, 1) + " sigma" : ""));
  std::vector<std::string> checks;
  if (m.check_baseline_length) checks.push_back("baseline length");
  if (m.check_loop_closure) checks.push_back("loop closure");
  if (m.check_hinge_radius) checks.push_back("hinge radius");
  if (m.check_temporal) checks.push_back("temporal");
  if (!checks.empty()) {
    std::string c = "checks ";
    for (std::size_t i = 0; i < checks.size(); ++i) c += (i ? " + " : "") + checks[i];
    char fa[32];
    std::snprintf(fa, sizeof(fa), "%.0e", m.consistency_false_alarm);
    parts.push_back(c + " (" + fa + " per check)");
  }
  if (m.chi2_gate) {
    char fa[32];
    std::snprintf(fa, sizeof(fa), "%.0e", m.gate_false_alarm);
    parts.push_back(std::string("chi-square gate ") + fa + " per factor, at most " + std::to_string(m.gate_max_rejections));
  }
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? ", " : "") + parts[i];
  return out;
}

// The fault scenarios of a directory: every scenario file (sweep files, with a `base:` key, and the
// clean and random-fault inputs of the other sections excluded), in name order.
std::vector<fs::path> FaultScenarioFiles(const std::string& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) throw InputError("study: scenario directory '" + dir + "' does not exist");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    const std::string stem = e.path().stem().string();
    if (stem == "clean" || stem == "random_wrong_fix") continue;
    const YAML::Node root = ParseYamlFile(e.path().string());
    if (root.IsMap() && root["base"]) continue;  // a sweep over these scenarios
    files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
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
    const int seeds = args.seeds > 0 ? args.seeds : (args.quick ? 3 : 10);
    PrepareOutputDirectory(args.out_dir);
    fs::create_directories(fs::path(args.out_dir) / "plots");
    const std::string scratch = (fs::path(args.out_dir) / "runs").string();
    const std::vector<est::MethodOptions> defences = Defences();
    const std::size_t n_def = defences.size();
    std::vector<std::string> names;
    for (const auto& d : defences) names.push_back(d.name);
    const std::string& none = names[0];  // the paper's method: no moving-base defence
    if (args.closed_loop) {
      std::vector<std::pair<std::string, double>> keys;
      const std::string section =
          ClosedLoopStudySection(FaultScenarioFiles(args.scenario_dir), defences, seeds, scratch, cancel, &keys);
      std::ostringstream j;
      j << "{\n";
      for (std::size_t i = 0; i < keys.size(); ++i) {
        const double v = keys[i].second;
        j << "  \"" << keys[i].first << "\": " << (std::isfinite(v) ? FormatDouble(v) : std::string("null"))
          << (i + 1 < keys.size() ? ",\n" : "\n");
      }
      j << "}\n";
      std::error_code ec;
      fs::remove_all(scratch, ec);
      WriteFileAtomic((fs::path(args.out_dir) / "study.json").string(), j.str());
      WriteFileAtomic((fs::path(args.out_dir) / "report.md").string(),
                      "# Ambiguity-failure study, closed loop\n\nGenerated by `adtbench study ambiguity --closed-loop" +
                          std::string(args.quick ? " --quick" : "") + "`.\n\n" + section);
      std::printf("study: report in %s\n", (fs::path(args.out_dir) / "report.md").string().c_str());
      return 0;
    }
    auto seeded = [&](const fs::path& file, std::vector<std::string> overrides, int k) {
      Scenario s = LoadScenarioFile(file.string(), overrides);
      s.seed += static_cast<std::uint64_t>(k);
      return s;
    };
    std::ostringstream md, findings, worse;
    std::vector<std::pair<std::string, double>> flat;
    auto add_flat = [&](const std::string& key, const std::vector<double>& values) {
      std::vector<double> v;
      for (double x : values) {
        if (std::isfinite(x)) v.push_back(x);
      }
      const MeanInterval m = ComputeMeanInterval(v);
      flat.emplace_back(key, v.empty() ? std::nan("") : m.mean);
      flat.emplace_back(key + ".n", static_cast<double>(m.n));
      flat.emplace_back(key + ".ci95_lo", m.lo);
      flat.emplace_back(key + ".ci95_hi", m.hi);
    };
    md << "# Ambiguity-failure study\n\n"
       << "Generated by `adtbench study ambiguity" << (args.quick ? " --quick" : "")
       << (args.seeds > 0 ? " --seeds " + std::to_string(args.seeds) : "") << "`. Every scenario of `" << args.scenario_dir
       << "` is simulated with " << seeds << " seeds (its own seed, +1, ...) through the bench's epoch loop; every "
       << "defence estimates the same epochs. Cells: mean over the seeds [95 % Student interval of the mean]. A "
       << "defence is called better or worse than `" << none << "` only when the 95 % interval of the paired "
       << "per-seed difference excludes zero. A fault counts as detected when the faulty factor's verdict is "
       << "rejected or down-weighted at one epoch of the span or more.\n\nDefences (from their resolved options):\n\n";
    for (const auto& d : defences) md << "- `" << d.name << "`: " << Describe(d) << "\n";
    md << "\n";
    const std::string header = md.str();
    md.str("");

    // 1. Every fault scenario of the directory.
    struct Quantity {
      const char* name;
      const char* unit;
      double scale;
      int digits;
    };
    const Quantity kPeaks[] = {{"heading max", "deg", 1.0, 3}, {"articulation max", "deg", 1.0, 3},
                               {"control point max", "cm", 100.0, 1}};
    md << "## Faults\n\n";
    SeedRun timeline;
    bool have_timeline = false;
    const std::vector<fs::path> files = FaultScenarioFiles(args.scenario_dir);
    for (const fs::path& file : files) {
      const std::string name = file.stem().string();
      const Scenario base = LoadScenarioFile(file.string());
      const std::string title = base.description.empty() ? name : base.description;
      // peaks[q][defence][seed]; NaN where the seed drew no fault span.
      std::vector<std::vector<std::vector<double>>> peaks(3, std::vector<std::vector<double>>(n_def));
      std::vector<std::vector<double>> detected(n_def), delay(n_def), excluded(n_def);
      std::size_t seeds_with_spans = 0;
      std::vector<std::string> fault_keys;                  // every faults.* key, first-seen order
      std::map<std::string, std::vector<double>> fault_values;  // over the seeds with spans
      for (int k = 0; k < seeds; ++k) {
        const bool keep = !have_timeline && name == "wrong_fix_pair_12" && k == 0;
        SeedRun r = Simulate(seeded(file, {}, k), defences, keep ? 0 : -1, scratch, cancel);
        if (keep) timeline = r, have_timeline = true;
        const bool spans = !r.faults.spans.empty();
        seeds_with_spans += spans;
        for (const auto& [key, value] : r.flat) {
          if (!spans || key.rfind("faults.", 0) != 0) continue;
          if (!fault_values.count(key)) fault_keys.push_back(key);
          fault_values[key].push_back(value);
        }
        for (std::size_t d = 0; d < n_def; ++d) {
          const auto& m = r.faults.summary[d];
          const double nan = std::nan("");
          peaks[0][d].push_back(spans ? m.heading_deg.max_abs : nan);
          peaks[1][d].push_back(spans ? m.articulation_deg.max_abs : nan);
          peaks[2][d].push_back(spans ? m.horizontal_m.max_abs : nan);
          detected[d].push_back(spans ? m.detected_pct : nan);
          delay[d].push_back(spans && m.mean_time_to_detection_sec >= 0 ? m.mean_time_to_detection_sec : nan);
          excluded[d].push_back(spans ? m.excluded_pct : nan);
        }
      }
      md << "### " << title << " (`" << name << "`)\n\n";
      if (seeds_with_spans == 0) {
        md << "No fault span was injected in any of the " << seeds << " seeds.\n\n";
        std::printf("study: %-24s no spans in %d seeds\n", name.c_str(), seeds);
        continue;
      }
      md << seeds_with_spans << " of " << seeds << " seeds drew fault spans.\n\n"
         << "| defence | detected % | time to detection s | excluded % of faulty epochs | heading max deg | "
            "articulation max deg | control point max cm |\n|---|---|---|---|---|---|---|\n";
      for (std::size_t d = 0; d < n_def; ++d) {
        md << "| " << names[d] << " | " << Cell(detected[d], 1) << " | " << Cell(delay[d], 2) << " | "
           << Cell(excluded[d], 1) << " | " << Cell(peaks[0][d], 3) << " | " << Cell(peaks[1][d], 3) << " | "
           << Cell(peaks[2][d], 1, 100.0) << " |\n";
      }
      for (const auto& key : fault_keys) add_flat(name + "." + key, fault_values[key]);
      md << "\n";
      // Findings from the paired intervals: who is better than no defence, and every worse case.
      std::vector<std::string> better;
      for (std::size_t d = 1; d < n_def; ++d) {
        std::string b;
        for (int q = 0; q < 3; ++q) {
          const Comparison c = Compare(peaks[q][d], peaks[q][0]);
          const std::string what = std::string(kPeaks[q].name) + " " + DiffText(c, kPeaks[q].digits, kPeaks[q].unit, kPeaks[q].scale);
          if (c.sign < 0) b += (b.empty() ? "" : ", ") + what;
          if (c.sign > 0) {
            worse << "- `" << names[d] << "` is worse than `" << none << "` on " << title << " (`" << name << "`): "
                  << what << " (paired, " << c.diff.n << " seeds).\n";
          }
        }
        if (!b.empty()) better.push_back("`" + names[d] + "` (" + b + ")");
      }
      findings << "- " << title << " (`" << name << "`, " << seeds_with_spans << " seeds): ";
      if (better.empty()) {
        findings << "no defence is significantly better than `" << none << "` in heading, articulation or control-point "
                 << "error (its means: " << Cell(peaks[0][0], 3) << " deg, " << Cell(peaks[1][0], 3) << " deg, "
                 << Cell(peaks[2][0], 1, 100.0) << " cm).\n";
      } else {
        findings << "better than `" << none << "`: ";
        for (std::size_t i = 0; i < better.size(); ++i) findings << (i ? "; " : "") << better[i];
        findings << ".\n";
      }
      std::printf("study: %-24s %zu/%d seeds with spans\n", name.c_str(), seeds_with_spans, seeds);
    }

    // 2. Clean data: false flags and the accuracy cost, over the seeds.
    const fs::path clean_file = fs::path(args.scenario_dir) / "clean.yaml";
    const double clean_sec = args.quick ? 120.0 : 600.0;
    if (fs::exists(clean_file)) {
      std::vector<std::vector<double>> flag(n_def), reject(n_def), h(n_def), a(n_def), c(n_def);
      for (int k = 0; k < seeds; ++k) {
        const SeedRun r = Simulate(seeded(clean_file, {"duration_sec=" + F(clean_sec, 0)}, k), defences, -1, scratch, cancel);
        for (std::size_t d = 0; d < n_def; ++d) {
          const auto& m = r.faults.summary[d].clean;
          flag[d].push_back(m.false_flag_pct);
          reject[d].push_back(m.false_reject_pct);
          h[d].push_back(m.heading_deg.rms);
          a[d].push_back(m.articulation_deg.rms);
          c[d].push_back(m.horizontal_m.rms);
        }
      }
      md << "## Clean figure-8 (" << F(clean_sec, 0) << " s, no injected fault, " << seeds << " seeds)\n\n"
         << "| defence | false flag % (rejected or down-weighted) | false reject % | heading rms deg | articulation rms deg "
            "| horizontal rms cm |\n|---|---|---|---|---|---|\n";
      for (std::size_t d = 0; d < n_def; ++d) {
        md << "| " << names[d] << " | " << Cell(flag[d], 3) << " | " << Cell(reject[d], 3) << " | " << Cell(h[d], 4)
           << " | " << Cell(a[d], 4) << " | " << Cell(c[d], 2, 100.0) << " |\n";
        add_flat("clean." + names[d] + ".false_flag_pct", flag[d]);
        add_flat("clean." + names[d] + ".false_reject_pct", reject[d]);
        add_flat("clean." + names[d] + ".heading_deg.rms", h[d]);
        add_flat("clean." + names[d] + ".horizontal_m.rms", c[d]);
        if (d == 0) continue;
        const Comparison ch = Compare(h[d], h[0]);
        const Comparison ca = Compare(a[d], a[0]);
        const Comparison cc = Compare(c[d], c[0]);
        if (ch.sign > 0) worse << "- `" << names[d] << "` costs heading accuracy on clean data: rms " << DiffText(ch, 4, "deg") << ".\n";
        if (ca.sign > 0) worse << "- `" << names[d] << "` costs articulation accuracy on clean data: rms " << DiffText(ca, 4, "deg") << ".\n";
        if (cc.sign > 0) worse << "- `" << names[d] << "` costs control-point accuracy on clean data: rms " << DiffText(cc, 2, "cm", 100.0) << ".\n";
      }
      std::size_t worst_flag = 0;
      for (std::size_t d = 0; d < n_def; ++d) {
        if (ComputeMeanInterval(flag[d]).mean > ComputeMeanInterval(flag[worst_flag]).mean) worst_flag = d;
      }
      findings << "- Clean data (" << F(clean_sec, 0) << " s figure-8, " << seeds << " seeds): most factors flagged by `"
               << names[worst_flag] << "`: " << Cell(flag[worst_flag], 3) << " %.\n";
      md << "\n";
    } else {
      md << "## Clean data\n\nNot run: no `clean.yaml` in `" << args.scenario_dir << "`.\n\n";
    }

    // 3. Error vs wrong-fix rate.
    const fs::path random_file = fs::path(args.scenario_dir) / "random_wrong_fix.yaml";
    const std::vector<double> rates = args.quick ? std::vector<double>{0.0, 0.1, 0.3}
                                                 : std::vector<double>{0.0, 0.02, 0.05, 0.1, 0.2, 0.3};
    std::vector<std::vector<double>> rate_h(n_def, std::vector<double>(rates.size(), std::nan("")));
    if (fs::exists(random_file)) {
      // [rate][defence][seed]
      std::vector<std::vector<std::vector<double>>> rh(rates.size(), std::vector<std::vector<double>>(n_def));
      auto ra = rh, rc = rh;
      for (std::size_t i = 0; i < rates.size(); ++i) {
        const std::string p = F(rates[i], 3);
        for (int k = 0; k < seeds; ++k) {
          const SeedRun r = Simulate(seeded(random_file, {"gnss.faults.clas_wrong_fix_probability=" + p,
                                                          "gnss.faults.mb_wrong_fix_probability=" + p}, k),
                                     defences, -1, scratch, cancel);
          for (std::size_t d = 0; d < n_def; ++d) {
            double v = std::nan("");
            FindMetric(r.flat, "truth." + names[d] + ".heading_deg.rms", &v);
            rh[i][d].push_back(v);
            FindMetric(r.flat, "truth." + names[d] + ".articulation_deg.rms", &v);
            ra[i][d].push_back(v);
            FindMetric(r.flat, "truth." + names[d] + ".horizontal_m.rms", &v);
            rc[i][d].push_back(v);
          }
        }
        for (std::size_t d = 0; d < n_def; ++d) {
          rate_h[d][i] = ComputeMeanInterval(rh[i][d]).mean;
          add_flat("rate_" + p + "." + names[d] + ".heading_deg.rms", rh[i][d]);
          if (d == 0) continue;
          const Comparison ch = Compare(rh[i][d], rh[i][0]);
          const Comparison ca = Compare(ra[i][d], ra[i][0]);
          const Comparison cc = Compare(rc[i][d], rc[i][0]);
          const std::string at = " at wrong-fix probability " + F(rates[i], 2) + ": ";
          if (ch.sign > 0) worse << "- `" << names[d] << "` is worse than `" << none << "`" << at << "heading rms " << DiffText(ch, 3, "deg") << ".\n";
          if (ca.sign > 0) worse << "- `" << names[d] << "` is worse than `" << none << "`" << at << "articulation rms " << DiffText(ca, 3, "deg") << ".\n";
          if (cc.sign > 0) worse << "- `" << names[d] << "` is worse than `" << none << "`" << at << "control-point rms " << DiffText(cc, 1, "cm", 100.0) << ".\n";
        }
      }
      md << "## Error vs wrong-fix rate\n\nRandom wrong fixes on CLAS and the moving base with the given probability "
            "per fix event, " << seeds << " seeds per rate; whole-run RMS heading error in deg, mean [95 % interval] "
            "(`plots/error_vs_wrong_fix_rate.png`).\n\n| defence |";
      for (double r : rates) md << " p=" << F(r, 2) << " |";
      md << "\n|---|";
      for (std::size_t i = 0; i < rates.size(); ++i) md << "---|";
      md << "\n";
      for (std::size_t d = 0; d < n_def; ++d) {
        md << "| " << names[d] << " |";
        for (std::size_t i = 0; i < rates.size(); ++i) md << " " << Cell(rh[i][d], 3) << " |";
        md << "\n";
      }
      md << "\n";
      const std::size_t last = rates.size() - 1;
      std::size_t best = 0;
      for (std::size_t d = 1; d < n_def; ++d) {
        if (Compare(rh[last][d], rh[last][best]).sign < 0) best = d;
      }
      findings << "- Random wrong fixes at p = " << F(rates[last], 2) << " per fix event (" << seeds << " seeds): ";
      if (best == 0) {
        findings << "no defence has a significantly lower heading rms than `" << none << "` (" << Cell(rh[last][0], 3) << " deg).\n";
      } else {
        findings << "`" << names[best] << "` heading rms " << Cell(rh[last][best], 3) << " deg against `" << none << "` "
                 << Cell(rh[last][0], 3) << " deg (paired difference " << DiffText(Compare(rh[last][best], rh[last][0]), 3, "deg") << ").\n";
      }
      LineFigure((fs::path(args.out_dir) / "plots" / "error_vs_wrong_fix_rate.png").string(),
                 "Heading RMS vs wrong-fix probability per fix event (mean over seeds)", names, rates, rate_h,
                 {0.0, rates.back(), "wrong-fix probability per fix event [-]"},
                 {0.0, MaxFinite(rate_h, 0.2) * 1.05, "heading RMS [deg]"});

      // 4. ROC over thresholds (first seed): detection on the random-fault run vs false flags on clean data.
      if (fs::exists(clean_file)) {
        const std::vector<est::MethodOptions> roc = RocMethods();
        const SeedRun roc_fault = Simulate(seeded(random_file, {"gnss.faults.clas_wrong_fix_probability=0.2",
                                                                "gnss.faults.mb_wrong_fix_probability=0.2"}, 0),
                                           roc, -1, scratch, cancel);
        const SeedRun roc_clean = Simulate(seeded(clean_file, {"duration_sec=" + F(clean_sec, 0)}, 0), roc, -1, scratch, cancel);
        std::vector<double> gx, gy, cx, cy;
        md << "## ROC over false-alarm thresholds\n\nOne seed. Detection % of wrong-fix spans (random faults, p = 0.2) "
              "vs false flags % of clean factors (`plots/roc.png`).\n\n| false alarm | gate detected % | gate clean flag % "
              "| consistency detected % | consistency clean flag % |\n|---|---|---|---|---|\n";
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
    } else {
      md << "## Error vs wrong-fix rate\n\nNot run: no `random_wrong_fix.yaml` in `" << args.scenario_dir << "`.\n\n";
    }

    // 5. Timeline of the 1-2 wrong fix (first seed), when that scenario is present.
    if (have_timeline) {
      render::Canvas canvas(1000, 600);
      render::Axes ax(canvas, {70, 40, 900, 520}, {50.0, 100.0, "time [s]"}, {-1.0, 1.0, "heading error [deg]"});
      ax.DrawFrame();
      ax.Title("Wrong fix on pair 1-2: heading error per defence; ticks = 1-2 rejected or down-weighted");
      std::vector<render::LegendEntry> legend;
      for (std::size_t k = 0; k < timeline.methods.size(); ++k) {
        std::vector<double> t, h;
        for (std::size_t e = 0; e < timeline.t_sec.size(); ++e) {
          if (timeline.t_sec[e] < 50.0 || timeline.t_sec[e] > 100.0) continue;
          t.push_back(timeline.t_sec[e]);
          h.push_back(std::clamp(timeline.heading_err_deg[k][e], -0.99, 0.99));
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
      md << "## Figures\n\n![error vs rate](plots/error_vs_wrong_fix_rate.png)\n\n![ROC](plots/roc.png)\n\n"
            "![timeline](plots/timeline_pair_12.png)\n";
    }
    eval::Json json = eval::Json::object();
    for (const auto& [key, value] : flat) json[key] = value;
    std::error_code ec;
    fs::remove_all(scratch, ec);
    WriteFileAtomic((fs::path(args.out_dir) / "study.json").string(), eval::JsonText(json));
    const std::string worse_text = worse.str().empty()
                                       ? "- None: no defence is significantly worse than `" + none + "` anywhere.\n"
                                       : worse.str();
    WriteFileAtomic((fs::path(args.out_dir) / "report.md").string(),
                    header + "## Findings (generated from the paired 95 % intervals below)\n\n" + findings.str() +
                        "\n### Every case where a defence is worse than no defence\n\n" + worse_text + "\n" + md.str());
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

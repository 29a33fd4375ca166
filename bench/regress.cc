#include "bench/regress.h"

#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "bench/metric_keys.h"
#include "bench/pipeline.h"
#include "bench/run_dir.h"
#include "bench/scenario.h"
#include "bench/yaml_fields.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/stats.h"

namespace adt::bench {

namespace fs = std::filesystem;

namespace {

constexpr const char* kErrorFile = "error.txt";
constexpr std::size_t kHashBlockLines = 1000;    // CSV outputs: one hash per block of lines
constexpr std::size_t kMetricsBlockLines = 20;   // metrics.csv: finer blocks (a few hundred lines)

// ------------------------------------------------------------------------------------------------
// Suite

enum class Worse { kHigher, kLower, kBoth };

const char* ToString(Worse w) { return w == Worse::kHigher ? "higher" : w == Worse::kLower ? "lower" : "both"; }

// Percentages of good things get worse when they fall; everything else (errors, NEES) when it rises.
Worse DefaultWorse(const std::string& metric) {
  for (const char* suffix : {"availability_pct", "fix_pct", "detected_pct", "excluded_pct", "inside_95_pct"}) {
    const std::string s(suffix);
    if (metric.size() >= s.size() && metric.compare(metric.size() - s.size(), s.size(), s) == 0) return Worse::kLower;
  }
  return Worse::kHigher;
}

struct Criterion {
  enum Kind { kBand, kMax, kMin, kAblation } kind = kMax;
  std::string metric;
  double bound = 0.0;
  double rel_tol = 0.05;
  double abs_tol = 0.0;
  Worse worse = Worse::kHigher;
  std::vector<std::string> ablation_set;  // overrides of the ablation run
  double min_change = 0.0;
  bool of_mean = false;  // a bound on the mean over the seeds (typical behaviour) instead of every seed
  std::string what;  // expected outcome description (empty for checks)

  std::string Name() const {
    std::string n;
    switch (kind) {
      case kBand: n = metric + " within golden band"; break;
      case kMax: n = (of_mean ? "mean " : "") + metric + " <= " + FormatDouble(bound); break;
      case kMin: n = (of_mean ? "mean " : "") + metric + " >= " + FormatDouble(bound); break;
      case kAblation: {
        n = metric + " changes by >= " + FormatDouble(min_change) + " with";
        for (const auto& s : ablation_set) n += " " + s;
        break;
      }
    }
    return what.empty() ? n : what + " (" + n + ")";
  }
};

struct Case {
  std::string name;
  std::string scenario_path;
  std::vector<std::string> overrides;  // the case's `set`, then the command line's
  std::vector<Criterion> criteria;
  int seed_count = 1;
  std::uint64_t reference_seed = 1;
  std::vector<std::string> methods;

  bool HasBands() const {
    return std::any_of(criteria.begin(), criteria.end(), [](const Criterion& c) { return c.kind == Criterion::kBand; });
  }
  std::vector<std::uint64_t> Seeds() const {
    std::vector<std::uint64_t> s;
    for (int i = 0; i < seed_count; ++i) s.push_back(reference_seed + static_cast<std::uint64_t>(i));
    return s;
  }
};

struct Suite {
  std::string name;
  std::string golden_path;
  int seeds = 16;
  double alpha = 0.01;
  double detect = 0.10;
  std::vector<Case> cases;
};

// Known flat-metric vocabulary (bench/metric_keys.h), so that a typo fails at load time.
bool IsKnownMetric(const std::string& key, const std::vector<std::string>& methods, std::string* why) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  auto in = [](const std::string& s, std::initializer_list<const char*> set) {
    return std::any_of(set.begin(), set.end(), [&](const char* x) { return s == x; });
  };
  auto method_ok = [&](const std::string& m) {
    if (std::find(methods.begin(), methods.end(), m) != methods.end()) return true;
    *why = "method '" + m + "' is not one of the scenario's estimation methods";
    return false;
  };
  if (parts.size() == 1 && parts[0] == "epochs") return true;
  if (parts[0] == "truth" || parts[0] == "ref") {
    if (parts.size() != 4) return *why = "expected <truth|ref>.<method>.<quantity>.<stat>", false;
    if (!method_ok(parts[1])) return false;
    if (parts[0] == "truth" && in(parts[2], {"heading_nees", "articulation_nees", "control_point_nees"})) {
      if (in(parts[3], {"mean", "inside_95_pct"})) return true;
      return *why = "NEES statistics are mean and inside_95_pct", false;
    }
    if (!in(parts[2], {"heading_deg", "articulation_deg", "east_m", "north_m", "up_m", "horizontal_m", "position_3d_m"})) {
      return *why = "unknown quantity '" + parts[2] + "'", false;
    }
    if (!in(parts[3], {"count", "mean", "std", "rms", "p50", "p95", "max", "availability_pct"})) {
      return *why = "unknown statistic '" + parts[3] + "'", false;
    }
    return true;
  }
  if (parts[0] == "inputs") {
    if (parts.size() == 3 && in(parts[1], {"clas_all", "moving_base_all", "rtk_all"}) &&
        in(parts[2], {"none_pct", "single_pct", "float_pct", "fix_pct"})) {
      return true;
    }
    return *why = "expected inputs.<clas_all|moving_base_all|rtk_all>.<none|single|float|fix>_pct", false;
  }
  if (parts[0] == "faults") {
    if (parts.size() == 2 && parts[1] == "spans") return true;
    if (parts.size() < 3 || !method_ok(parts[1])) return parts.size() < 3 ? (*why = "expected faults.<method>...", false) : false;
    const std::string rest = key.substr(parts[0].size() + parts[1].size() + 2);
    if (in(rest, {"detected_pct", "mean_time_to_detection_sec", "excluded_pct", "heading_deg.max", "heading_deg.rms",
                  "articulation_deg.max", "articulation_deg.rms", "horizontal_m.max", "horizontal_m.rms",
                  "clean.false_flag_pct", "clean.false_reject_pct", "clean.heading_deg.rms",
                  "clean.articulation_deg.rms", "clean.horizontal_m.rms"})) {
      return true;
    }
    // Per faulty-factor label: faults.<method>.<label>.<stat> (labels like clas_3, pair_1-3).
    const std::string label_stat = rest.substr(parts[2].size() + 1 < rest.size() ? parts[2].size() + 1 : rest.size());
    if (parts.size() >= 4 && in(label_stat, {"spans", "detected_pct", "time_to_detection_sec", "heading_deg.max",
                                             "articulation_deg.max", "horizontal_m.max"})) {
      return true;
    }
    return *why = "unknown fault metric '" + rest + "'", false;
  }
  *why = "unknown metric family '" + parts[0] + "' (epochs, truth, ref, inputs, faults)";
  return false;
}

Criterion ParseCriterion(const YamlSource& src, const YAML::Node& node, const std::string& path, bool expectation) {
  CheckMapKeys(src, node, path, {"metric", "golden", "max", "min", "ablation", "min_change", "worse", "of", "what"});
  Criterion c;
  c.metric = ParseString(src, node["metric"], path + ".metric");
  c.worse = DefaultWorse(c.metric);
  const int kinds = (node["golden"] ? 1 : 0) + (node["max"] ? 1 : 0) + (node["min"] ? 1 : 0) + (node["ablation"] ? 1 : 0);
  if (kinds != 1) ThrowAt(src, node, path, "give exactly one of golden, max, min or ablation");
  if (node["min_change"] && !node["ablation"]) ThrowAt(src, node["min_change"], path + ".min_change", "only with ablation");
  if (const YAML::Node g = node["golden"]) {
    if (expectation) ThrowAt(src, g, path + ".golden", "an expected outcome needs max, min or ablation, not golden");
    c.kind = Criterion::kBand;
    if (g.IsMap()) {
      CheckMapKeys(src, g, path + ".golden", {"rel_tol", "abs_tol"});
      if (g["rel_tol"]) c.rel_tol = ParseDouble(src, g["rel_tol"], path + ".golden.rel_tol");
      if (g["abs_tol"]) c.abs_tol = ParseDouble(src, g["abs_tol"], path + ".golden.abs_tol");
      if (c.rel_tol < 0 || c.abs_tol < 0) ThrowAt(src, g, path + ".golden", "tolerances must be >= 0");
    } else if (!(g.IsScalar() && g.Scalar() == "true")) {
      ThrowAt(src, g, path + ".golden", "expected true or a map {rel_tol, abs_tol}");
    }
  } else if (node["max"]) {
    c.kind = Criterion::kMax;
    c.bound = ParseDouble(src, node["max"], path + ".max");
  } else if (node["min"]) {
    c.kind = Criterion::kMin;
    c.bound = ParseDouble(src, node["min"], path + ".min");
  } else {
    c.kind = Criterion::kAblation;
    const YAML::Node a = node["ablation"];
    CheckMapKeys(src, a, path + ".ablation", {"set"});
    if (!a["set"] || !a["set"].IsMap() || a["set"].size() == 0) {
      ThrowAt(src, a, path + ".ablation.set", "expected a non-empty map of scenario keys to change");
    }
    FlattenOverrides(a["set"], "", &c.ablation_set);
    if (!node["min_change"]) ThrowAt(src, node, path + ".min_change", "missing: the smallest change the ablation must cause");
    c.min_change = ParseDouble(src, node["min_change"], path + ".min_change");
    if (!(c.min_change > 0)) ThrowAt(src, node["min_change"], path + ".min_change", "must be > 0");
  }
  if (const YAML::Node w = node["worse"]) {
    const std::string s = ParseString(src, w, path + ".worse");
    if (s == "higher") c.worse = Worse::kHigher;
    else if (s == "lower") c.worse = Worse::kLower;
    else if (s == "both") c.worse = Worse::kBoth;
    else ThrowAt(src, w, path + ".worse", "expected higher, lower or both");
  }
  if (const YAML::Node of = node["of"]) {
    const std::string s = ParseString(src, of, path + ".of");
    if (c.kind != Criterion::kMax && c.kind != Criterion::kMin) ThrowAt(src, of, path + ".of", "only with max or min");
    if (s != "mean" && s != "every_seed") ThrowAt(src, of, path + ".of", "expected mean or every_seed");
    c.of_mean = s == "mean";
  }
  if (node["what"]) c.what = ParseString(src, node["what"], path + ".what");
  return c;
}

// Output switches of a run that only needs its metrics.
// Sets key=value in an override list, replacing an earlier value of the same key (the loader
// rejects a key given twice; a case's seed, CSV switches and ablations replace the suite's).
void SetOverride(std::vector<std::string>* overrides, const std::string& key_value) {
  const std::string key = key_value.substr(0, key_value.find('='));
  for (auto& o : *overrides) {
    if (o.substr(0, o.find('=')) == key) {
      o = key_value;
      return;
    }
  }
  overrides->push_back(key_value);
}

const std::vector<std::string>& NoCsvOverrides() {
  static const std::vector<std::string> k = {"output.write_truth=false", "output.write_gnss=false",
                                             "output.write_estimates=false", "output.plots=false"};
  return k;
}

Suite LoadSuite(const RegressArgs& args) {
  const std::string& path = args.suite_file;
  const YamlSource src{path, {}};
  const YAML::Node root = ParseYamlFile(path);
  CheckMapKeys(src, root, "", {"name", "golden", "seeds", "alpha", "detect", "cases"});
  Suite suite;
  suite.name = root["name"] ? ParseString(src, root["name"], "name") : fs::path(path).stem().string();
  const fs::path dir = fs::path(path).parent_path();
  suite.golden_path = root["golden"] ? (dir / ParseString(src, root["golden"], "golden")).lexically_normal().string()
                                     : (fs::path("results/golden") / (suite.name + ".yaml")).string();
  if (root["seeds"]) {
    const std::int64_t n = ParseInt(src, root["seeds"], "seeds");
    if (n < 1 || n > 10000) ThrowAt(src, root["seeds"], "seeds", "must be in [1, 10000]");
    suite.seeds = static_cast<int>(n);
  }
  if (root["alpha"]) {
    suite.alpha = ParseDouble(src, root["alpha"], "alpha");
    if (!(suite.alpha > 0 && suite.alpha < 0.5)) ThrowAt(src, root["alpha"], "alpha", "must be in (0, 0.5)");
  }
  if (root["detect"]) {
    suite.detect = ParseDouble(src, root["detect"], "detect");
    if (!(suite.detect > 0)) ThrowAt(src, root["detect"], "detect", "must be > 0");
  }
  if (!args.golden_path.empty()) suite.golden_path = args.golden_path;
  if (args.seeds > 0) suite.seeds = args.seeds;
  const YAML::Node cases = root["cases"];
  if (!cases || !cases.IsSequence() || cases.size() == 0) ThrowAt(src, root, "cases", "expected a non-empty list");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string p = JoinIndex("cases", i);
    CheckMapKeys(src, cases[i], p, {"name", "scenario", "set", "seeds", "checks", "expect"});
    Case c;
    c.name = ParseString(src, cases[i]["name"], p + ".name");
    // The name is the case's directory under --out: it must not climb out of it ("../x", "a/b").
    std::string why;
    if (!IsSafePathName(c.name, &why)) ThrowAt(src, cases[i]["name"], p + ".name", "case name '" + c.name + "' " + why);
    for (const auto& other : suite.cases) {
      if (other.name == c.name) ThrowAt(src, cases[i]["name"], p + ".name", "duplicate case name '" + c.name + "'");
    }
    c.scenario_path = (dir / ParseString(src, cases[i]["scenario"], p + ".scenario")).lexically_normal().string();
    if (const YAML::Node set = cases[i]["set"]) {
      if (!set.IsMap()) ThrowAt(src, set, p + ".set", "expected a map of scenario keys");
      FlattenOverrides(set, "", &c.overrides);
    }
    for (const auto& kv : args.overrides) SetOverride(&c.overrides, kv);
    c.seed_count = suite.seeds;
    if (const YAML::Node s = cases[i]["seeds"]) {
      const std::int64_t n = ParseInt(src, s, p + ".seeds");
      if (n < 1 || n > 10000) ThrowAt(src, s, p + ".seeds", "must be in [1, 10000]");
      if (args.seeds == 0) c.seed_count = static_cast<int>(n);
    }
    const Scenario scenario = LoadScenarioWithMethodOverrides(c.scenario_path, c.overrides);
    c.reference_seed = scenario.seed + args.seed_offset;
    for (const auto& m : scenario.estimator.methods) c.methods.push_back(m.name);
    for (const char* section : {"checks", "expect"}) {
      const YAML::Node list = cases[i][section];
      if (!list) continue;
      if (!list.IsSequence()) ThrowAt(src, list, p + "." + section, "expected a list");
      for (std::size_t k = 0; k < list.size(); ++k) {
        const std::string kp = JoinIndex(p + "." + section, k);
        Criterion crit = ParseCriterion(src, list[k], kp, std::string(section) == "expect");
        std::string why;
        if (!IsKnownMetric(crit.metric, c.methods, &why)) {
          ThrowAt(src, list[k]["metric"], kp + ".metric", "unknown metric '" + crit.metric + "': " + why);
        }
        for (const Criterion& other : c.criteria) {
          const bool same = other.metric == crit.metric && other.kind == crit.kind &&
                            (crit.kind == Criterion::kBand || crit.kind == Criterion::kAblation
                                 ? other.ablation_set == crit.ablation_set
                                 : other.bound == crit.bound);
          const bool two_bands = other.metric == crit.metric && other.kind == Criterion::kBand && crit.kind == Criterion::kBand;
          if (same || two_bands) ThrowAt(src, list[k], kp, "duplicate criterion '" + crit.Name() + "' in case '" + c.name + "'");
        }
        if (crit.kind == Criterion::kAblation) {
          std::vector<std::string> o = c.overrides;
          o.insert(o.end(), crit.ablation_set.begin(), crit.ablation_set.end());
          try {
            LoadScenarioWithMethodOverrides(c.scenario_path, o);
          } catch (const InputError& e) {
            ThrowAt(src, list[k]["ablation"], kp + ".ablation", e.what());
          }
        }
        c.criteria.push_back(std::move(crit));
      }
    }
    suite.cases.push_back(std::move(c));
  }
  return suite;
}

// ------------------------------------------------------------------------------------------------
// Golden file

struct FileHash {
  std::string hash;
  std::size_t lines = 0;
  std::vector<std::string> blocks;  // hash per block of lines
};

struct GoldenMetric {
  std::vector<double> values;  // one per seed, in seed order
  double rel_tol = std::nan("");
  double abs_tol = std::nan("");
  std::string worse;
};

struct GoldenCase {
  std::vector<std::uint64_t> seeds;
  std::map<std::string, GoldenMetric> metrics;
  bool has_exact = false;
  std::uint64_t exact_seed = 0;
  std::vector<std::pair<std::string, FileHash>> files;  // in RunOutputFiles() order
  std::vector<std::pair<std::string, double>> exact_values;  // criteria metrics of the exact run
};

using Golden = std::map<std::string, GoldenCase>;

FileHash HashFile(const std::string& path, std::size_t block_lines) {
  const std::string text = ReadTextFile(path);
  FileHash f;
  f.hash = HashText(text);
  std::size_t start = 0;
  std::size_t line = 0;
  std::size_t block_start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    end = end == std::string::npos ? text.size() : end + 1;
    ++line;
    if (line % block_lines == 0 || end == text.size()) {
      f.blocks.push_back(HashText(text.substr(block_start, end - block_start)));
      block_start = end;
    }
    start = end;
  }
  f.lines = line;
  return f;
}

Golden LoadGolden(const std::string& path) {
  Golden g;
  const YamlSource src{path, {}};
  const YAML::Node root = ParseYamlFile(path);
  CheckMapKeys(src, root, "", {"suite", "cases"});
  const YAML::Node cases = root["cases"];
  if (!cases || !cases.IsMap()) ThrowAt(src, root, "cases", "expected a map of cases (rewrite with --update-golden)");
  for (auto it = cases.begin(); it != cases.end(); ++it) {
    const std::string name = it->first.Scalar();
    const YAML::Node c = it->second;
    CheckMapKeys(src, c, name, {"seeds", "metrics", "exact"});
    GoldenCase gc;
    if (c["seeds"]) {
      for (std::size_t i = 0; i < c["seeds"].size(); ++i) gc.seeds.push_back(ParseUint64(src, c["seeds"][i], name + ".seeds"));
    }
    if (const YAML::Node m = c["metrics"]) {
      for (auto mt = m.begin(); mt != m.end(); ++mt) {
        const std::string key = mt->first.Scalar();
        const std::string p = name + ".metrics." + key;
        CheckMapKeys(src, mt->second, p, {"values", "rel_tol", "abs_tol", "worse", "mean", "std"});
        GoldenMetric gm;
        const YAML::Node v = mt->second["values"];
        if (!v || !v.IsSequence()) ThrowAt(src, mt->second, p + ".values", "expected a list (one value per seed)");
        for (std::size_t i = 0; i < v.size(); ++i) {
          gm.values.push_back(v[i].IsScalar() && v[i].Scalar() == "nan" ? std::nan("") : ParseDouble(src, v[i], p + ".values"));
        }
        if (gm.values.size() != gc.seeds.size()) ThrowAt(src, v, p + ".values", "needs one value per seed");
        if (mt->second["rel_tol"]) gm.rel_tol = ParseDouble(src, mt->second["rel_tol"], p + ".rel_tol");
        if (mt->second["abs_tol"]) gm.abs_tol = ParseDouble(src, mt->second["abs_tol"], p + ".abs_tol");
        if (mt->second["worse"]) gm.worse = ParseString(src, mt->second["worse"], p + ".worse");
        gc.metrics[key] = gm;
      }
    }
    if (const YAML::Node e = c["exact"]) {
      CheckMapKeys(src, e, name + ".exact", {"seed", "files", "values"});
      gc.has_exact = true;
      gc.exact_seed = ParseUint64(src, e["seed"], name + ".exact.seed");
      for (auto ft = e["files"].begin(); ft != e["files"].end(); ++ft) {
        FileHash f;
        const std::string p = name + ".exact.files." + ft->first.Scalar();
        f.hash = ParseString(src, ft->second["hash"], p + ".hash");
        f.lines = static_cast<std::size_t>(ParseUint64(src, ft->second["lines"], p + ".lines"));
        for (const auto& b : ft->second["blocks"]) f.blocks.push_back(b.Scalar());
        gc.files.emplace_back(ft->first.Scalar(), f);
      }
      if (const YAML::Node v = e["values"]) {
        for (auto vt = v.begin(); vt != v.end(); ++vt) {
          gc.exact_values.emplace_back(vt->first.Scalar(), ParseDouble(src, vt->second, name + ".exact.values"));
        }
      }
    }
    g[name] = gc;
  }
  return g;
}

std::string Full(double x) { return std::isfinite(x) ? FormatDouble(x) : "nan"; }

std::string GoldenYaml(const std::string& suite_name, const Golden& golden, const std::vector<std::string>& order) {
  std::ostringstream os;
  os << "# Golden distributions and output hashes of regression suite '" << suite_name << "'.\n"
     << "# Written by `adtbench regress <suite> --update-golden --yes` after showing the differences;\n"
     << "# review changes like code. metrics: the value of every seed (statistical tier); exact: hashes of\n"
     << "# every output of the reference seed (exact tier). Tolerances are recorded here for the record;\n"
     << "# the suite file's are the ones used.\n"
     << "suite: " << QuoteYamlString(suite_name) << "\ncases:\n";
  for (const std::string& name : order) {
    const GoldenCase& c = golden.at(name);
    os << "  " << name << ":\n    seeds: [";
    for (std::size_t i = 0; i < c.seeds.size(); ++i) os << (i ? ", " : "") << c.seeds[i];
    os << "]\n";
    if (!c.metrics.empty()) {
      os << "    metrics:\n";
      for (const auto& [key, m] : c.metrics) {
        std::vector<double> finite;
        for (double v : m.values) if (std::isfinite(v)) finite.push_back(v);
        const MeanInterval mi = ComputeMeanInterval(finite);
        os << "      " << key << ":\n        mean: " << Full(mi.mean) << "\n        std: " << Full(mi.std)
           << "\n        rel_tol: " << Full(m.rel_tol) << "\n        abs_tol: " << Full(m.abs_tol)
           << "\n        worse: " << m.worse << "\n        values: [";
        for (std::size_t i = 0; i < m.values.size(); ++i) os << (i ? ", " : "") << Full(m.values[i]);
        os << "]\n";
      }
    }
    if (c.has_exact) {
      os << "    exact:\n      seed: " << c.exact_seed << "\n      files:\n";
      for (const auto& [file, f] : c.files) {
        os << "        " << file << ": {hash: \"" << f.hash << "\", lines: " << f.lines << ", blocks: [";
        for (std::size_t i = 0; i < f.blocks.size(); ++i) os << (i ? ", " : "") << "\"" << f.blocks[i] << "\"";
        os << "]}\n";
      }
      if (!c.exact_values.empty()) {
        os << "      values:\n";
        for (const auto& [k, v] : c.exact_values) os << "        " << k << ": " << Full(v) << "\n";
      }
    }
  }
  return os.str();
}

// ------------------------------------------------------------------------------------------------
// Runs, each in its own process

struct Job {
  std::size_t case_index = 0;
  int ablation = -1;       // index into the case's criteria, or -1 for the main runs
  std::size_t seed_slot = 0;
  std::uint64_t seed = 0;
  bool exact = false;      // every output written and hashed
  std::string dir;
  Scenario scenario;
};

struct JobResult {
  bool ok = false;
  std::string error;
  FlatMetrics metrics;
  double wall_sec = 0.0;
  std::vector<std::pair<std::string, FileHash>> files;
};

FlatMetrics ReadFlat(const std::string& path) {
  const CsvTable t = CsvTable::Read(path);
  const std::size_t k = t.Column("key");
  const std::size_t v = t.Column("value");
  FlatMetrics out;
  for (std::size_t r = 0; r < t.rows(); ++r) out.emplace_back(t.Text(r, k), t.Number(r, v));
  return out;
}

int ExecuteChild(const Job& job, const RegressArgs& args, const std::string& case_name, const std::atomic<bool>* cancel) {
  try {
    if (args.before_run_for_test) args.before_run_for_test(case_name);
    RunConfig config;
    config.out_dir = job.dir;
    config.allow_plots = false;
    config.cancel = cancel;
    RunScenario(job.scenario, config);
    return 0;
  } catch (const std::exception& e) {
    try {
      WriteFileAtomic((fs::path(job.dir) / kErrorFile).string(), std::string(e.what()) + "\n");
    } catch (...) {
    }
    return 1;
  }
}

std::vector<JobResult> RunJobs(const std::vector<Job>& jobs, const Suite& suite, const RegressArgs& args,
                               const std::atomic<bool>* cancel) {
  using Clock = std::chrono::steady_clock;
  std::vector<JobResult> results(jobs.size());
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> children;
  auto finish = [&](std::size_t i, int status, double sec) {
    const Job& job = jobs[i];
    JobResult& r = results[i];
    r.wall_sec = sec;
    const fs::path dir(job.dir);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(dir / kFlatMetricsFile)) {
      r.ok = true;
      r.metrics = ReadFlat((dir / kFlatMetricsFile).string());
      if (job.exact) {
        for (const auto& name : RunOutputFiles()) {
          if (!fs::exists(dir / name)) continue;
          r.files.emplace_back(name, HashFile((dir / name).string(),
                                              name == kFlatMetricsFile ? kMetricsBlockLines : kHashBlockLines));
          if (!args.keep_outputs && fs::path(name).extension() == ".csv" && name != kFlatMetricsFile) {
            fs::remove(dir / name);
          }
        }
      }
      return;
    }
    if (fs::exists(dir / kErrorFile)) {
      r.error = ReadTextFile((dir / kErrorFile).string());
      while (!r.error.empty() && r.error.back() == '\n') r.error.pop_back();
    } else if (WIFSIGNALED(status)) {
      r.error = "run crashed with signal " + std::to_string(WTERMSIG(status));
    } else {
      r.error = "run ended with exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                " without metrics";
    }
  };
  auto reap = [&] {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid <= 0) return;
    const auto it = children.find(pid);
    if (it == children.end()) return;
    const auto [index, started] = it->second;
    children.erase(it);
    finish(index, status, std::chrono::duration<double>(Clock::now() - started).count());
  };
  const std::size_t parallel = static_cast<std::size_t>(std::max(1, args.jobs));
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (cancel != nullptr && cancel->load()) break;
    while (children.size() >= parallel) reap();
    fs::create_directories(jobs[i].dir);
    std::error_code ec;
    fs::remove(fs::path(jobs[i].dir) / kErrorFile, ec);
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid < 0) throw RunError("cannot start a run process (fork failed)");
    if (pid == 0) _exit(ExecuteChild(jobs[i], args, suite.cases[jobs[i].case_index].name, cancel));
    children[pid] = {i, Clock::now()};
  }
  while (!children.empty()) reap();
  if (cancel != nullptr && cancel->load()) throw RunError("regression interrupted");
  return results;
}

// ------------------------------------------------------------------------------------------------
// Verdicts

struct Verdict {
  std::string case_name;
  std::string criterion;
  enum Outcome { kPass, kFail, kError, kSkipped } outcome = kPass;
  std::string type;      // failure type: statistical | bound | ablation | exact | crash
  std::string measured;  // text for tables and JUnit
  std::string expected;
  std::string test;      // the test and its power (statistical), or how it was checked
  std::string body;      // details (per-seed values, differing file)
  double time_sec = 0.0;
  bool hard = false;     // a hard bound (max/min/ablation): an update is refused while it fails
};

std::string Num(double x) {
  if (!std::isfinite(x)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.5g", x);
  return buf;
}

std::string Pct(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%+.2f %%", 100.0 * x);
  return buf;
}

double Metric(const FlatMetrics& flat, const std::string& key) {
  double v = std::nan("");
  FindMetric(flat, key, &v);
  return v;
}

// One-sided non-inferiority test of the new values against the golden ones in direction `sign`
// (+1: higher is worse). Returns true when the change is significantly worse than the margin.
struct SideTest {
  double delta = 0.0;       // sign * (mean new - mean golden)
  double se = 0.0;
  double dof = 0.0;
  double lower_bound = 0.0; // one-sided (1 - alpha) lower confidence bound of delta
  bool fails = false;
};

SideTest OneSided(const std::vector<double>& x, const std::vector<double>& g, bool paired, double sign, double alpha,
                  double margin) {
  SideTest t;
  const double n = static_cast<double>(x.size());
  const double ng = static_cast<double>(g.size());
  if (paired) {
    std::vector<double> d;
    for (std::size_t i = 0; i < x.size(); ++i) d.push_back(sign * (x[i] - g[i]));
    const MeanInterval m = ComputeMeanInterval(d);
    t.delta = m.mean;
    t.se = n > 1 ? m.std / std::sqrt(n) : 0.0;
    t.dof = n - 1;
  } else {
    const MeanInterval mx = ComputeMeanInterval(x);
    const MeanInterval mg = ComputeMeanInterval(g);
    t.delta = sign * (mx.mean - mg.mean);
    const double vx = n > 1 ? mx.std * mx.std / n : 0.0;
    const double vg = ng > 1 ? mg.std * mg.std / ng : 0.0;
    t.se = std::sqrt(vx + vg);
    const double num = (vx + vg) * (vx + vg);
    const double den = (n > 1 ? vx * vx / (n - 1) : 0.0) + (ng > 1 ? vg * vg / (ng - 1) : 0.0);
    t.dof = den > 0 ? num / den : 0.0;
  }
  const double q = t.se > 0 && t.dof > 0 ? StudentTQuantile(1.0 - alpha, t.dof) : 0.0;
  t.lower_bound = t.delta - q * t.se;
  t.fails = t.lower_bound > margin;
  return t;
}

Verdict BandVerdict(const Case& c, const Criterion& k, const std::vector<std::uint64_t>& seeds,
                    const std::vector<double>& values, const GoldenCase* gc, const Suite& suite, double alpha_k) {
  Verdict v;
  v.case_name = c.name;
  v.criterion = k.Name();
  v.type = "statistical";
  std::vector<double> x;
  for (double val : values) if (std::isfinite(val)) x.push_back(val);
  const MeanInterval mx = ComputeMeanInterval(x);
  v.measured = "mean " + Num(mx.mean) + (mx.n > 1 ? " +- " + Num(mx.half_width) + " (95 % CI)" : "") + ", n " +
               std::to_string(mx.n);
  std::ostringstream body;
  body << "seeds " << seeds.front() << ".." << seeds.back() << "; values:";
  for (double val : values) body << " " << Num(val);
  const auto gm = gc != nullptr ? gc->metrics.find(k.metric) : std::map<std::string, GoldenMetric>::const_iterator();
  if (gc == nullptr || gm == gc->metrics.end()) {
    v.outcome = Verdict::kFail;
    v.expected = "(no golden distribution)";
    v.test = "none: create the golden with --update-golden";
    v.body = body.str();
    return v;
  }
  std::vector<double> g;
  for (double val : gm->second.values) if (std::isfinite(val)) g.push_back(val);
  const MeanInterval mg = ComputeMeanInterval(g);
  const double margin = std::max(k.abs_tol, k.rel_tol * std::abs(mg.mean));
  v.expected = "golden mean " + Num(mg.mean) + " (n " + std::to_string(mg.n) + ", sd " + Num(mg.std) + "), band: " +
               (k.worse == Worse::kBoth ? "|change|" : k.worse == Worse::kHigher ? "rise" : "fall") + " <= " +
               Num(margin) + " (" + Num(100 * k.rel_tol) + " %" + (k.abs_tol > 0 ? ", abs " + Num(k.abs_tol) : "") + ")";
  if (x.size() != values.size() || g.size() != gm->second.values.size()) {
    v.outcome = Verdict::kFail;
    v.test = "metric undefined on " + std::to_string(values.size() - x.size()) + " seed(s) of this run, " +
             std::to_string(gm->second.values.size() - g.size()) + " of the golden";
    v.body = body.str();
    return v;
  }
  const bool paired = gc->seeds == seeds;
  const int sides = k.worse == Worse::kBoth ? 2 : 1;
  const double a = alpha_k / sides;
  bool fails = false;
  std::ostringstream test;
  test << (paired ? "paired t (same seeds)" : "Welch t (other seeds)") << ", one-sided"
       << (sides == 2 ? " each way" : "") << ", H0: worse by <= band; alpha " << Num(a);
  for (int s = 0; s < sides; ++s) {
    const double sign = k.worse == Worse::kLower || (sides == 2 && s == 1) ? -1.0 : 1.0;
    const SideTest t = OneSided(x, g, paired, sign, a, margin);
    fails = fails || t.fails;
    test << "; " << (sign > 0 ? "rise " : "fall ") << Num(t.delta) << " (" << Pct(mg.mean != 0 ? t.delta / std::abs(mg.mean) : 0.0)
         << "), lower bound " << Num(t.lower_bound);
  }
  // Design power against a `detect` worse mean from the golden's seed spread, as if unpaired.
  const double effect = suite.detect * std::abs(mg.mean);
  const double z = NormalQuantile(1.0 - a);
  double power = 1.0;
  std::string n95 = "any";
  if (effect <= margin) {
    power = 0.0;
    n95 = "never (band >= the change)";
  } else if (mg.std > 0) {
    const double se = mg.std * std::sqrt(1.0 / std::max<double>(1, mx.n) + 1.0 / std::max<double>(1, mg.n));
    power = NormalCdf((effect - margin) / se - z);
    const double ratio = (z + NormalQuantile(0.95)) * mg.std / (effect - margin);
    n95 = std::to_string(static_cast<long long>(std::ceil(2.0 * ratio * ratio)));
  }
  char pw[160];
  std::snprintf(pw, sizeof(pw), "; power vs %.0f %% worse: %.3f (unpaired bound; seeds for 95 %%: %s)", 100 * suite.detect,
                power, n95.c_str());
  test << pw;
  if (!std::isnan(gm->second.rel_tol) && (gm->second.rel_tol != k.rel_tol || gm->second.abs_tol != k.abs_tol)) {
    test << "; the suite's tolerances are used (the golden was written with rel " << Num(gm->second.rel_tol) << ", abs "
         << Num(gm->second.abs_tol) << ")";
  }
  v.test = test.str();
  body << "; golden:";
  for (double val : gm->second.values) body << " " << Num(val);
  v.body = body.str();
  v.outcome = fails ? Verdict::kFail : Verdict::kPass;
  return v;
}

std::string FirstExactDifference(const GoldenCase& gc, const std::uint64_t seed,
                                 const std::vector<std::pair<std::string, FileHash>>& files, const FlatMetrics& flat) {
  if (!gc.has_exact) return "no exact-tier hashes in the golden (write them with --update-golden)";
  if (gc.exact_seed != seed) {
    return "reference seed " + std::to_string(seed) + " differs from the golden's " + std::to_string(gc.exact_seed);
  }
  for (const auto& entry : gc.files) {
    const std::string& name = entry.first;  // not a structured binding: clang 14 cannot capture one
    const auto& g = entry.second;
    const auto it = std::find_if(files.begin(), files.end(), [&](const auto& f) { return f.first == name; });
    if (it == files.end()) return name + " was not written (the golden has it)";
    if (it->second.hash == g.hash) continue;
    const std::size_t block_lines = name == kFlatMetricsFile ? kMetricsBlockLines : kHashBlockLines;
    std::string where = "beyond line " + std::to_string(std::min(g.lines, it->second.lines));
    for (std::size_t b = 0; b < std::min(g.blocks.size(), it->second.blocks.size()); ++b) {
      if (g.blocks[b] != it->second.blocks[b]) {
        where = "in lines " + std::to_string(b * block_lines + 1) + "-" + std::to_string((b + 1) * block_lines);
        break;
      }
    }
    std::string value;
    for (const auto& [key, gv] : gc.exact_values) {
      const double nv = Metric(flat, key);
      if (!(nv == gv || (std::isnan(nv) && std::isnan(gv)))) {
        value = "; first differing criterion metric " + key + ": " + Full(nv) + " (golden " + Full(gv) + ")";
        break;
      }
    }
    return name + " differs " + where + " (" + std::to_string(it->second.lines) + " lines, golden " +
           std::to_string(g.lines) + ")" + value;
  }
  for (const auto& f : files) {
    if (std::none_of(gc.files.begin(), gc.files.end(), [&](const auto& g) { return g.first == f.first; })) {
      return f.first + " is new (not in the golden)";
    }
  }
  return "";
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '\n': out += "&#10;"; break;
      default: out += (static_cast<unsigned char>(c) < 0x20 && c != '\t') ? ' ' : c;
    }
  }
  return out;
}

std::string JUnitXml(const std::string& suite_name, const std::vector<Verdict>& verdicts, double total_sec) {
  std::size_t failures = 0, errors = 0, skipped = 0;
  for (const auto& v : verdicts) {
    failures += v.outcome == Verdict::kFail;
    errors += v.outcome == Verdict::kError;
    skipped += v.outcome == Verdict::kSkipped;
  }
  char t[32];
  std::snprintf(t, sizeof(t), "%.3f", total_sec);
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"" << XmlEscape(suite_name) << "\" tests=\""
      << verdicts.size() << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" skipped=\"" << skipped
      << "\" time=\"" << t << "\">\n  <testsuite name=\"" << XmlEscape(suite_name) << "\" tests=\"" << verdicts.size()
      << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" skipped=\"" << skipped << "\" time=\"" << t
      << "\">\n";
  for (const auto& v : verdicts) {
    char ts[32];
    std::snprintf(ts, sizeof(ts), "%.3f", v.time_sec);
    xml << "    <testcase classname=\"" << XmlEscape(suite_name + "." + v.case_name) << "\" name=\""
        << XmlEscape(v.criterion) << "\" time=\"" << ts << "\">\n      <properties>"
        << "<property name=\"measured\" value=\"" << XmlEscape(v.measured) << "\"/>"
        << "<property name=\"expected\" value=\"" << XmlEscape(v.expected) << "\"/>"
        << "<property name=\"test\" value=\"" << XmlEscape(v.test) << "\"/></properties>\n";
    const std::string text = "measured: " + v.measured + "\nexpected: " + v.expected + "\ntest: " + v.test +
                             (v.body.empty() ? "" : "\n" + v.body);
    if (v.outcome == Verdict::kFail) {
      xml << "      <failure type=\"" << XmlEscape(v.type) << "\" message=\""
          << XmlEscape("measured " + v.measured + ", expected " + v.expected) << "\">" << XmlEscape(text)
          << "</failure>\n";
    } else if (v.outcome == Verdict::kError) {
      xml << "      <error type=\"" << XmlEscape(v.type) << "\" message=\"" << XmlEscape(v.measured) << "\">"
          << XmlEscape(text) << "</error>\n";
    } else if (v.outcome == Verdict::kSkipped) {
      xml << "      <skipped message=\"" << XmlEscape(v.measured) << "\"/>\n";
    }
    xml << "    </testcase>\n";
  }
  xml << "  </testsuite>\n</testsuites>\n";
  return xml.str();
}

// Splits "path=value" where the path selects methods by name: "estimator.methods[name].key".
bool IsMethodOverride(const std::string& o) {
  const std::size_t eq = o.find('=');
  return o.compare(0, 18, "estimator.methods[") == 0 && eq != std::string::npos && o.find(']') < eq;
}

}  // namespace

Scenario LoadScenarioWithMethodOverrides(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> plain, by_method;
  for (const auto& o : overrides) (IsMethodOverride(o) ? by_method : plain).push_back(o);
  Scenario s = LoadScenarioFile(path, plain);
  if (by_method.empty()) return s;
  YAML::Node root = YAML::Load(ResolvedScenarioYaml(s));
  YAML::Node methods = root["estimator"]["methods"];
  for (const auto& o : by_method) {
    const std::size_t close = o.find(']');
    const std::size_t eq = o.find('=');
    const std::string name = o.substr(18, close - 18);
    if (close + 1 >= eq || o[close + 1] != '.') throw InputError(path + ": override '" + o + "': expected [name].key=value");
    const std::string key = o.substr(close + 2, eq - close - 2);
    const YAML::Node value = ParseYamlText(o.substr(eq + 1), YamlSource{"override " + o.substr(0, eq), {}});
    bool matched = false;
    for (std::size_t i = 0; i < methods.size(); ++i) {
      YAML::Node m = methods[i];
      if (name != "*" && m["name"].Scalar() != name) continue;
      if (!m[key].IsDefined()) throw InputError(path + ": override '" + o + "': '" + key + "' is not a method key");
      m[key] = value;
      matched = true;
    }
    if (!matched && name != "*") throw InputError(path + ": override '" + o + "': no estimation method '" + name + "'");
  }
  YAML::Emitter out;
  out << root;
  return LoadScenarioText(out.c_str(), path + " (with method overrides)", {});
}

int CommandRegress(const RegressArgs& args, const std::atomic<bool>* cancel) {
  const auto t_start = std::chrono::steady_clock::now();
  if (args.tier != "all" && args.tier != "exact" && args.tier != "statistical") {
    throw InputError("regress: --tier must be all, exact or statistical (got '" + args.tier + "')");
  }
  if (args.yes && !args.update_golden) throw InputError("regress: --yes only confirms --update-golden");
  if (args.prune && !args.update_golden && !args.dry_run) throw InputError("regress: --prune needs --update-golden");
  const bool exact_tier = args.tier != "statistical";
  const bool stat_tier = args.tier != "exact";
  const bool updating = args.update_golden || args.dry_run;
  const Suite suite = LoadSuite(args);

  Golden golden;
  const bool have_golden = fs::exists(suite.golden_path);
  if (have_golden) {
    golden = LoadGolden(suite.golden_path);
  } else if (!updating) {
    throw InputError(suite.golden_path + ": golden file missing (create it with --update-golden --yes and review it)");
  }

  // The runs: per case the reference seed (exact: every output) and the other seeds of the
  // statistical tier (metrics only), then one run per ablation criterion at the reference seed.
  std::string out_dir = args.out_dir;
  std::string temp_dir;
  if (args.dry_run) {
    temp_dir = (fs::temp_directory_path() / ("adtbench-regress-dry-" + std::to_string(::getpid()))).string();
    out_dir = temp_dir;
  }
  std::vector<Job> jobs;
  for (std::size_t ci = 0; ci < suite.cases.size(); ++ci) {
    const Case& c = suite.cases[ci];
    const int count = stat_tier && c.HasBands() ? c.seed_count : 1;
    const std::vector<std::uint64_t> seeds = c.Seeds();
    for (int s = 0; s < count; ++s) {
      Job j;
      j.case_index = ci;
      j.seed_slot = static_cast<std::size_t>(s);
      j.seed = seeds[static_cast<std::size_t>(s)];
      j.exact = exact_tier && s == 0;
      j.dir = (fs::path(out_dir) / c.name / ("seed-" + std::to_string(j.seed))).string();
      std::vector<std::string> o = c.overrides;
      SetOverride(&o, "seed=" + std::to_string(j.seed));
      if (!j.exact) {
        for (const auto& kv : NoCsvOverrides()) SetOverride(&o, kv);
      }
      j.scenario = LoadScenarioWithMethodOverrides(c.scenario_path, o);
      j.scenario.name = c.name;
      jobs.push_back(std::move(j));
    }
    for (std::size_t k = 0; k < c.criteria.size(); ++k) {
      if (c.criteria[k].kind != Criterion::kAblation) continue;
      Job j;
      j.case_index = ci;
      j.ablation = static_cast<int>(k);
      j.seed = c.reference_seed;
      j.dir = (fs::path(out_dir) / c.name / ("ablation-" + std::to_string(k))).string();
      std::vector<std::string> o = c.overrides;
      SetOverride(&o, "seed=" + std::to_string(j.seed));
      for (const auto& kv : NoCsvOverrides()) SetOverride(&o, kv);
      for (const auto& kv : c.criteria[k].ablation_set) SetOverride(&o, kv);
      j.scenario = LoadScenarioWithMethodOverrides(c.scenario_path, o);
      j.scenario.name = c.name;
      jobs.push_back(std::move(j));
    }
  }
  PrepareOutputDirectory(out_dir);
  const std::vector<JobResult> results = RunJobs(jobs, suite, args, cancel);

  std::size_t bands = 0;
  for (const auto& c : suite.cases) {
    for (const auto& k : c.criteria) bands += k.kind == Criterion::kBand;
  }
  const double alpha_k = suite.alpha / static_cast<double>(std::max<std::size_t>(1, bands));

  std::vector<Verdict> verdicts;
  Golden updated = golden;
  std::ostringstream diff;
  for (std::size_t ci = 0; ci < suite.cases.size(); ++ci) {
    const Case& c = suite.cases[ci];
    std::vector<std::size_t> main, ablations;
    double case_sec = 0.0;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (jobs[j].case_index != ci) continue;
      (jobs[j].ablation < 0 ? main : ablations).push_back(j);
      case_sec += results[j].wall_sec;
    }
    // The runs themselves: one testcase that carries the case's time and any crash.
    Verdict run;
    run.case_name = c.name;
    run.criterion = "runs (" + std::to_string(main.size()) + " seed(s), " + std::to_string(ablations.size()) + " ablation(s))";
    run.time_sec = case_sec;
    run.type = "crash";
    run.test = "each run in its own process";
    run.measured = "all runs finished";
    std::vector<std::string> errors;
    for (std::size_t j : main) {
      if (!results[j].ok) errors.push_back("seed " + std::to_string(jobs[j].seed) + ": " + results[j].error);
    }
    for (std::size_t j : ablations) {
      if (!results[j].ok) errors.push_back("ablation " + c.criteria[jobs[j].ablation].Name() + ": " + results[j].error);
    }
    if (!errors.empty()) {
      run.outcome = Verdict::kError;
      run.measured = std::to_string(errors.size()) + " run(s) erred: " + errors.front();
      for (const auto& e : errors) run.body += e + "\n";
    }
    verdicts.push_back(run);
    const bool main_ok = std::all_of(main.begin(), main.end(), [&](std::size_t j) { return results[j].ok; });
    const GoldenCase* gc = golden.count(c.name) ? &golden.at(c.name) : nullptr;
    std::vector<std::uint64_t> seeds;
    for (std::size_t j : main) seeds.push_back(jobs[j].seed);

    if (exact_tier) {
      Verdict v;
      v.case_name = c.name;
      v.criterion = "exact: every output identical to the golden hashes";
      v.type = "exact";
      v.expected = "identical hashes of " + std::to_string(RunOutputFiles().size()) + " output files";
      v.test = "FNV-1a 64 per file and per block of lines, seed " + std::to_string(c.reference_seed);
      if (!results[main[0]].ok) {
        v.outcome = Verdict::kSkipped;
        v.measured = "reference run erred";
      } else {
        const std::string d = gc != nullptr ? FirstExactDifference(*gc, c.reference_seed, results[main[0]].files,
                                                                   results[main[0]].metrics)
                                            : "no golden entry for this case";
        v.outcome = d.empty() ? Verdict::kPass : Verdict::kFail;
        v.measured = d.empty() ? "identical" : d;
        GoldenCase& u = updated[c.name];
        std::vector<std::pair<std::string, double>> values;
        for (const auto& k : c.criteria) {
          if (std::none_of(values.begin(), values.end(), [&](const auto& p) { return p.first == k.metric; })) {
            values.emplace_back(k.metric, Metric(results[main[0]].metrics, k.metric));
          }
        }
        if (!d.empty() || !u.has_exact) diff << "  " << c.name << ": exact hashes " << (u.has_exact ? "change: " + d : "new") << "\n";
        u.has_exact = true;
        u.exact_seed = c.reference_seed;
        u.files = results[main[0]].files;
        u.exact_values = values;
      }
      verdicts.push_back(v);
    }

    for (std::size_t k = 0; k < c.criteria.size(); ++k) {
      const Criterion& crit = c.criteria[k];
      if (crit.kind == Criterion::kBand && !stat_tier) continue;
      Verdict v;
      v.case_name = c.name;
      v.criterion = crit.Name();
      if (!main_ok) {
        v.outcome = Verdict::kSkipped;
        v.measured = "case runs erred";
        v.hard = true;
        verdicts.push_back(v);
        continue;
      }
      std::vector<double> values;
      for (std::size_t j : main) values.push_back(Metric(results[j].metrics, crit.metric));
      bool missing = false;
      for (std::size_t j : main) {
        double tmp = 0;
        missing = missing || !FindMetric(results[j].metrics, crit.metric, &tmp);
      }
      if (missing) {
        v.outcome = Verdict::kError;
        v.type = "unknown-metric";
        v.measured = "metric '" + crit.metric + "' not produced by the run";
        v.hard = true;
        verdicts.push_back(v);
        continue;
      }
      switch (crit.kind) {
        case Criterion::kBand: {
          v = BandVerdict(c, crit, seeds, values, gc, suite, alpha_k);
          GoldenCase& u = updated[c.name];
          GoldenMetric gm;
          gm.values = values;
          gm.rel_tol = crit.rel_tol;
          gm.abs_tol = crit.abs_tol;
          gm.worse = ToString(crit.worse);
          const auto old = gc != nullptr ? gc->metrics.find(crit.metric) : std::map<std::string, GoldenMetric>::const_iterator();
          if (gc == nullptr || old == gc->metrics.end()) {
            diff << "  " << c.name << " " << crit.metric << ": new, mean " << Num(ComputeMeanInterval(values).mean) << "\n";
          } else if (old->second.values != values || gc->seeds != seeds) {
            const double om = ComputeMeanInterval(old->second.values).mean;
            const double nm = ComputeMeanInterval(values).mean;
            diff << "  " << c.name << " " << crit.metric << ": mean " << Num(om) << " -> " << Num(nm) << " ("
                 << Pct(om != 0 ? (nm - om) / std::abs(om) : 0.0) << ", " << (v.outcome == Verdict::kPass ? "within" : "OUTSIDE")
                 << " its band), seeds " << old->second.values.size() << " -> " << values.size() << "\n";
          }
          if (gc != nullptr && old != gc->metrics.end() && !std::isnan(old->second.rel_tol) &&
              (old->second.rel_tol != crit.rel_tol || old->second.abs_tol != crit.abs_tol)) {
            diff << "  " << c.name << " " << crit.metric << ": tolerance rel " << Num(old->second.rel_tol) << " -> "
                 << Num(crit.rel_tol) << ", abs " << Num(old->second.abs_tol) << " -> " << Num(crit.abs_tol) << "\n";
          }
          u.metrics[crit.metric] = gm;
          u.seeds = seeds;
          break;
        }
        case Criterion::kMax:
        case Criterion::kMin: {
          v.type = "bound";
          v.hard = true;
          const bool is_max = crit.kind == Criterion::kMax;
          double worst = values[0];
          std::size_t worst_at = 0;
          for (std::size_t i = 0; i < values.size() && !std::isnan(worst); ++i) {
            if (std::isnan(values[i]) || (is_max ? values[i] > worst : values[i] < worst)) worst = values[i], worst_at = i;
          }
          const MeanInterval mean = ComputeMeanInterval(values);
          const double judged = crit.of_mean ? mean.mean : worst;
          const bool ok = std::isfinite(judged) && (is_max ? judged <= crit.bound : judged >= crit.bound);
          v.outcome = ok ? Verdict::kPass : Verdict::kFail;
          v.measured = crit.of_mean ? "mean " + Num(mean.mean) + (mean.n > 1 ? " +- " + Num(mean.half_width) + " (95 % CI)" : "")
                                    : "worst " + Num(worst) + " (seed " + std::to_string(seeds[worst_at]) + ")";
          v.expected = (is_max ? "<= " : ">= ") + Num(crit.bound);
          v.test = (crit.of_mean ? "mean over the seeds (" : "on every seed (") + std::to_string(values.size()) + ")";
          std::ostringstream body;
          body << "values:";
          for (double val : values) body << " " << Num(val);
          v.body = body.str();
          break;
        }
        case Criterion::kAblation: {
          v.type = "ablation";
          v.hard = true;
          const auto it = std::find_if(ablations.begin(), ablations.end(),
                                       [&](std::size_t j) { return jobs[j].ablation == static_cast<int>(k); });
          if (it == ablations.end() || !results[*it].ok) {
            v.outcome = Verdict::kSkipped;
            v.measured = "ablation run erred";
            break;
          }
          const double with = values[0];
          const double without = Metric(results[*it].metrics, crit.metric);
          const double change = std::abs(without - with);
          v.outcome = std::isfinite(change) && change >= crit.min_change ? Verdict::kPass : Verdict::kFail;
          v.measured = Num(with) + " -> " + Num(without) + " with the ablation (change " + Num(change) + ")";
          v.expected = "change >= " + Num(crit.min_change);
          v.test = "reference seed " + std::to_string(c.reference_seed) + ", rerun with the change";
          break;
        }
      }
      verdicts.push_back(v);
    }
  }
  // Golden cases that this suite does not run are kept (or pruned, listed either way).
  std::vector<std::string> order;
  for (const auto& c : suite.cases) order.push_back(c.name);
  for (const auto& [name, gc] : golden) {
    if (std::find(order.begin(), order.end(), name) != order.end()) continue;
    if (args.prune) {
      diff << "  " << name << ": REMOVED from the golden (not in this suite; --prune)\n";
      updated.erase(name);
    } else {
      diff << "  " << name << ": kept (in the golden, not in this suite; --prune removes it)\n";
      order.push_back(name);
    }
  }

  std::size_t failures = 0, errors = 0, hard_failures = 0;
  for (const auto& v : verdicts) {
    failures += v.outcome == Verdict::kFail;
    errors += v.outcome == Verdict::kError;
    hard_failures += (v.hard && v.outcome != Verdict::kPass) || v.outcome == Verdict::kError;
  }
  const double total_sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!args.dry_run) {
    const std::string junit = args.junit_path.empty() ? (fs::path(out_dir) / "junit.xml").string() : args.junit_path;
    const fs::path junit_dir = fs::path(junit).parent_path();
    std::error_code ec;
    if (!junit_dir.empty()) fs::create_directories(junit_dir, ec);
    if (ec) throw RunError("cannot create '" + junit_dir.string() + "' for the JUnit file: " + ec.message());
    WriteFileAtomic(junit, JUnitXml(suite.name, verdicts, total_sec));
  }

  std::cout << "| case | criterion | measured | expected | test | verdict |\n|---|---|---|---|---|---|\n";
  for (const auto& v : verdicts) {
    const char* word = v.outcome == Verdict::kPass ? "pass" : v.outcome == Verdict::kFail ? "**FAIL**"
                       : v.outcome == Verdict::kError ? "**ERROR**" : "skipped";
    std::cout << "| " << v.case_name << " | " << v.criterion << " | " << v.measured << " | " << v.expected << " | "
              << v.test << " | " << word << " |\n";
  }
  // The exact tier is its hash checks; the statistical tier is every other criterion (bands,
  // bounds on every seed, ablations); crashed runs count against both.
  auto tier_of = [](const Verdict& v) { return v.type == "exact" ? "exact" : v.type == "crash" ? "both" : "statistical"; };
  for (const char* tier : {"exact", "statistical"}) {
    std::size_t n = 0, f = 0;
    std::string first;
    for (const auto& v : verdicts) {
      const std::string t = tier_of(v);
      if (t != tier && t != "both") continue;
      if (t == "both" && v.outcome == Verdict::kPass) continue;
      ++n;
      if (v.outcome != Verdict::kPass && v.outcome != Verdict::kSkipped) {
        if (f++ < 4) first += (first.empty() ? "" : "; ") + v.case_name + " " + v.criterion.substr(0, v.criterion.find(' '));
      }
    }
    if (std::string(tier) == "exact" ? !exact_tier : !stat_tier) continue;
    std::cout << "\ntier " << tier << ": " << (n - f) << "/" << n << " pass" << (f ? " (failing: " + first + ")" : "");
  }
  std::cout << "\n\n" << (verdicts.size() - failures - errors) << " passed or skipped, " << failures << " failed, " << errors
            << " errors; statistical tier: " << bands << " banded criteria, alpha " << Num(suite.alpha)
            << " for the suite (" << Num(alpha_k) << " each), " << suite.seeds << " seeds per case by default ("
            << Num(total_sec) << " s)\n";

  int rc = errors > 0 ? 3 : failures > 0 ? 1 : 0;
  if (updating) {
    std::cout << "\nGolden " << suite.golden_path << (have_golden ? "" : " (new)") << ": changes\n"
              << (diff.str().empty() ? "  none\n" : diff.str());
    if (args.dry_run) {
      std::cout << "dry run: nothing written.\n";
      std::error_code ec;
      fs::remove_all(temp_dir, ec);
      return rc == 3 ? 3 : 0;
    }
    if (hard_failures > 0) {
      std::cout << "refusing to write the golden: " << hard_failures
                << " hard criterion/criteria failed or erred (fix them first; bands are what an update moves).\n";
      return errors > 0 ? 3 : 1;
    }
    if (!args.yes) {
      std::cout << "not written: review the changes above, then run again with --update-golden --yes.\n";
      return 0;
    }
    fs::create_directories(fs::path(suite.golden_path).parent_path());
    WriteFileAtomic(suite.golden_path, GoldenYaml(suite.name, updated, order));
    std::cout << "written.\n";
    return 0;
  }
  return rc;
}

}  // namespace adt::bench

#include "bench/regress.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "bench/metric_keys.h"
#include "bench/pipeline.h"
#include "bench/run_dir.h"
#include "bench/scenario.h"
#include "bench/yaml_fields.h"
#include "core/csv.h"
#include "core/error.h"

namespace adt::bench {

namespace fs = std::filesystem;

namespace {

struct Criterion {
  std::string metric;
  enum Kind { kGolden, kMax, kMin } kind = kMax;
  double bound = 0.0;
  double rel_tol = 0.2;
  double abs_tol = 0.0;
  std::string what;  // expected outcome description (empty for checks)
};

struct Case {
  std::string name;
  std::string scenario_path;
  std::vector<std::string> overrides;
  std::vector<Criterion> criteria;
};

struct Verdict {
  std::string case_name;
  std::string criterion;  // "truth.proposed.heading_deg.rms <= 0.05"
  bool passed = false;
  double actual = 0.0;
  std::string expected;
  std::string message;
};

Criterion ParseCriterion(const YamlSource& src, const YAML::Node& node, const std::string& path, bool expectation) {
  CheckMapKeys(src, node, path, {"metric", "golden", "max", "min", "what"});
  Criterion c;
  c.metric = ParseString(src, node["metric"], path + ".metric");
  const int kinds = (node["golden"] ? 1 : 0) + (node["max"] ? 1 : 0) + (node["min"] ? 1 : 0);
  if (kinds != 1) ThrowAt(src, node, path, "give exactly one of golden, max or min");
  if (const YAML::Node g = node["golden"]) {
    if (expectation) ThrowAt(src, g, path + ".golden", "an expected outcome needs max or min, not golden");
    c.kind = Criterion::kGolden;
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
  } else {
    c.kind = Criterion::kMin;
    c.bound = ParseDouble(src, node["min"], path + ".min");
  }
  if (node["what"]) c.what = ParseString(src, node["what"], path + ".what");
  return c;
}

std::vector<Case> LoadSuite(const std::string& path, std::string* name, std::string* golden_path) {
  const YamlSource src{path};
  const YAML::Node root = ParseYamlFile(path);
  CheckMapKeys(src, root, "", {"name", "golden", "cases"});
  *name = root["name"] ? ParseString(src, root["name"], "name") : fs::path(path).stem().string();
  const fs::path dir = fs::path(path).parent_path();
  *golden_path = root["golden"] ? (dir / ParseString(src, root["golden"], "golden")).lexically_normal().string()
                                : (fs::path("results/golden") / (*name + ".yaml")).string();
  const YAML::Node cases = root["cases"];
  if (!cases || !cases.IsSequence() || cases.size() == 0) ThrowAt(src, root, "cases", "expected a non-empty list");
  std::vector<Case> out;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string p = JoinIndex("cases", i);
    CheckMapKeys(src, cases[i], p, {"name", "scenario", "set", "checks", "expect"});
    Case c;
    c.name = ParseString(src, cases[i]["name"], p + ".name");
    // The name is the case's directory under --out: it must not climb out of it ("../x", "a/b").
    std::string why;
    if (!IsSafePathName(c.name, &why)) ThrowAt(src, cases[i]["name"], p + ".name", "case name '" + c.name + "' " + why);
    for (const auto& other : out) {
      if (other.name == c.name) ThrowAt(src, cases[i]["name"], p + ".name", "duplicate case name '" + c.name + "'");
    }
    c.scenario_path = (dir / ParseString(src, cases[i]["scenario"], p + ".scenario")).lexically_normal().string();
    if (const YAML::Node set = cases[i]["set"]) {
      if (!set.IsMap()) ThrowAt(src, set, p + ".set", "expected a map of scenario keys");
      FlattenOverrides(set, "", &c.overrides);
    }
    for (const char* section : {"checks", "expect"}) {
      const YAML::Node list = cases[i][section];
      if (!list) continue;
      if (!list.IsSequence()) ThrowAt(src, list, p + "." + section, "expected a list");
      for (std::size_t k = 0; k < list.size(); ++k) {
        c.criteria.push_back(
            ParseCriterion(src, list[k], JoinIndex(p + "." + section, k), std::string(section) == "expect"));
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

// Files whose bytes must be identical when a run is repeated on the same build.
bool SameOutputs(const fs::path& a, const fs::path& b, std::string* difference) {
  for (const auto& name : RunOutputFiles()) {
    const bool ea = fs::exists(a / name);
    const bool eb = fs::exists(b / name);
    if (ea != eb || (ea && ReadTextFile((a / name).string()) != ReadTextFile((b / name).string()))) {
      *difference = name;
      return false;
    }
  }
  return true;
}

}  // namespace

int CommandRegress(const RegressArgs& args, const std::atomic<bool>* cancel) {
  std::string suite_name;
  std::string golden_path;
  const std::vector<Case> cases = LoadSuite(args.suite_file, &suite_name, &golden_path);
  YAML::Node golden;
  if (fs::exists(golden_path)) {
    golden = ParseYamlFile(golden_path);
  } else if (!args.update_golden) {
    bool needs_golden = false;
    for (const auto& c : cases) {
      for (const auto& k : c.criteria) needs_golden = needs_golden || k.kind == Criterion::kGolden;
    }
    if (needs_golden) {
      throw InputError(golden_path + ": golden file missing (create it with --update-golden and review it)");
    }
  }
  PrepareOutputDirectory(args.out_dir);

  std::vector<Verdict> verdicts;
  std::ostringstream new_golden;
  new_golden << "# Golden bands of regression suite '" << suite_name << "', written by adtbench regress "
             << "--update-golden.\n# Review changes like code: value is the reference run's figure; a check "
             << "passes when |actual - value| <= max(abs_tol, rel_tol * |value|).\n";
  std::ostringstream diff;
  for (const Case& c : cases) {
    if (cancel != nullptr && cancel->load()) throw RunError("regression interrupted");
    Scenario scenario = LoadScenarioFile(c.scenario_path, c.overrides);
    scenario.name = c.name;
    RunConfig config;
    config.out_dir = (fs::path(args.out_dir) / c.name).string();
    config.allow_plots = false;
    config.cancel = cancel;
    const RunResult r = RunScenario(scenario, config);
    const FlatMetrics flat = FlattenMetrics(r.metrics, &r.faults);
    if (args.bit_exact) {
      RunConfig again = config;
      again.out_dir = config.out_dir + "-rerun";
      RunScenario(scenario, again);
      std::string difference;
      Verdict v{c.name, "bit-exact rerun", SameOutputs(config.out_dir, again.out_dir, &difference), 0.0,
                "identical output files", ""};
      if (!v.passed) v.message = difference + " differs between two runs of the same build";
      verdicts.push_back(v);
    }
    new_golden << c.name << ":\n";
    for (const Criterion& k : c.criteria) {
      Verdict v;
      v.case_name = c.name;
      double actual = std::nan("");
      if (!FindMetric(flat, k.metric, &actual)) {
        v.criterion = k.metric;
        v.message = "unknown metric '" + k.metric + "'";
        verdicts.push_back(v);
        continue;
      }
      v.actual = actual;
      switch (k.kind) {
        case Criterion::kMax:
          v.criterion = k.metric + " <= " + Num(k.bound);
          v.expected = "<= " + Num(k.bound);
          v.passed = actual <= k.bound;
          break;
        case Criterion::kMin:
          v.criterion = k.metric + " >= " + Num(k.bound);
          v.expected = ">= " + Num(k.bound);
          v.passed = actual >= k.bound;
          break;
        case Criterion::kGolden: {
          v.criterion = k.metric + " within golden band";
          const YAML::Node g = golden[c.name] ? golden[c.name][k.metric] : YAML::Node();
          double rel = k.rel_tol;
          double abs = k.abs_tol;
          if (g && g["value"]) {
            const YamlSource gsrc{golden_path};
            const double value = ParseDouble(gsrc, g["value"], c.name + "." + k.metric + ".value");
            if (g["rel_tol"]) rel = ParseDouble(gsrc, g["rel_tol"], c.name + "." + k.metric + ".rel_tol");
            if (g["abs_tol"]) abs = ParseDouble(gsrc, g["abs_tol"], c.name + "." + k.metric + ".abs_tol");
            const double band = std::max(abs, rel * std::abs(value));
            v.expected = Num(value) + " +- " + Num(band);
            v.passed = std::abs(actual - value) <= band;
            if (args.update_golden && actual != value) {
              diff << "  " << c.name << " " << k.metric << ": " << Num(value) << " -> " << Num(actual) << "\n";
            }
          } else {
            v.expected = "(no golden value)";
            v.message = "no golden value for this metric in " + golden_path;
            if (args.update_golden) diff << "  " << c.name << " " << k.metric << ": new " << Num(actual) << "\n";
          }
          new_golden << "  " << k.metric << ": {value: " << FormatDouble(actual) << ", rel_tol: " << FormatDouble(rel)
                     << ", abs_tol: " << FormatDouble(abs) << "}\n";
          break;
        }
      }
      if (!k.what.empty()) v.criterion = k.what + " (" + v.criterion + ")";
      verdicts.push_back(v);
    }
  }

  if (args.update_golden) {
    fs::create_directories(fs::path(golden_path).parent_path());
    WriteFileAtomic(golden_path, new_golden.str());
    std::cout << "golden file " << golden_path << " rewritten; changes:\n" << (diff.str().empty() ? "  none\n" : diff.str());
    // The rewritten bands hold by construction; verdicts of golden checks are not meaningful now.
    for (auto& v : verdicts) {
      if (v.criterion.find("golden band") != std::string::npos) v.passed = true;
    }
  }

  std::size_t failures = 0;
  std::ostringstream xml;
  std::ostringstream body;
  for (const auto& v : verdicts) {
    failures += !v.passed;
    body << "    <testcase classname=\"" << XmlEscape(suite_name + "." + v.case_name) << "\" name=\""
         << XmlEscape(v.criterion) << "\">\n";
    body << "      <properties><property name=\"actual\" value=\"" << Num(v.actual)
         << "\"/><property name=\"expected\" value=\"" << XmlEscape(v.expected) << "\"/></properties>\n";
    if (!v.passed) {
      body << "      <failure message=\"" << XmlEscape("actual " + Num(v.actual) + ", expected " + v.expected +
                                                     (v.message.empty() ? "" : ": " + v.message))
           << "\"/>\n";
    }
    body << "    </testcase>\n";
  }
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"" << XmlEscape(suite_name)
      << "\" tests=\"" << verdicts.size() << "\" failures=\"" << failures << "\">\n"
      << body.str() << "  </testsuite>\n</testsuites>\n";
  const std::string junit = args.junit_path.empty() ? (fs::path(args.out_dir) / "junit.xml").string() : args.junit_path;
  WriteFileAtomic(junit, xml.str());

  std::cout << "| case | criterion | actual | expected | verdict |\n|---|---|---|---|---|\n";
  for (const auto& v : verdicts) {
    std::cout << "| " << v.case_name << " | " << v.criterion << " | " << Num(v.actual) << " | " << v.expected << " | "
              << (v.passed ? "pass" : "**FAIL**" + (v.message.empty() ? std::string() : ": " + v.message)) << " |\n";
  }
  std::cout << "\n" << (verdicts.size() - failures) << " passed, " << failures << " failed\n";
  return failures == 0 ? 0 : 1;
}

}  // namespace adt::bench

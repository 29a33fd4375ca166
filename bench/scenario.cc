#include "bench/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>

#include "bench/run_dir.h"
#include "bench/yaml_fields.h"
#include "core/error.h"
#include "estimator/epoch_estimator.h"
#include "sim/gnss/gnss_emulator.h"
#include "sim/truck/truck_simulation.h"

namespace adt::bench {

bool Scenario::IsValid(std::string* why) const {
  std::string name_why;
  if (!IsSafePathName(name, &name_why)) {
    *why = "name '" + name + "' names the results directory and " + name_why;
    return false;
  }
  const double epochs = duration_sec * gnss.rate_hz;
  if (epochs < 1.0) {
    *why = "duration_sec * gnss.rate_hz must give at least one epoch";
    return false;
  }
  if (gnss.moving_base.source == gnss::MovingBaseSource::kRtklib) {
    if (gnss.rate_hz > 20.0) {
      *why = "gnss.moving_base.source rtklib needs gnss.rate_hz <= 20 (RTKLIB pairs rover and base epochs within 25 ms)";
      return false;
    }
    if (duration_sec > 3600.0) {
      *why = "gnss.moving_base.source rtklib runs at most 3600 s (one broadcast ephemeris per satellite)";
      return false;
    }
  }
  return true;
}

void ApplyOverride(YAML::Node& root, const std::string& assignment, const std::string& source_name) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(source_name + ": override '" + assignment + "' must look like key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const YAML::Node value = ParseYamlText(assignment.substr(eq + 1), YamlSource{"override " + path});
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  // Walk with explicit node handles: yaml-cpp's operator[] returns proxies bound to the parent.
  std::vector<std::string> keys;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    keys.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (keys.back().empty()) throw InputError(source_name + ": override '" + assignment + "' has an empty key");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node node = root;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    if (!node.IsMap()) throw InputError(source_name + ": override '" + path + "': '" + keys[i] + "' is not inside a map");
    YAML::Node child = node[keys[i]];
    if (!child.IsDefined() || child.IsNull()) {
      node[keys[i]] = YAML::Node(YAML::NodeType::Map);
      child = node[keys[i]];
    }
    node.reset(child);
  }
  if (!node.IsMap()) throw InputError(source_name + ": override '" + path + "': parent is not a map");
  node[keys.back()] = value;
}

void ValidateScenario(const Scenario& scenario) {
  const auto& methods = scenario.estimator.methods;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const std::string key = "estimator.methods[" + std::to_string(i) + "].name";
    std::string why;
    if (!IsSafePathName(methods[i].name, &why)) {
      throw InputError(key + ": method name '" + methods[i].name + "' " + why);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (methods[j].name == methods[i].name) throw InputError(key + ": method '" + methods[i].name + "' is listed twice");
    }
  }
  const std::string& feedback = scenario.control.feedback;
  if (feedback != "truth") {
    bool known = false;
    std::string names;
    for (const auto& m : methods) {
      known = known || m.name == feedback;
      names += (names.empty() ? "" : ", ") + m.name;
    }
    if (!known) {
      throw InputError("control.feedback: '" + feedback + "' is neither truth nor a method of estimator.methods (" +
                       names + ")");
    }
    if (scenario.gnss.moving_base.source != gnss::MovingBaseSource::kEmulated) {
      throw InputError("control.feedback: closing the loop needs gnss.moving_base.source: emulated (the observation "
                       "level simulates the whole trajectory before estimating)");
    }
  }
  const auto& fig = scenario.output.figures;
  const double pixels = static_cast<double>(fig.width_px) * static_cast<double>(fig.height_px);
  if (scenario.output.plots && pixels > kMaxFigurePixels) {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "output.figures.width_px: %d x %d px is %.0f Mpx, more than the %.0f Mpx a figure may have",
                  fig.width_px, fig.height_px, pixels / 1e6, kMaxFigurePixels / 1e6);
    throw InputError(buf);
  }
  // The modules' own option checks (InputError). The truck's are run without building and settling
  // its ODE world (seconds under a sanitizer); the physics' verdict on the initial state (a RunError:
  // a truck that flips at t = 0) belongs to the run, which reports it (exit 1).
  sim::TruckSimulation::CheckOptions(scenario.truck, scenario.terrain, scenario.route);
  gnss::GnssEmulator emulator(scenario.gnss, scenario.seed);
  for (const auto& method : methods) est::EpochEstimator estimator(method, scenario.estimator, scenario.truck.antennas);
}

namespace {

// The node of "a.b[2].c" in `root`, or an undefined node (for the position of a module's error).
YAML::Node FindKeyNode(const YAML::Node& root, const std::string& path) {
  YAML::Node node = root;
  std::size_t pos = 0;
  while (pos < path.size() && node.IsDefined()) {
    std::size_t end = path.find_first_of(".[", pos);
    if (end == std::string::npos) end = path.size();
    if (end > pos) {
      const std::string key = path.substr(pos, end - pos);
      if (!node.IsMap() || !node[key]) return YAML::Node(YAML::NodeType::Undefined);
      node.reset(node[key]);
    }
    if (end < path.size() && path[end] == '[') {
      const std::size_t close = path.find(']', end);
      if (close == std::string::npos) return YAML::Node(YAML::NodeType::Undefined);
      const std::size_t index = std::stoul(path.substr(end + 1, close - end - 1));
      if (!node.IsSequence() || index >= node.size()) return YAML::Node(YAML::NodeType::Undefined);
      node.reset(node[index]);
      end = close + 1;
    }
    pos = end < path.size() && path[end] == '.' ? end + 1 : end;
  }
  return node;
}

Scenario LoadScenarioNode(YAML::Node root, const std::string& source_name, const std::vector<std::string>& overrides) {
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const std::string key = overrides[i].substr(0, overrides[i].find('='));
    for (std::size_t j = 0; j < i; ++j) {
      if (overrides[j].substr(0, overrides[j].find('=')) == key) {
        throw InputError(source_name + ": override '" + overrides[i] + "' sets '" + key + "' again (after '" +
                         overrides[j] + "'); give each key once");
      }
    }
  }
  for (const auto& o : overrides) ApplyOverride(root, o, source_name);
  const YamlSource src{source_name, overrides};
  Scenario scenario;
  LoadFields(root, scenario, src, "");
  try {
    ValidateScenario(scenario);
  } catch (const InputError& e) {
    // Module messages start with the key path: point at that key in the file (or its override).
    const std::string message = e.what();
    const std::size_t colon = message.find(": ");
    std::string key = colon == std::string::npos ? std::string() : message.substr(0, colon);
    if (key.find(' ') != std::string::npos) key.clear();
    YAML::Node node = key.empty() ? YAML::Node(YAML::NodeType::Undefined) : FindKeyNode(root, key);
    while (!node.IsDefined() && !key.empty()) {  // the nearest enclosing block given in the file
      const std::size_t dot = key.find_last_of(".[");
      key = dot == std::string::npos ? std::string() : key.substr(0, dot);
      node = key.empty() ? root : FindKeyNode(root, key);
    }
    if (!node.IsDefined()) node = root;
    const std::string reported_key = colon == std::string::npos || message.substr(0, colon).find(' ') != std::string::npos
                                         ? std::string("(document)")
                                         : message.substr(0, colon);
    ThrowAt(src, node, reported_key, colon == std::string::npos ? message : message.substr(colon + 2));
  }
  return scenario;
}

}  // namespace

Scenario LoadScenarioText(const std::string& text, const std::string& source_name,
                          const std::vector<std::string>& overrides) {
  return LoadScenarioNode(ParseYamlText(text, YamlSource{source_name}), source_name, overrides);
}

Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides) {
  return LoadScenarioNode(ParseYamlFile(path), path, overrides);
}

std::string ResolvedScenarioYaml(const Scenario& scenario) {
  return "# Resolved scenario written by adtbench: every key with its value, defaults filled in.\n"
         "# `adtbench run` on this file replays the run exactly.\n" +
         WriteFields(scenario);
}

std::string ScenarioSchemaMarkdown() {
  return "| key | type | unit | default | range | description |\n"
         "|---|---|---|---|---|---|\n" +
         SchemaMarkdown(Scenario{}, "");
}

TableKind ResolveTableKind(const Scenario& scenario) {
  if (scenario.output.table != TableKind::kAuto) return scenario.output.table;
  return scenario.route.kind == sim::RouteKind::kStatic ? TableKind::kStatic : TableKind::kKinematic;
}

}  // namespace adt::bench

#include "bench/scenario.h"

#include <yaml-cpp/yaml.h>

#include "bench/yaml_fields.h"
#include "core/error.h"

namespace adt::bench {

bool Scenario::IsValid(std::string* why) const {
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") {
    *why = "name must be a non-empty file name without '/'";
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

Scenario LoadScenarioText(const std::string& text, const std::string& source_name,
                          const std::vector<std::string>& overrides) {
  const YamlSource src{source_name};
  YAML::Node root = ParseYamlText(text, src);
  for (const auto& o : overrides) ApplyOverride(root, o, source_name);
  Scenario scenario;
  LoadFields(root, scenario, src, "");
  return scenario;
}

Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides) {
  const YamlSource src{path};
  YAML::Node root = ParseYamlFile(path);
  for (const auto& o : overrides) ApplyOverride(root, o, path);
  Scenario scenario;
  LoadFields(root, scenario, src, "");
  return scenario;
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

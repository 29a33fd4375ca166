#include "bench/yaml_fields.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>

namespace adt::bench {

std::string JoinKey(std::string_view parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  return std::string(parent) + "." + std::string(key);
}

std::string JoinIndex(std::string_view parent, std::size_t index) {
  return std::string(parent) + "[" + std::to_string(index) + "]";
}

void ThrowAt(const YamlSource& src, const YAML::Node& node, std::string_view key_path, std::string_view message) {
  std::string where = src.file;
  if (node.IsDefined()) {
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0 && mark.column >= 0) {
      where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    }
  }
  throw InputError(where + ": " + std::string(key_path) + ": " + std::string(message));
}

namespace {
const std::string& ScalarOrThrow(const YamlSource& src, const YAML::Node& node, std::string_view key_path,
                                 std::string_view what) {
  if (!node.IsDefined()) ThrowAt(src, node, key_path, "missing: expected " + std::string(what));
  if (!node.IsScalar()) ThrowAt(src, node, key_path, "expected " + std::string(what));
  return node.Scalar();
}
}  // namespace

double ParseDouble(const YamlSource& src, const YAML::Node& node, std::string_view key_path) {
  const std::string& text = ScalarOrThrow(src, node, key_path, "a number");
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  double value = 0.0;
  auto result = std::from_chars(first, last, value);
  if (text.empty() || result.ec == std::errc::invalid_argument || result.ptr != last) {
    ThrowAt(src, node, key_path, "expected a number, got '" + text + "'");
  }
  if (result.ec == std::errc::result_out_of_range || !std::isfinite(value)) {
    ThrowAt(src, node, key_path, "must be a finite number, got '" + text + "'");
  }
  return value;
}

std::int64_t ParseInt(const YamlSource& src, const YAML::Node& node, std::string_view key_path) {
  const std::string& text = ScalarOrThrow(src, node, key_path, "an integer");
  std::int64_t value = 0;
  auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    ThrowAt(src, node, key_path, "expected an integer, got '" + text + "'");
  }
  return value;
}

std::uint64_t ParseUint64(const YamlSource& src, const YAML::Node& node, std::string_view key_path) {
  const std::string& text = ScalarOrThrow(src, node, key_path, "a non-negative integer");
  std::uint64_t value = 0;
  auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    ThrowAt(src, node, key_path, "expected a non-negative integer, got '" + text + "'");
  }
  return value;
}

bool ParseBool(const YamlSource& src, const YAML::Node& node, std::string_view key_path) {
  const std::string& text = ScalarOrThrow(src, node, key_path, "true or false");
  if (text == "true") return true;
  if (text == "false") return false;
  ThrowAt(src, node, key_path, "expected true or false, got '" + text + "'");
}

std::string ParseString(const YamlSource& src, const YAML::Node& node, std::string_view key_path) {
  return ScalarOrThrow(src, node, key_path, "a text value");
}

void CheckRange(const YamlSource& src, const YAML::Node& node, std::string_view key_path, double value,
                const FieldInfo& info) {
  if (!info.InRange(value)) {
    ThrowAt(src, node, key_path, "must be in " + info.RangeText() + ", got " + FormatDouble(value));
  }
}

void ThrowUnknownKey(const YamlSource& src, const YAML::Node& key_node, std::string_view parent_path,
                     const std::string& key, const std::vector<std::string>& known) {
  const std::string guess = ClosestMatch(key, known);
  std::string message = "unknown key";
  if (!guess.empty()) {
    message += " (did you mean '" + guess + "'?)";
  } else {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    message += "; known keys here: " + list;
  }
  ThrowAt(src, key_node, JoinKey(parent_path, key), message);
}

std::string QuoteYamlString(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\x%02x", static_cast<unsigned char>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

void CheckMapKeys(const YamlSource& src, const YAML::Node& map, const std::string& path,
                  const std::vector<std::string>& known) {
  if (!map.IsMap()) ThrowAt(src, map, path.empty() ? "(document)" : path, "expected a map of keys");
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    bool ok = false;
    for (const auto& k : known) ok = ok || k == key;
    if (!ok) ThrowUnknownKey(src, it->first, path, key, known);
  }
}

std::string FlowText(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

void FlattenOverrides(const YAML::Node& node, const std::string& prefix, std::vector<std::string>* out) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = prefix.empty() ? it->first.Scalar() : prefix + "." + it->first.Scalar();
    if (it->second.IsMap()) {
      FlattenOverrides(it->second, key, out);
    } else {
      out->push_back(key + "=" + FlowText(it->second));
    }
  }
}

YAML::Node ParseYamlText(const std::string& text, const YamlSource& src) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::string where = src.file;
    if (e.mark.line >= 0) where += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    throw InputError(where + ": invalid YAML: " + e.msg);
  }
}

YAML::Node ParseYamlFile(const std::string& path) { return ParseYamlText(ReadTextFile(path), YamlSource{path}); }

}  // namespace adt::bench

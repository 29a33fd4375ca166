// YAML serialisation of options structs through their VisitFields lists (core/fields.h).
//
// Loading is strict: an unknown key is an error with a "did you mean" suggestion, a wrong type,
// a non-finite number or a value outside the field's range is an error naming the file, line,
// column and key path, and a struct's IsValid() is called after its fields are read. Keys that
// are absent keep their in-class defaults. Writing emits every field (defaults filled in) so a
// resolved scenario replays exactly; numbers are written in shortest round-trip form.
//
//   YamlSource src{"scenarios/figure8.yaml"};
//   Scenario s;
//   LoadFields(root_node, s, src, "");         // throws adt::InputError
//   std::string text = WriteFields(s);        // YAML with a comment per key (unit, doc)
//   std::string doc = SchemaMarkdown(s, "");  // the table of scenarios/README.md
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/csv.h"
#include "core/error.h"
#include "core/fields.h"

namespace adt::bench {

// Where a node came from, for error messages. Errors at a key an override set (or inside it)
// name the override instead of a position in the file, which the override's value never had.
struct YamlSource {
  std::string file;
  std::vector<std::string> overrides;  // "key.path=value" applied on top of the file
};

// "file:line:column: key.path: message" (line and column 1-based; omitted if unknown).
[[noreturn]] void ThrowAt(const YamlSource& src, const YAML::Node& node, std::string_view key_path,
                          std::string_view message);
std::string JoinKey(std::string_view parent, std::string_view key);
std::string JoinIndex(std::string_view parent, std::size_t index);

// Scalar parsers: strict, no silent truncation, finite numbers only.
double ParseDouble(const YamlSource& src, const YAML::Node& node, std::string_view key_path);
std::int64_t ParseInt(const YamlSource& src, const YAML::Node& node, std::string_view key_path);
std::uint64_t ParseUint64(const YamlSource& src, const YAML::Node& node, std::string_view key_path);
bool ParseBool(const YamlSource& src, const YAML::Node& node, std::string_view key_path);
std::string ParseString(const YamlSource& src, const YAML::Node& node, std::string_view key_path);
void CheckRange(const YamlSource& src, const YAML::Node& node, std::string_view key_path, double value,
                const FieldInfo& info);
// Unknown-key error with the closest known key as a suggestion.
[[noreturn]] void ThrowUnknownKey(const YamlSource& src, const YAML::Node& key_node, std::string_view parent_path,
                                  const std::string& key, const std::vector<std::string>& known);
std::string QuoteYamlString(std::string_view s);

// For hand-parsed files (sweeps, suites): throws unless `map` is a map whose keys are all in `known`.
void CheckMapKeys(const YamlSource& src, const YAML::Node& map, const std::string& path,
                  const std::vector<std::string>& known);
// A YAML value as flow text that ParseYamlText reads back to the same node.
std::string FlowText(const YAML::Node& node);
// Flattens a nested map of scenario keys ({a: {b: 1}, c.d: 2}) into "a.b=1", "c.d=2" overrides.
void FlattenOverrides(const YAML::Node& node, const std::string& prefix, std::vector<std::string>* out);

// Parses a YAML document; syntax errors become InputError naming file, line and column, and so do
// a second document in the text and a quoted value whose closing quote is not on its line (a
// forgotten quote would otherwise swallow the keys that follow).
YAML::Node ParseYamlText(const std::string& text, const YamlSource& src);
// ParseYamlText of a file; a directory, or a file without a document (empty, comments only), is an
// InputError too: it would otherwise load as "every default".
YAML::Node ParseYamlFile(const std::string& path);

template <class T>
void LoadFields(const YAML::Node& node, T& object, const YamlSource& src, const std::string& path);

namespace detail {

template <class U>
struct IsStructList : std::false_type {};
template <class E, class A>
struct IsStructList<std::vector<E, A>> : HasVisitFields<E> {};

struct KeyCollector {
  std::vector<std::string> keys;
  template <class U>
  void operator()(std::string_view key, U&, const FieldInfo&) {
    keys.emplace_back(key);
  }
};

template <class U>
void LoadValue(const YAML::Node& node, U& field, const FieldInfo& info, const YamlSource& src,
               const std::string& path) {
  if (!node.IsDefined() || node.IsNull()) ThrowAt(src, node, path, "missing value");
  if constexpr (std::is_same_v<U, double>) {
    field = ParseDouble(src, node, path);
    CheckRange(src, node, path, field, info);
  } else if constexpr (std::is_same_v<U, bool>) {
    field = ParseBool(src, node, path);
  } else if constexpr (std::is_same_v<U, int>) {
    const std::int64_t v = ParseInt(src, node, path);
    if (v < -2147483647LL || v > 2147483647LL) ThrowAt(src, node, path, "integer out of range");
    CheckRange(src, node, path, static_cast<double>(v), info);
    field = static_cast<int>(v);
  } else if constexpr (std::is_same_v<U, std::uint64_t>) {
    field = ParseUint64(src, node, path);
  } else if constexpr (std::is_same_v<U, std::string>) {
    field = ParseString(src, node, path);
  } else if constexpr (std::is_enum_v<U>) {
    const std::string name = ParseString(src, node, path);
    if (!EnumFromString(name, &field)) {
      std::vector<std::string> names;
      std::string list;
      for (const auto& e : EnumNames(U{})) {
        names.emplace_back(e.name);
        list += (list.empty() ? "" : ", ") + std::string(e.name);
      }
      const std::string guess = ClosestMatch(name, names);
      ThrowAt(src, node, path,
              "unknown value '" + name + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                  "; expected one of: " + list);
    }
  } else if constexpr (IsStdArray<U>::value) {
    if (!node.IsSequence() || node.size() != std::tuple_size_v<U>) {
      ThrowAt(src, node, path, "expected a list of " + std::to_string(std::tuple_size_v<U>) + " numbers");
    }
    for (std::size_t i = 0; i < field.size(); ++i) {
      LoadValue(node[i], field[i], info, src, JoinIndex(path, i));
    }
  } else if constexpr (IsStdVector<U>::value) {
    if (!node.IsSequence()) ThrowAt(src, node, path, "expected a list");
    U loaded;
    for (std::size_t i = 0; i < node.size(); ++i) {
      typename U::value_type element{};
      LoadValue(node[i], element, info, src, JoinIndex(path, i));
      loaded.push_back(std::move(element));
    }
    field = std::move(loaded);
  } else if constexpr (HasVisitFields<U>::value) {
    LoadFields(node, field, src, path);
  } else {
    static_assert(sizeof(U) == 0, "unsupported field type");
  }
}

template <class U>
void WriteValue(std::ostringstream& os, const U& field, int indent);

template <class U>
constexpr bool IsBlockValue() {
  return HasVisitFields<U>::value || IsStructList<U>::value;
}

struct Writer {
  std::ostringstream& os;
  int indent;
  template <class U>
  void operator()(std::string_view key, U& field, const FieldInfo& info) {
    os << std::string(indent, ' ') << key << ":";
    if constexpr (IsBlockValue<U>()) {
      if constexpr (IsStructList<U>::value) {
        if (field.empty()) {
          os << " []\n";
          return;
        }
      }
      os << "\n";
      WriteValue(os, field, indent + 2);
    } else {
      os << " ";
      WriteValue(os, field, indent);
      std::string comment;
      if (!info.unit.empty() && info.unit != "-") comment += "[" + std::string(info.unit) + "] ";
      comment += std::string(info.doc);
      if (!comment.empty()) os << "  # " << comment;
      os << "\n";
    }
  }
};

template <class U>
void WriteValue(std::ostringstream& os, const U& field, int indent) {
  if constexpr (std::is_same_v<U, double>) {
    os << FormatDouble(field);
  } else if constexpr (std::is_same_v<U, bool>) {
    os << (field ? "true" : "false");
  } else if constexpr (std::is_same_v<U, int> || std::is_same_v<U, std::uint64_t>) {
    os << field;
  } else if constexpr (std::is_same_v<U, std::string>) {
    os << QuoteYamlString(field);
  } else if constexpr (std::is_enum_v<U>) {
    os << EnumToString(field);
  } else if constexpr (IsStdArray<U>::value ||
                       (IsStdVector<U>::value && !IsStructList<U>::value)) {
    os << "[";
    for (std::size_t i = 0; i < field.size(); ++i) {
      if (i) os << ", ";
      WriteValue(os, field[i], indent);
    }
    os << "]";
  } else if constexpr (IsStdVector<U>::value) {
    for (const auto& element : field) {
      std::ostringstream item;
      WriteValue(item, element, indent + 2);
      // Turn the first line's indentation into the list dash.
      std::string text = item.str();
      text.replace(0, static_cast<std::size_t>(indent + 2), std::string(indent, ' ') + "- ");
      os << text;
    }
  } else if constexpr (HasVisitFields<U>::value) {
    U copy = field;  // VisitFields is non-const by design (the loader writes through it)
    Writer w{os, indent};
    copy.VisitFields(w);
  }
}

template <class U>
std::string TypeName() {
  if constexpr (std::is_same_v<U, double>) {
    return "number";
  } else if constexpr (std::is_same_v<U, bool>) {
    return "bool";
  } else if constexpr (std::is_same_v<U, int> || std::is_same_v<U, std::uint64_t>) {
    return "integer";
  } else if constexpr (std::is_same_v<U, std::string>) {
    return "string";
  } else if constexpr (std::is_enum_v<U>) {
    std::string names;
    for (const auto& e : EnumNames(U{})) names += (names.empty() ? "" : " \\| ") + std::string(e.name);
    return names;
  } else if constexpr (IsStdArray<U>::value) {
    return "[" + std::to_string(std::tuple_size_v<U>) + " numbers]";
  } else if constexpr (IsStdVector<U>::value) {
    if constexpr (IsStructList<U>::value) {
      return "list of maps";
    } else {
      return "list of " + TypeName<typename U::value_type>();
    }
  } else {
    return "map";
  }
}

struct SchemaWriter {
  std::ostringstream& os;
  std::string parent;
  template <class U>
  void operator()(std::string_view key, U& field, const FieldInfo& info) {
    const std::string path = JoinKey(parent, key);
    if constexpr (HasVisitFields<U>::value) {
      SchemaWriter nested{os, path};
      U copy = field;
      copy.VisitFields(nested);
    } else {
      std::ostringstream value;
      if constexpr (IsStructList<U>::value) {
        value << (field.empty() ? "[]" : std::to_string(field.size()) + " entries");
      } else {
        WriteValue(value, field, 0);
      }
      // '|' inside a cell would end it: escaped, so every row keeps its six columns.
      auto cell = [](std::string text) {
        for (std::size_t p = text.find('|'); p != std::string::npos; p = text.find('|', p + 2)) text.insert(p, "\\");
        return text;
      };
      os << "| `" << path << "` | " << TypeName<U>() << " | " << (info.unit.empty() ? "" : std::string(info.unit))
         << " | `" << cell(value.str()) << "` | " << cell(info.RangeText()) << " | " << cell(std::string(info.doc))
         << " |\n";
      if constexpr (IsStructList<U>::value) {
        SchemaWriter nested{os, path + "[]"};
        typename U::value_type element{};
        element.VisitFields(nested);
      }
    }
  }
};

}  // namespace detail

template <class T>
void LoadFields(const YAML::Node& node, T& object, const YamlSource& src, const std::string& path) {
  if (!node.IsMap()) {
    if (node.IsNull() && path.empty()) return;  // an empty document keeps every default
    ThrowAt(src, node, path.empty() ? "(document)" : path, "expected a map of keys");
  }
  detail::KeyCollector collector;
  object.VisitFields(collector);
  std::vector<std::pair<std::string, YAML::Node>> seen;  // key text and key node (for its position)
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) ThrowAt(src, it->first, path, "keys must be plain names");
    const std::string key = it->first.Scalar();
    for (const auto& s : seen) {
      if (s.first == key) ThrowAt(src, it->first, JoinKey(path, key), "duplicate key");
    }
    seen.emplace_back(key, it->first);
    bool known = false;
    for (const auto& k : collector.keys) known = known || k == key;
    if (!known) ThrowUnknownKey(src, it->first, path, key, collector.keys);
  }
  auto loader = [&](std::string_view key, auto& field, const FieldInfo& info) {
    for (const auto& [text, key_node] : seen) {
      if (text != key) continue;
      const YAML::Node child = node[text];
      // A key without a value is reported at the key, not where the parser noticed the gap.
      if (child.IsNull()) ThrowAt(src, key_node, JoinKey(path, key), "missing value");
      detail::LoadValue(child, field, info, src, JoinKey(path, key));
    }
  };
  object.VisitFields(loader);
  if constexpr (HasIsValid<T>::value) {
    std::string why;
    if (!object.IsValid(&why)) ThrowAt(src, node, path.empty() ? "(document)" : path, why);
  }
}

// Every field of `object` as YAML, with unit and doc comments.
template <class T>
std::string WriteFields(const T& object) {
  std::ostringstream os;
  detail::WriteValue(os, object, 0);
  return os.str();
}

// Markdown table rows "| key | type | unit | default | range | description |" for every leaf field.
template <class T>
std::string SchemaMarkdown(const T& object, const std::string& prefix) {
  std::ostringstream os;
  detail::SchemaWriter writer{os, prefix};
  T copy = object;
  copy.VisitFields(writer);
  return os.str();
}

}  // namespace adt::bench

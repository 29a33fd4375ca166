#include "bench/yaml_fields.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

namespace adt::bench {

std::string JoinKey(std::string_view parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  return std::string(parent) + "." + std::string(key);
}

std::string JoinIndex(std::string_view parent, std::size_t index) {
  return std::string(parent) + "[" + std::to_string(index) + "]";
}

void ThrowAt(const YamlSource& src, const YAML::Node& node, std::string_view key_path, std::string_view message) {
  std::string with;
  for (const auto& o : src.overrides) {
    const std::string key = o.substr(0, o.find('='));
    const bool inside = key_path == key || key_path.rfind(key + ".", 0) == 0 || key_path.rfind(key + "[", 0) == 0;
    if (inside) {
      throw InputError(src.file + ": override '" + o + "': " + std::string(key_path) + ": " + std::string(message));
    }
    // A check of a whole block the override is part of: the file position stays, the override is named.
    const bool encloses = key_path.empty() || key_path == "(document)" || key.rfind(std::string(key_path) + ".", 0) == 0;
    if (encloses) with += (with.empty() ? " (with override '" : ", '") + o + "'";
  }
  if (!with.empty()) with += ")";
  std::string where = src.file;
  if (node.IsDefined()) {
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0 && mark.column >= 0) {
      where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    }
  }
  throw InputError(where + ": " + std::string(key_path) + ": " + std::string(message) + with);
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

namespace {

// Quoted scalars must close on the line they open: a forgotten closing quote otherwise runs on
// over the next lines and swallows their keys as text. Aliased nodes share a mark and are
// visited once (billion-laughs documents stay linear).
void CheckQuotesClose(const YAML::Node& node, const std::vector<std::string_view>& lines, const YamlSource& src,
                      std::set<std::pair<int, int>>* seen) {
  const YAML::Mark mark = node.Mark();
  if (!seen->emplace(mark.line, mark.column).second) return;
  if (node.IsScalar()) {
    if (mark.line < 0 || static_cast<std::size_t>(mark.line) >= lines.size()) return;
    const std::string_view line = lines[static_cast<std::size_t>(mark.line)];
    const std::size_t col = static_cast<std::size_t>(mark.column);
    if (col >= line.size() || (line[col] != '"' && line[col] != '\'')) return;
    const char q = line[col];
    for (std::size_t i = col + 1; i < line.size(); ++i) {
      if (q == '"' && line[i] == '\\') {
        ++i;
      } else if (line[i] == q) {
        if (q == '\'' && i + 1 < line.size() && line[i + 1] == '\'') {
          ++i;
        } else {
          return;
        }
      }
    }
    ThrowAt(src, node, "(quoted text)",
            "the closing quote is not on this line; a missing quote swallows the keys that follow");
  } else if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      CheckQuotesClose(it->first, lines, src, seen);
      CheckQuotesClose(it->second, lines, src, seen);
    }
  } else if (node.IsSequence()) {
    for (const auto& child : node) CheckQuotesClose(child, lines, src, seen);
  }
}

}  // namespace

namespace {

// Where each document of a text starts and where its first node is, without building the nodes.
// yaml-cpp's LoadAll cannot be used: on a stray token it cannot place (a ',' or '?' at top level)
// its parser yields an empty document without consuming the token, and LoadAll then collects empty
// documents until memory runs out.
class DocumentMarks : public YAML::EventHandler {
 public:
  YAML::Mark start, first_node;
  void OnDocumentStart(const YAML::Mark& mark) override {
    start = mark;
    first_node = YAML::Mark::null_mark();
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string&) override { Node(mark); }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnMapEnd() override {}

 private:
  void Node(const YAML::Mark& mark) {
    if (first_node.is_null()) first_node = mark;
  }
};

std::string At(const YamlSource& src, const YAML::Mark& mark) {
  if (mark.line < 0 || mark.column < 0) return src.file;
  return src.file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

}  // namespace

YAML::Node ParseYamlText(const std::string& text, const YamlSource& src) {
  std::vector<YAML::Node> docs;
  try {
    // First pass over the events: at most two documents, so a stuck parser cannot loop.
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentMarks marks;
    if (parser.HandleNextDocument(marks)) {
      const YAML::Mark first_start = marks.start;
      if (parser.HandleNextDocument(marks)) {
        if (marks.start.pos == first_start.pos) {
          throw InputError(At(src, marks.start) + ": invalid YAML: this character cannot start a value here");
        }
        throw InputError(At(src, marks.first_node.is_null() ? marks.start : marks.first_node) +
                         ": (document): a second YAML document ('---'); a file holds one document, the rest would "
                         "be ignored");
      }
      docs.push_back(YAML::Load(text));  // the one document (Load reads only the first)
    }
  } catch (const YAML::Exception& e) {
    std::string where = src.file;
    if (e.mark.line >= 0) where += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    throw InputError(where + ": invalid YAML: " + e.msg);
  }
  if (docs.empty()) return YAML::Node();
  std::vector<std::string_view> lines;
  for (std::size_t pos = 0; pos <= text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    lines.emplace_back(text.data() + pos, end - pos);
    pos = end + 1;
  }
  std::set<std::pair<int, int>> seen;
  CheckQuotesClose(docs[0], lines, src, &seen);
  return docs[0];
}

YAML::Node ParseYamlFile(const std::string& path) {
  YAML::Node root = ParseYamlText(ReadTextFile(path), YamlSource{path});
  if (!root.IsDefined() || root.IsNull()) {
    throw InputError(path + ": the file holds no YAML document (it is empty or only comments)");
  }
  return root;
}

}  // namespace adt::bench

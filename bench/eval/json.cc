#include "bench/eval/json.h"

#include <cmath>
#include <string>
#include <utility>

#include "core/csv.h"
#include "core/error.h"

namespace adt::eval {

namespace {

std::string Quote(const std::string& s) {
  return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
}

void Write(const Json& v, int depth, int inline_depth, std::string* out) {
  const bool one_line = depth >= inline_depth;
  const auto newline = [&](int d) {
    if (!one_line) *out += '\n' + std::string(2 * static_cast<std::size_t>(d), ' ');
  };
  switch (v.type()) {
    case Json::value_t::object:
    case Json::value_t::array: {
      const bool object = v.is_object();
      *out += object ? '{' : '[';
      if (v.empty()) {
        *out += object ? '}' : ']';
        return;
      }
      bool first = true;
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (!first) *out += one_line ? ", " : ",";
        first = false;
        newline(depth + 1);
        if (object) *out += Quote(it.key()) + ": ";
        Write(it.value(), depth + 1, inline_depth, out);
      }
      newline(depth);
      *out += object ? '}' : ']';
      return;
    }
    case Json::value_t::number_float: {
      const double x = v.get<double>();
      *out += std::isfinite(x) ? FormatDouble(x) : "null";
      return;
    }
    case Json::value_t::string:
      *out += Quote(v.get_ref<const std::string&>());
      return;
    default:  // null, boolean, integers: nlohmann's own spelling
      *out += v.dump();
      return;
  }
}

}  // namespace

std::string JsonText(const Json& value, int inline_depth) {
  std::string out;
  Write(value, 0, inline_depth, &out);
  return out + "\n";
}

JsonArrayStream::JsonArrayStream(const Json& head, const std::string& array_key, int inline_depth, Sink sink)
    : inline_depth_(inline_depth), sink_(std::move(sink)) {
  if (inline_depth < 2 || !head.is_object()) throw RunError("JsonArrayStream: needs an object head and inline_depth >= 2");
  std::string text = "{";
  for (auto it = head.begin(); it != head.end(); ++it) {
    text += "\n  " + Quote(it.key()) + ": ";
    Write(it.value(), 1, inline_depth, &text);
    text += ",";
  }
  text += "\n  " + Quote(array_key) + ": [";
  sink_(text);
}

void JsonArrayStream::Append(const Json& element) {
  std::string text = empty_ ? "\n    " : ",\n    ";
  Write(element, 2, inline_depth_, &text);
  empty_ = false;
  sink_(text);
}

void JsonArrayStream::Finish() { sink_(empty_ ? "]\n}\n" : "\n  ]\n}\n"); }

nlohmann::json ParseJsonText(const std::string& text, const std::string& source_name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source_name + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
}

nlohmann::json ReadJsonFile(const std::string& path) { return ParseJsonText(ReadTextFile(path), path); }

}  // namespace adt::eval

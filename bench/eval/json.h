// The bench's one JSON writer and one JSON reader, both on nlohmann-json (Debian
// nlohmann-json3-dev). Build a Json value (keys keep their insertion order), write it with
// JsonText; read with ParseJsonText / ReadJsonFile.
//
//   Json j;
//   j["epochs"] = std::size_t{3000};
//   j["rms_m"] = 0.0123;
//   WriteFileAtomic(path, JsonText(j));
#pragma once

#include <climits>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace adt::eval {

using Json = nlohmann::ordered_json;

// Two-space indent, "key": value, one element per line, a final newline. Floating-point numbers
// are written as FormatDouble writes them (shortest round trip, "2" not "2.0"), non-finite ones
// as null; integers as integers; strings escaped by nlohmann (invalid UTF-8 becomes U+FFFD, never an
// exception). Containers at depth >= inline_depth (the root is depth 0) go on one line as
// {"a": 1, "b": [2, 3]}.
std::string JsonText(const Json& value, int inline_depth = INT_MAX);

// JsonText of an object whose last key holds a long array, written element by element so the array
// is never held whole (a merge of 1e6 runs): `head`'s keys, then `array_key`: [elements...]. The
// bytes equal JsonText(head + {array_key: [elements]}, inline_depth); inline_depth must be >= 2
// (root and array one item per line). Appends to whatever sink the caller gives (a file).
class JsonArrayStream {
 public:
  using Sink = std::function<void(const std::string& text)>;
  JsonArrayStream(const Json& head, const std::string& array_key, int inline_depth, Sink sink);
  void Append(const Json& element);
  // Closes the array and the object (with JsonText's final newline).
  void Finish();

 private:
  int inline_depth_;
  Sink sink_;
  bool empty_ = true;
};

// nlohmann's parser; a syntax error is an InputError "<source_name>: not valid JSON (byte N)".
nlohmann::json ParseJsonText(const std::string& text, const std::string& source_name);
nlohmann::json ReadJsonFile(const std::string& path);

}  // namespace adt::eval

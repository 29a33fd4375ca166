// The one JSON writer: layout, number spelling, escaping, one-line nesting; the one reader's error.
#include "bench/eval/json.h"

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace adt::eval {
namespace {

TEST(Json, LayoutAndNumbersAsFormatDoubleWritesThem) {
  Json j;
  j["n"] = std::size_t{3};
  j["x"] = 2.0;
  j["y"] = 0.1 + 0.2;
  j["z"] = 1e-5;
  j["bad"] = std::nan("");
  j["inf"] = std::numeric_limits<double>::infinity();
  j["list"] = Json::array({1, "a"});
  j["empty"] = Json::object();
  EXPECT_EQ(JsonText(j),
            "{\n  \"n\": 3,\n  \"x\": 2,\n  \"y\": 0.30000000000000004,\n  \"z\": 1e-05,\n  \"bad\": null,\n"
            "  \"inf\": null,\n  \"list\": [\n    1,\n    \"a\"\n  ],\n  \"empty\": {}\n}\n");
  // Read back exactly by the parser.
  const nlohmann::json back = ParseJsonText(JsonText(j), "t.json");
  EXPECT_EQ(back["y"].get<double>(), 0.1 + 0.2);
  EXPECT_TRUE(back["bad"].is_null());
}

TEST(Json, InlineDepthPutsDeeperContainersOnOneLine) {
  Json j;
  j["runs"] = Json::array();
  j["runs"].push_back(Json{{"index", 0}, {"p", Json{{"a", "1"}}}, {"m", Json::object()}});
  j["runs"].push_back(Json{{"index", 1}, {"p", Json{{"a", "2"}, {"b", "x"}}}, {"m", Json{{"k", 0.5}}}});
  EXPECT_EQ(JsonText(j, 2),
            "{\n  \"runs\": [\n    {\"index\": 0, \"p\": {\"a\": \"1\"}, \"m\": {}},\n"
            "    {\"index\": 1, \"p\": {\"a\": \"2\", \"b\": \"x\"}, \"m\": {\"k\": 0.5}}\n  ]\n}\n");
}

TEST(Json, StringsAreEscapedAndInvalidUtf8NeverThrows) {
  Json j;
  j["quote\"key"] = std::string("a\\b\n\tc\x01", 7);
  j["bytes"] = std::string("\xff\xfe ok");
  const std::string text = JsonText(j);
  EXPECT_NE(text.find("\"quote\\\"key\": \"a\\\\b\\n\\tc\\u0001\""), std::string::npos) << text;
  const nlohmann::json back = ParseJsonText(text, "t.json");
  EXPECT_EQ(back["quote\"key"].get<std::string>(), std::string("a\\b\n\tc\x01", 7));
  EXPECT_EQ(back["bytes"].get<std::string>(), "\xEF\xBF\xBD\xEF\xBF\xBD ok");  // U+FFFD twice
}

// The streamed array is byte for byte JsonText of the whole object, for no, one and several
// elements, one-line and multi-line elements, a head with and without keys.
TEST(Json, ArrayStreamWritesWhatJsonTextWritesOfTheWholeObject) {
  for (const int inline_depth : {2, 3, INT_MAX}) {
    for (const std::size_t n : {0, 1, 3}) {
      for (const bool with_head : {false, true}) {
        Json head = Json::object();
        if (with_head) {
          head["sweep"] = "a \"b\"\n";
          head["nested"] = Json{{"x", 1.5}, {"y", Json::array({1, 2})}};
        }
        Json whole = head;
        whole["runs"] = Json::array();
        std::string streamed;
        JsonArrayStream stream(head, "runs", inline_depth, [&](const std::string& t) { streamed += t; });
        for (std::size_t i = 0; i < n; ++i) {
          const Json e{{"index", i}, {"value", 0.25 * static_cast<double>(i)}, {"m", Json{{"k", std::nan("")}}}};
          stream.Append(e);
          whole["runs"].push_back(e);
        }
        stream.Finish();
        EXPECT_EQ(streamed, JsonText(whole, inline_depth)) << "inline_depth " << inline_depth << ", " << n
                                                           << " elements, head " << with_head;
      }
    }
  }
}

TEST(Json, ParseErrorNamesTheSourceAndByte) {
  try {
    ParseJsonText("{\"a\": [1, 2", "metrics.json");
    FAIL() << "truncated JSON was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("metrics.json: not valid JSON (byte ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace adt::eval

#include "bench/yaml_fields.h"

#include <gtest/gtest.h>

#include <span>

namespace adt::bench {
namespace {

enum class Color { kRed, kGreen };
constexpr std::array<EnumName<Color>, 2> kColorNames = {{{Color::kRed, "red"}, {Color::kGreen, "green"}}};
std::span<const EnumName<Color>> EnumNames(Color) { return kColorNames; }

struct Point {
  double x_m = 0.0;
  double y_m = 0.0;
  template <class V>
  void VisitFields(V& v) {
    v("x_m", x_m, Field("m", "east"));
    v("y_m", y_m, Field("m", "north"));
  }
};

struct Inner {
  double sigma_m = 0.02;
  int count = 3;
  Color color = Color::kRed;
  template <class V>
  void VisitFields(V& v) {
    v("sigma_m", sigma_m, Field("m", "noise").Positive());
    v("count", count, Field("-", "how many").Range(1, 10));
    v("color", color, Field("", "colour"));
  }
};

struct Outer {
  std::string name = "demo";
  std::uint64_t seed = 7;
  bool enabled = true;
  double limit_deg = 45.0;
  std::array<double, 3> offset_m = {1.0, 2.0, 3.0};
  std::vector<double> gains = {0.5};
  Inner inner;
  std::vector<Point> points;
  template <class V>
  void VisitFields(V& v) {
    v("name", name, Field("", "name"));
    v("seed", seed, Field("", "seed"));
    v("enabled", enabled, Field("", "on/off"));
    v("limit_deg", limit_deg, Field("deg", "limit").Range(0, 90, true));
    v("offset_m", offset_m, Field("m", "offset"));
    v("gains", gains, Field("-", "gains"));
    v("inner", inner, Field("", "inner block"));
    v("points", points, Field("", "waypoints"));
  }
  bool IsValid(std::string* why) const {
    if (points.size() == 1) {
      *why = "points needs at least two entries";
      return false;
    }
    return true;
  }
};

Outer LoadText(const std::string& text) {
  YamlSource src{"test.yaml"};
  Outer o;
  LoadFields(ParseYamlText(text, src), o, src, "");
  return o;
}

std::string ErrorOf(const std::string& text) {
  try {
    LoadText(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlFields, AbsentKeysKeepDefaults) {
  const Outer o = LoadText("name: x\n");
  EXPECT_EQ(o.name, "x");
  EXPECT_EQ(o.inner.count, 3);
  EXPECT_DOUBLE_EQ(o.limit_deg, 45.0);
}

TEST(YamlFields, ReadsEveryType) {
  const Outer o = LoadText(
      "seed: 18446744073709551615\nenabled: false\nlimit_deg: 30.5\noffset_m: [4, 5, 6]\n"
      "gains: [1, 2]\ninner: {sigma_m: 0.1, count: 9, color: green}\n"
      "points:\n  - {x_m: 1, y_m: 2}\n  - {x_m: 3}\n");
  EXPECT_EQ(o.seed, 18446744073709551615ULL);
  EXPECT_FALSE(o.enabled);
  EXPECT_DOUBLE_EQ(o.limit_deg, 30.5);
  EXPECT_EQ(o.offset_m[2], 6.0);
  EXPECT_EQ(o.gains.size(), 2u);
  EXPECT_EQ(o.inner.color, Color::kGreen);
  ASSERT_EQ(o.points.size(), 2u);
  EXPECT_EQ(o.points[1].x_m, 3.0);
  EXPECT_EQ(o.points[1].y_m, 0.0);
}

TEST(YamlFields, UnknownKeySuggestsClosest) {
  EXPECT_EQ(ErrorOf("inner:\n  sigmaa_m: 1\n"),
            "test.yaml:2:3: inner.sigmaa_m: unknown key (did you mean 'sigma_m'?)");
}

TEST(YamlFields, ErrorsNameFileLineColumnAndKey) {
  EXPECT_EQ(ErrorOf("inner:\n  sigma_m: -1\n"), "test.yaml:2:12: inner.sigma_m: must be in > 0, got -1");
  EXPECT_EQ(ErrorOf("limit_deg: 90\n"), "test.yaml:1:12: limit_deg: must be in [0, 90), got 90");
  EXPECT_EQ(ErrorOf("limit_deg: abc\n"), "test.yaml:1:12: limit_deg: expected a number, got 'abc'");
  EXPECT_EQ(ErrorOf("limit_deg: .nan\n"), "test.yaml:1:12: limit_deg: expected a number, got '.nan'");
  EXPECT_EQ(ErrorOf("limit_deg: 1e999\n"), "test.yaml:1:12: limit_deg: must be a finite number, got '1e999'");
  EXPECT_EQ(ErrorOf("inner: {count: 2.5}\n"), "test.yaml:1:16: inner.count: expected an integer, got '2.5'");
  EXPECT_EQ(ErrorOf("inner: {color: gren}\n"),
            "test.yaml:1:16: inner.color: unknown value 'gren' (did you mean 'green'?); expected one of: red, green");
  EXPECT_EQ(ErrorOf("offset_m: [1, 2]\n"), "test.yaml:1:11: offset_m: expected a list of 3 numbers");
  EXPECT_EQ(ErrorOf("enabled: yes\n"), "test.yaml:1:10: enabled: expected true or false, got 'yes'");
  EXPECT_EQ(ErrorOf("points:\n  - {x_m: 1}\n"), "test.yaml:1:1: (document): points needs at least two entries");
  EXPECT_EQ(ErrorOf("name: a\nname: b\n"), "test.yaml:2:1: name: duplicate key");
  EXPECT_EQ(ErrorOf("inner: 3\n"), "test.yaml:1:8: inner: expected a map of keys");
  EXPECT_EQ(ErrorOf("limit_deg:\n"), "test.yaml:1:1: limit_deg: missing value");
  EXPECT_EQ(ErrorOf("[1, 2]\n"), "test.yaml:1:1: (document): expected a map of keys");
  EXPECT_EQ(ErrorOf("a: [1, 2\n").rfind("test.yaml:2:1: invalid YAML:", 0), 0u) << ErrorOf("a: [1, 2\n");
}

// yaml-cpp's parser yields empty documents forever on a token it cannot place at top level (',' or
// '?'); LoadAll on such a text filled memory. It must be one error at the token, at once.
TEST(YamlFields, StrayTopLevelTokenIsOneErrorNotEndlessDocuments) {
  EXPECT_EQ(ErrorOf(",eamlk"), "test.yaml:1:1: invalid YAML: this character cannot start a value here");
  EXPECT_EQ(ErrorOf("limit_deg: 1\n...\n,\n").rfind("test.yaml:3:1: (document): a second YAML document", 0), 0u)
      << ErrorOf("limit_deg: 1\n...\n,\n");
  EXPECT_EQ(ErrorOf("limit_deg: 1\n---\nname: b\n").rfind("test.yaml:3:1: (document): a second YAML document", 0), 0u)
      << ErrorOf("limit_deg: 1\n---\nname: b\n");
}

TEST(YamlFields, WrittenFieldsReloadToTheSameValues) {
  Outer o = LoadText("limit_deg: 0.1\ninner: {sigma_m: 0.30000000000000004}\npoints: [{x_m: 1}, {y_m: -2.5}]\n");
  o.name = "quote\" and \\ back";
  const std::string text = WriteFields(o);
  const Outer r = LoadText(text);
  EXPECT_EQ(r.name, o.name);
  EXPECT_EQ(r.limit_deg, 0.1);
  EXPECT_EQ(r.inner.sigma_m, 0.30000000000000004);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.points[1].y_m, -2.5);
  EXPECT_EQ(WriteFields(r), text);
}

TEST(YamlFields, SchemaListsEveryLeafWithDefaultAndRange) {
  const std::string md = SchemaMarkdown(Outer{}, "");
  EXPECT_NE(md.find("| `inner.sigma_m` | number | m | `0.02` | > 0 | noise |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `points[].x_m` | number | m | `0` |  | east |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `inner.color` | red \\| green |"), std::string::npos) << md;
}

// Malformed documents of every shape must give an InputError, never a crash or another exception.
TEST(YamlFields, MalformedDocumentsNeverCrash) {
  const std::vector<std::string> cases = {
      "", "\n", "---\n", "~", "null", "[]", "{}", "- a\n- b", ":", "::", "a: b: c", "{a: 1", "]", "\t x: 1",
      "inner: [1, 2]", "inner: {sigma_m: [1]}", "points: {x_m: 1}", "points: [1, 2]", "gains: 3", "gains: [a]",
      "offset_m: {a: 1}", "seed: -1", "seed: 1.5", "inner: {count: 99999999999}", "&a x: *a", "*b",
      "name: [1]", "!!binary abc: 1", "? [a, b]\n: 1", std::string(200, '['), std::string("\0x", 2),
      "limit_deg: 0x10", "limit_deg: 1_000", "limit_deg: ''", "limit_deg: +", "inner: {count: '3'}",
  };
  for (const auto& text : cases) {
    try {
      LoadText(text);
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("test.yaml", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "unexpected exception for '" << text << "': " << e.what();
    }
  }
}

}  // namespace
}  // namespace adt::bench

#include "core/fields.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace adt {
namespace {

TEST(Fields, EditDistance) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("abc", ""), 3);
  EXPECT_EQ(EditDistance("abc", "abc"), 0);
  EXPECT_EQ(EditDistance("flaw", "lawn"), 2);
  EXPECT_EQ(EditDistance("sigma_m", "sigma_mm"), 1);
  EXPECT_EQ(EditDistance("lawn", "flaw"), EditDistance("flaw", "lawn"));
}

TEST(Fields, ClosestMatchSuggestsTyposOnly) {
  const std::vector<std::string> keys = {"sigma_m", "tau_sec", "shared_fraction"};
  EXPECT_EQ(ClosestMatch("sigma_mm", keys), "sigma_m");
  EXPECT_EQ(ClosestMatch("tau_s", keys), "tau_sec");            // distance 2, allowed 2
  EXPECT_EQ(ClosestMatch("shared_fractoin", keys), "shared_fraction");  // distance 2
  EXPECT_EQ(ClosestMatch("shared_frac", keys), "");  // distance 4 > allowed max(2, 11 / 3) = 3
  EXPECT_EQ(ClosestMatch("velocity", keys), "");
  EXPECT_EQ(ClosestMatch("x", {}), "");
}

TEST(Fields, RangeText) {
  EXPECT_EQ(Field("deg", "").Range(0, 90, true).RangeText(), "[0, 90)");
  EXPECT_EQ(Field("deg", "").Range(-1, 1).RangeText(), "[-1, 1]");
  EXPECT_EQ(Field("m", "").Positive().RangeText(), "> 0");
  EXPECT_EQ(Field("m", "").NonNegative().RangeText(), ">= 0");
  EXPECT_EQ(Field("m", "").Max(5).RangeText(), "<= 5");
  EXPECT_EQ(Field("m", "").Max(5, true).RangeText(), "< 5");
  EXPECT_EQ(Field("m", "").Min(0.5, true).Max(2.5, true).RangeText(), "(0.5, 2.5)");
  EXPECT_EQ(Field("m", "").RangeText(), "");
}

TEST(Fields, InRangeHonoursExclusiveBounds) {
  const FieldInfo f = Field("deg", "").Range(0, 90, true);
  EXPECT_TRUE(f.InRange(0.0));
  EXPECT_TRUE(f.InRange(89.999));
  EXPECT_FALSE(f.InRange(90.0));
  EXPECT_FALSE(f.InRange(-1e-9));
  EXPECT_FALSE(Field("m", "").Positive().InRange(0.0));
  EXPECT_FALSE(Field("m", "").InRange(std::nan("")));
}

enum class Color { kRed, kGreen };
std::span<const EnumName<Color>> EnumNames(Color) {
  static constexpr std::array<EnumName<Color>, 2> kNames = {{{Color::kRed, "red"}, {Color::kGreen, "green"}}};
  return kNames;
}

struct Options {
  double a_m = 1.0;
  int n = 2;
  template <class V>
  void VisitFields(V& v) {
    v("a_m", a_m, Field("m", "a length"));
    v("n", n, Field("-", "a count"));
  }
  bool IsValid(std::string* why) const { return true; }
};
struct Plain {};

TEST(Fields, EnumNamesAndTraits) {
  EXPECT_EQ(EnumToString(Color::kGreen), "green");
  Color c = Color::kRed;
  EXPECT_TRUE(EnumFromString("green", &c));
  EXPECT_EQ(c, Color::kGreen);
  EXPECT_FALSE(EnumFromString("blue", &c));
  EXPECT_TRUE(HasVisitFields<Options>::value);
  EXPECT_FALSE(HasVisitFields<Plain>::value);
  EXPECT_TRUE(HasIsValid<Options>::value);
  EXPECT_FALSE(HasIsValid<Plain>::value);
  EXPECT_TRUE(IsStdVector<std::vector<double>>::value);
  EXPECT_TRUE((IsStdArray<std::array<double, 3>>::value));
  std::vector<std::string> keys;
  Options o;
  auto collect = [&keys](std::string_view key, auto&, const FieldInfo&) { keys.emplace_back(key); };
  o.VisitFields(collect);
  EXPECT_EQ(keys, (std::vector<std::string>{"a_m", "n"}));
}

}  // namespace
}  // namespace adt

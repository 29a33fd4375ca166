// Field reflection for options structs: one list of fields per struct serves the YAML loader,
// the resolved-scenario writer, the schema documentation and the range checks, so a key, its
// unit, its default and its limits are written down exactly once.
//
// Usage: an options struct lists its fields in a member template
//
//   struct ArticulationOptions {
//     double limit_deg = 45.0;
//     double max_rate_deg_per_sec = 20.0;
//     template <class V> void VisitFields(V& v) {
//       v("limit_deg", limit_deg, Field("deg", "hinge stop, both directions").Range(0, 90, true));
//       v("max_rate_deg_per_sec", max_rate_deg_per_sec, Field("deg/s", "steering rate").Positive());
//     }
//     bool IsValid(std::string* why) const;  // optional: cross-field checks, called after loading
//   };
//
// Supported field types: double, int, std::uint64_t, bool, std::string, enums (with an ADL-found
// `EnumNames(E)` returning a span of EnumName<E>), std::array<double, N>, std::vector<double>,
// nested structs with VisitFields, and std::vector of such structs. A visitor is any callable
// `v(std::string_view key, T& field, const FieldInfo& info)`.
#pragma once

#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace adt {

struct FieldInfo {
  std::string_view unit;  // "m", "s", "deg", "-" for dimensionless, "" for non-numeric
  std::string_view doc;   // one line: what the field means and, where useful, the default's source
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  constexpr FieldInfo Positive() const { return Min(0.0, true); }
  constexpr FieldInfo NonNegative() const { return Min(0.0, false); }
  constexpr FieldInfo Min(double lo, bool exclusive = false) const {
    FieldInfo f = *this;
    f.min = lo;
    f.min_exclusive = exclusive;
    return f;
  }
  constexpr FieldInfo Max(double hi, bool exclusive = false) const {
    FieldInfo f = *this;
    f.max = hi;
    f.max_exclusive = exclusive;
    return f;
  }
  // [lo, hi], or [lo, hi) when hi_exclusive.
  constexpr FieldInfo Range(double lo, double hi, bool hi_exclusive = false) const {
    return Min(lo).Max(hi, hi_exclusive);
  }
  constexpr FieldInfo Fraction() const { return Range(0.0, 1.0); }

  bool InRange(double x) const {
    if (min_exclusive ? !(x > min) : !(x >= min)) return false;
    if (max_exclusive ? !(x < max) : !(x <= max)) return false;
    return true;
  }
  // "(0, 90)" style description of the allowed range, empty if unbounded.
  std::string RangeText() const;
};

constexpr FieldInfo Field(std::string_view unit, std::string_view doc) { return FieldInfo{unit, doc}; }

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

// Name of an enum value through its EnumNames table ("?" if missing).
template <class E>
std::string_view EnumToString(E value) {
  for (const auto& entry : EnumNames(E{})) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

template <class E>
bool EnumFromString(std::string_view name, E* value) {
  for (const auto& entry : EnumNames(E{})) {
    if (entry.name == name) {
      *value = entry.value;
      return true;
    }
  }
  return false;
}

template <class T, class = void>
struct HasVisitFields : std::false_type {};
struct NullFieldVisitor {
  template <class U>
  void operator()(std::string_view, U&, const FieldInfo&) {}
};
template <class T>
struct HasVisitFields<T, std::void_t<decltype(std::declval<T&>().VisitFields(std::declval<NullFieldVisitor&>()))>>
    : std::true_type {};

template <class T, class = void>
struct HasIsValid : std::false_type {};
template <class T>
struct HasIsValid<T, std::void_t<decltype(std::declval<const T&>().IsValid(std::declval<std::string*>()))>>
    : std::true_type {};

template <class T>
struct IsStdVector : std::false_type {};
template <class T, class A>
struct IsStdVector<std::vector<T, A>> : std::true_type {};

template <class T>
struct IsStdArray : std::false_type {};
template <class T, std::size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};

// Levenshtein distance, for "did you mean" suggestions.
int EditDistance(std::string_view a, std::string_view b);
// The candidate closest to `key` if it is plausibly a typo of it, else empty.
std::string ClosestMatch(std::string_view key, const std::vector<std::string>& candidates);

}  // namespace adt

#include "sim/gnss/gnss_options.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "core/types.h"

namespace adt {

std::span<const EnumName<FaultKind>> EnumNames(FaultKind) {
  // Canonical names come from core (one table); the aliases keep older scenario files readable.
  constexpr int kCount = static_cast<int>(FaultKind::kLatency) + 1;
  static const auto names = [] {
    std::array<EnumName<FaultKind>, kCount + 4> n{};
    for (int k = 0; k < kCount; ++k) n[k] = {static_cast<FaultKind>(k), ToString(static_cast<FaultKind>(k))};
    n[kCount + 0] = {FaultKind::kClasWrongFix, "wrong_fix_clas"};
    n[kCount + 1] = {FaultKind::kPairWrongFix, "wrong_fix_baseline"};
    n[kCount + 2] = {FaultKind::kDropout, "dropout_antenna"};
    n[kCount + 3] = {FaultKind::kDropout, "dropout_pair"};
    return n;
  }();
  return names;
}

}  // namespace adt

namespace adt::gnss {

namespace {
constexpr std::array<EnumName<Environment>, 4> kEnvironmentNames = {{
    {Environment::kCustom, "custom"},
    {Environment::kOpenSky, "open_sky"},
    {Environment::kSuburban, "suburban"},
    {Environment::kMountain, "mountain"},
}};
bool Fail(std::string* why, std::string text) {
  if (why != nullptr) *why = std::move(text);
  return false;
}

// Checks every numeric field against its FieldInfo range (also rejects NaN), recursively, so
// options built in code get the same checks as options loaded from YAML.
struct RangeCheck {
  std::string prefix;
  std::string* why;
  bool ok = true;

  template <class U>
  void operator()(std::string_view key, U& field, const FieldInfo& info) {
    if (!ok) return;
    const std::string path = prefix + "." + std::string(key);
    if constexpr (std::is_same_v<U, double> || std::is_same_v<U, int>) {
      const double x = static_cast<double>(field);
      if (!info.InRange(x)) {
        std::ostringstream os;
        os << path << ": must be " << (info.RangeText().empty() ? "a number" : info.RangeText()) << ", got " << x;
        ok = Fail(why, os.str());
      }
    } else if constexpr (HasVisitFields<U>::value) {
      RangeCheck sub{path, why};
      field.VisitFields(sub);
      ok = sub.ok;
    } else if constexpr (IsStdVector<U>::value) {
      if constexpr (HasVisitFields<typename U::value_type>::value) {
        for (std::size_t i = 0; i < field.size() && ok; ++i) {
          RangeCheck sub{path + "[" + std::to_string(i) + "]", why};
          field[i].VisitFields(sub);
          ok = sub.ok;
        }
      }
    }
  }
};
}  // namespace

std::span<const EnumName<Environment>> EnumNames(Environment) { return kEnvironmentNames; }

EnvironmentParams ResolveEnvironment(const ClasOptions& clas) {
  // Long-run CLAS fix rates with these (measured, gnss_calibration_test): open sky 97%,
  // suburban 69%, mountain 50%; FACTS.md: >= 80% open sky, >= 50% suburban, <= 40% semi-urban.
  switch (clas.environment) {
    case Environment::kOpenSky:
      return {0.0, 3.0, 4.0, 30.0};
    case Environment::kSuburban:
      return {20.0, 3.0, 30.0, 45.0};
    case Environment::kMountain:
      return {30.0, 5.0, 60.0, 60.0};
    case Environment::kCustom:
      break;
  }
  return {clas.blockage_rate_per_hour, clas.blockage_mean_sec, clas.status.float_episode_rate_per_hour,
          clas.status.float_episode_mean_sec};
}

int ParseAntennaTarget(const std::string& target) {
  if (target.size() == 1 && target[0] >= '1' && target[0] <= '4') return target[0] - '1';
  return -1;
}

bool IsSchedulableKind(FaultKind kind) {
  return kind != FaultKind::kNone && kind != FaultKind::kClasRefixBias &&
         static_cast<int>(kind) <= static_cast<int>(FaultKind::kLatency);
}

int ParsePairTarget(const std::string& target) {
  if (target.size() != 3 || target[1] != '-') return -1;
  const int a = ParseAntennaTarget(target.substr(0, 1));
  const int b = ParseAntennaTarget(target.substr(2, 1));
  if (a < 0 || b < 0) return -1;
  return PairIndex(a, b);
}

bool GnssOptions::IsValid(std::string* why) const {
  GnssOptions copy = *this;  // VisitFields is non-const by convention
  RangeCheck ranges{"gnss", why};
  copy.VisitFields(ranges);
  if (!ranges.ok) return false;
  for (std::size_t i = 0; i < clas.multipath_scale.size(); ++i) {
    if (!(clas.multipath_scale[i] >= 0.0)) {
      return Fail(why, "gnss.clas.multipath_scale[" + std::to_string(i) + "]: must be >= 0");
    }
  }
  for (double w : faults.wrong_fix_wavelengths_m) {
    if (!(w > 0.0)) return Fail(why, "gnss.faults.wrong_fix_wavelengths_m: every wavelength must be > 0");
  }
  if (faults.wrong_fix_wavelengths_m.empty() &&
      (faults.clas_wrong_fix_probability > 0 || faults.mb_wrong_fix_probability > 0 ||
       faults.burst_wrong_fix_probability > 0)) {
    return Fail(why, "gnss.faults.wrong_fix_wavelengths_m: needs at least one wavelength for random wrong fixes");
  }
  const double e_over_h = std::sqrt(2.0 / (1.0 + moving_base.fixed_north_east_ratio * moving_base.fixed_north_east_ratio));
  const double smallest_fixed_sigma_m =
      std::min({moving_base.fixed_sigma_h_m * e_over_h,
                moving_base.fixed_sigma_h_m * e_over_h * moving_base.fixed_north_east_ratio, moving_base.fixed_sigma_v_m});
  if (moving_base.pair_sigma_m > smallest_fixed_sigma_m) {
    return Fail(why, "gnss.moving_base.pair_sigma_m: must not exceed the smallest per-axis fixed sigma (" +
                         std::to_string(smallest_fixed_sigma_m) + " m), it is a part of it");
  }
  if (faults.stale_base_age_max_sec < faults.stale_base_age_min_sec) {
    return Fail(why, "gnss.faults.stale_base_age_max_sec: must be >= stale_base_age_min_sec");
  }
  if (faults.geometry_offset_max_m < faults.geometry_offset_min_m) {
    return Fail(why, "gnss.faults.geometry_offset_max_m: must be >= geometry_offset_min_m");
  }
  for (std::size_t k = 0; k < faults.scheduled.size(); ++k) {
    const ScheduledFault& f = faults.scheduled[k];
    const std::string key = "gnss.faults.scheduled[" + std::to_string(k) + "]";
    if (!IsSchedulableKind(f.kind)) {
      return Fail(why, key + ".kind: '" + std::string(ToString(f.kind)) + "' cannot be scheduled");
    }
    switch (f.kind) {
      case FaultKind::kClasWrongFix:
      case FaultKind::kAntennaWrongFix:
      case FaultKind::kAntennaSlip:
      case FaultKind::kStuck:
      case FaultKind::kLatency:
        if (ParseAntennaTarget(f.target) < 0) {
          return Fail(why, key + ".target: expected an antenna \"1\"..\"4\", got \"" + f.target + "\"");
        }
        break;
      case FaultKind::kStaleBase:
        if (ParseAntennaTarget(f.target) < 0 || ParseAntennaTarget(f.target) == kNumAntennas - 1) {
          return Fail(why, key + ".target: expected a base antenna \"1\"..\"3\" (antenna 4 is no pair's base), got \"" +
                               f.target + "\"");
        }
        break;
      case FaultKind::kPairWrongFix:
        if (ParsePairTarget(f.target) < 0) {
          return Fail(why, key + ".target: expected a pair like \"1-2\", got \"" + f.target + "\"");
        }
        break;
      case FaultKind::kDropout:
        if (f.target != "all" && ParseAntennaTarget(f.target) < 0 && ParsePairTarget(f.target) < 0) {
          return Fail(why, key + ".target: expected an antenna \"1\"..\"4\", a pair like \"1-2\" or \"all\", got \"" +
                               f.target + "\"");
        }
        break;
      default:
        break;
    }
    const bool integer = f.kind == FaultKind::kClasWrongFix || f.kind == FaultKind::kPairWrongFix ||
                         f.kind == FaultKind::kAntennaWrongFix || f.kind == FaultKind::kAntennaSlip;
    if (integer && f.cycles == 0) {
      return Fail(why, key + ".cycles: a wrong fix needs a non-zero whole number of cycles");
    }
  }
  return true;
}

}  // namespace adt::gnss

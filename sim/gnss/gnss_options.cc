#include "sim/gnss/gnss_options.h"

#include <cmath>
#include <sstream>
#include <type_traits>

#include "core/types.h"

namespace adt::gnss {

namespace {
constexpr std::array<EnumName<Environment>, 4> kEnvironmentNames = {{
    {Environment::kCustom, "custom"},
    {Environment::kOpenSky, "open_sky"},
    {Environment::kSuburban, "suburban"},
    {Environment::kMountain, "mountain"},
}};
constexpr std::array<EnumName<FaultKind>, 8> kFaultNames = {{
    {FaultKind::kWrongFixClas, "wrong_fix_clas"},
    {FaultKind::kWrongFixBaseline, "wrong_fix_baseline"},
    {FaultKind::kClasJumpCommon, "clas_jump_common"},
    {FaultKind::kDropoutAntenna, "dropout_antenna"},
    {FaultKind::kDropoutAll, "dropout_all"},
    {FaultKind::kDropoutPair, "dropout_pair"},
    {FaultKind::kStuck, "stuck"},
    {FaultKind::kLatency, "latency"},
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
std::span<const EnumName<FaultKind>> EnumNames(FaultKind) { return kFaultNames; }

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
  for (std::size_t k = 0; k < faults.scheduled.size(); ++k) {
    const ScheduledFault& f = faults.scheduled[k];
    const std::string key = "gnss.faults.scheduled[" + std::to_string(k) + "]";
    switch (f.kind) {
      case FaultKind::kWrongFixClas:
      case FaultKind::kDropoutAntenna:
      case FaultKind::kStuck:
      case FaultKind::kLatency:
        if (ParseAntennaTarget(f.target) < 0) {
          return Fail(why, key + ".target: expected an antenna \"1\"..\"4\", got \"" + f.target + "\"");
        }
        break;
      case FaultKind::kWrongFixBaseline:
      case FaultKind::kDropoutPair:
        if (ParsePairTarget(f.target) < 0) {
          return Fail(why, key + ".target: expected a pair like \"1-2\", got \"" + f.target + "\"");
        }
        break;
      case FaultKind::kClasJumpCommon:
      case FaultKind::kDropoutAll:
        break;
    }
    if ((f.kind == FaultKind::kWrongFixClas || f.kind == FaultKind::kWrongFixBaseline) && f.cycles == 0) {
      return Fail(why, key + ".cycles: a wrong fix needs a non-zero whole number of cycles");
    }
  }
  return true;
}

}  // namespace adt::gnss

#include "sim/truck/truck_options.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <type_traits>

namespace adt::sim {
namespace {

constexpr std::array<EnumName<Stepper>, 2> kStepperNames = {{
    {Stepper::kWorldStep, "world_step"},
    {Stepper::kQuickStep, "quick_step"},
}};
constexpr std::array<EnumName<TerrainKind>, 3> kTerrainNames = {{
    {TerrainKind::kFlat, "flat"},
    {TerrainKind::kSlope, "slope"},
    {TerrainKind::kHeightfield, "heightfield"},
}};
constexpr std::array<EnumName<RoughnessClass>, 6> kRoughnessNames = {{
    {RoughnessClass::kNone, "none"},
    {RoughnessClass::kA, "A"},
    {RoughnessClass::kB, "B"},
    {RoughnessClass::kC, "C"},
    {RoughnessClass::kD, "D"},
    {RoughnessClass::kE, "E"},
}};
constexpr std::array<EnumName<RouteKind>, 5> kRouteNames = {{
    {RouteKind::kStatic, "static"},
    {RouteKind::kFigure8, "figure8"},
    {RouteKind::kCircle, "circle"},
    {RouteKind::kStraight, "straight"},
    {RouteKind::kWaypoints, "waypoints"},
}};

// Checks every numeric field against its FieldInfo range (and finiteness), recursing into
// nested structs; stops at the first violation and records "path.key: must be ..., got ...".
class RangeChecker {
 public:
  explicit RangeChecker(std::string prefix) : prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(std::string_view key, T& field, const FieldInfo& info) {
    if (!error_.empty()) return;
    const std::string path = prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>) {
      Check(path, static_cast<double>(field), info);
    } else if constexpr (IsStdArray<T>::value) {
      for (std::size_t i = 0; i < field.size(); ++i) Check(path + "[" + std::to_string(i) + "]", field[i], info);
    } else if constexpr (IsStdVector<T>::value) {
      if constexpr (HasVisitFields<typename T::value_type>::value) {
        for (std::size_t i = 0; i < field.size() && error_.empty(); ++i) {
          RangeChecker inner(path + "[" + std::to_string(i) + "]");
          field[i].VisitFields(inner);
          error_ = inner.error_;
        }
      }
    } else if constexpr (HasVisitFields<T>::value) {
      RangeChecker inner(path);
      field.VisitFields(inner);
      error_ = inner.error_;
      if (error_.empty()) {
        if constexpr (HasIsValid<T>::value) {
          std::string why;
          if (!field.IsValid(&why)) error_ = path + ": " + why;
        }
      }
    }
  }

  const std::string& error() const { return error_; }

 private:
  void Check(const std::string& path, double x, const FieldInfo& info) {
    if (!error_.empty()) return;
    std::ostringstream os;
    if (!std::isfinite(x)) {
      os << path << ": must be finite, got " << x;
      error_ = os.str();
    } else if (!info.InRange(x)) {
      os << path << ": must be in " << info.RangeText() << ", got " << x;
      error_ = os.str();
    }
  }

  std::string prefix_;
  std::string error_;
};

template <class T>
bool CheckRanges(const T& options, std::string* why) {
  RangeChecker checker("");
  const_cast<T&>(options).VisitFields(checker);  // the checker only reads
  if (!checker.error().empty()) {
    if (why) *why = checker.error();
    return false;
  }
  return true;
}

bool Fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

}  // namespace

std::span<const EnumName<Stepper>> EnumNames(Stepper) { return kStepperNames; }
std::span<const EnumName<TerrainKind>> EnumNames(TerrainKind) { return kTerrainNames; }
std::span<const EnumName<RouteKind>> EnumNames(RouteKind) { return kRouteNames; }
std::span<const EnumName<RoughnessClass>> EnumNames(RoughnessClass) { return kRoughnessNames; }

bool TruckOptions::IsValid(std::string* why) const {
  if (!CheckRanges(*this, why)) return false;
  if (geometry.bogie_spacing_m >= 2.0 * geometry.l_r_m) {
    return Fail(why, "geometry.bogie_spacing_m: must be < 2 * geometry.l_r_m (both rear axles behind the joint)");
  }
  if (cab.enabled) {
    if (cab.mass_kg >= 0.5 * mass.front_mass_kg) {
      return Fail(why, "cab.mass_kg: must be below half of mass.front_mass_kg (the cab is part of the front section)");
    }
    // The cab sits on the front frame: its mount centre within the front section's outline.
    const auto& p = cab.p_JM_F_m;
    const double front_end_m = geometry.l_f_m + 2.0 * geometry.wheel_radius_m;
    if (p[0] < 0.0 || p[0] > front_end_m || std::abs(p[1]) > 0.5 * geometry.track_m || p[2] < -geometry.joint_height_m ||
        p[2] > 4.0) {
      return Fail(why, "cab.p_JM_F_m: the mount centre must lie on the front section: x in [0, l_f_m + 2 wheel radii], "
                       "|y| <= track_m / 2, z in [-joint_height_m, 4] m");
    }
    // The mounts are explicit spring-dampers: keep omega * step and c * step / m well inside the
    // stable and accurate range of the step (<= 0.5).
    const double h = physics.step_sec;
    const double m = cab.mass_kg;
    const auto& b = cab.box_m;
    const double inertia_min = m / 12.0 * std::min({b[1] * b[1] + b[2] * b[2], b[0] * b[0] + b[2] * b[2], b[0] * b[0] + b[1] * b[1]});
    for (int a = 0; a < 3; ++a) {
      const std::string i = "[" + std::to_string(a) + "]";
      if (std::sqrt(cab.stiffness_n_per_m[a] / m) * h > 0.5) {
        return Fail(why, "cab.stiffness_n_per_m" + i + ": too stiff for cab.mass_kg and physics.step_sec "
                         "(sqrt(k / m) * step must be <= 0.5)");
      }
      if (cab.damping_n_s_per_m[a] * h / m > 0.5) {
        return Fail(why, "cab.damping_n_s_per_m" + i + ": too high for cab.mass_kg and physics.step_sec "
                         "(c * step / m must be <= 0.5)");
      }
    }
    for (int a = 0; a < 3; ++a) {
      const std::string i = "[" + std::to_string(a) + "]";
      // About x and y the horizontal mount springs act with the lever com_height_m on the cab's
      // rotation about its centre of mass (k h^2, c h^2).
      const double h2 = a < 2 ? cab.com_height_m * cab.com_height_m : 0.0;
      const double k_rot = cab.rotational_stiffness_nm_per_rad[a] + h2 * std::max(cab.stiffness_n_per_m[0], cab.stiffness_n_per_m[1]);
      const double c_rot = cab.rotational_damping_nm_s_per_rad[a] + h2 * std::max(cab.damping_n_s_per_m[0], cab.damping_n_s_per_m[1]);
      if (std::sqrt(k_rot / inertia_min) * h > 0.5) {
        return Fail(why, "cab.rotational_stiffness_nm_per_rad" + i + ": too stiff for the cab's inertia (cab.box_m, "
                         "cab.mass_kg) and physics.step_sec (sqrt((k + k_horizontal com_height^2) / I) * step must be "
                         "<= 0.5)");
      }
      if (c_rot * h / inertia_min > 0.5) {
        return Fail(why, "cab.rotational_damping_nm_s_per_rad" + i + ": too high for the cab's inertia (cab.box_m, "
                         "cab.mass_kg) and physics.step_sec ((c + c_horizontal com_height^2) * step / I must be <= 0.5)");
      }
    }
    // The cab must not topple on its mounts: roll and pitch stiffness above the weight's moment.
    const double gravity_moment = m * physics.gravity_mps2 * cab.com_height_m;
    for (int a = 0; a < 2; ++a) {
      if (cab.rotational_stiffness_nm_per_rad[a] <= 2.0 * gravity_moment) {
        return Fail(why, "cab.rotational_stiffness_nm_per_rad[" + std::to_string(a) + "]: must exceed twice the cab's "
                         "weight moment mass_kg * g * com_height_m");
      }
    }
  }
  if (physics.settle_sec > 0.0 && physics.settle_sec < physics.step_sec) {
    return Fail(why, "physics.settle_sec: must be 0 or at least one physics.step_sec");
  }
  return true;
}

bool TerrainOptions::IsValid(std::string* why) const {
  if (!CheckRanges(*this, why)) return false;
  if (kind == TerrainKind::kHeightfield) {
    // Keep the steepest slope of the heightfield drivable (< ~30%).
    const double max_grade = 2.0 * 3.14159265358979 * heightfield_amplitude_m / heightfield_wavelength_m;
    if (max_grade > 0.3) {
      return Fail(why, "heightfield_amplitude_m: steepest grade 2*pi*A/L must be <= 0.3 (lower the amplitude or "
                       "raise heightfield_wavelength_m)");
    }
  }
  if (iso8608_class != RoughnessClass::kNone) {
    const int n = iso8608_grid_points;
    if ((n & (n - 1)) != 0) return Fail(why, "iso8608_grid_points: must be a power of two, got " + std::to_string(n));
    // Four nodes per shortest wavelength keep the bicubic interpolation within a few percent.
    if (iso8608_max_cycles_per_m > 0.25 / iso8608_grid_spacing_m) {
      return Fail(why, "iso8608_max_cycles_per_m: must be <= 0.25 / iso8608_grid_spacing_m (four nodes per "
                       "shortest wavelength)");
    }
    if (iso8608_min_cycles_per_m >= iso8608_max_cycles_per_m) {
      return Fail(why, "iso8608_min_cycles_per_m: must be below iso8608_max_cycles_per_m");
    }
    // The lowest band edge needs a few grid harmonics below it (harmonics are 1 / period apart).
    if (iso8608_min_cycles_per_m < 2.0 / iso8608_period_m()) {
      return Fail(why, "iso8608_min_cycles_per_m: must be >= 2 / (iso8608_grid_points * iso8608_grid_spacing_m) "
                       "(the grid's period bounds the longest wavelength)");
    }
  }
  return true;
}

bool RouteOptions::IsValid(std::string* why) const {
  if (!CheckRanges(*this, why)) return false;
  if (kind == RouteKind::kWaypoints) {
    if (waypoints.size() < 2) return Fail(why, "waypoints: kind waypoints needs at least 2 waypoints");
    double length_m = 0.0;
    for (std::size_t i = 1; i < waypoints.size(); ++i) {
      const double d = std::hypot(waypoints[i].x_m - waypoints[i - 1].x_m, waypoints[i].y_m - waypoints[i - 1].y_m);
      if (d < 0.1) {
        return Fail(why, "waypoints[" + std::to_string(i) + "]: closer than 0.1 m to the previous waypoint");
      }
      length_m += d;
    }
    // The path is sampled every 0.1 m: bound its memory like the generated routes'.
    if (length_m > 100000.0) return Fail(why, "waypoints: the route is longer than 100 km");
  }
  return true;
}

}  // namespace adt::sim

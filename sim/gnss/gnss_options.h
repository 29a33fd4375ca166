// Options of the solution-level GNSS emulator: QZSS CLAS per antenna, moving-base RTK for the six
// antenna pairs, reference-station RTK per antenna, and the faults injected for robustness
// studies. Plain structs with in-class defaults; every field is listed once in VisitFields (key,
// unit, doc with the default's source, range) so YAML loading, schema docs and IsValid share it.
//
// Error model (per axis, E/N use the horizontal values, U the vertical ones):
//   CLAS error of antenna i = k_c(speed) common GM + independent GM_i + white_i
//                             + status error (float / single GM_i) + faults + datum offset,
//   with var(common) = shared_fraction * correlated_sigma^2 (static) and
//        var(independent) = (1 - shared_fraction) * correlated_sigma^2 * (multipath_scale[i]^2
//                           + k_i(speed)^2 - 1), separate factors for H and V; white never grows.
//   Moving-base baseline error of pair (a, b) = e_b - e_a (one error per antenna, so those parts
//   close the triangles) + per-pair white noise (so correct baselines do not close exactly)
//   + per-pair float error while float + fault offsets (see sim/gnss/fault_model.h).
//   Reference RTK error = common GM (shared part + ppm of the distance to the base)
//                         + per-antenna GM + white.
// Gauss-Markov (GM) processes use the exact discretisation, so statistics do not depend on the
// epoch rate.
//
// Usage:
//   adt::gnss::GnssOptions gnss;                    // calibrated defaults, open sky
//   gnss.clas.environment = adt::gnss::Environment::kSuburban;
//   gnss.faults.scheduled.push_back({.kind = adt::FaultKind::kPairWrongFix,
//                                    .target = "1-2", .start_sec = 100, .duration_sec = 20});
//   std::string why;
//   if (!gnss.IsValid(&why)) throw adt::InputError(why);
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/fields.h"
#include "core/types.h"

namespace adt {
// YAML names of the core fault kinds (core ToString names, then the older scheduled-fault names
// as aliases: wrong_fix_clas, wrong_fix_baseline, dropout_antenna, dropout_pair). Found by ADL
// from the field reflection of ScheduledFault::kind.
std::span<const EnumName<FaultKind>> EnumNames(FaultKind);
}  // namespace adt

namespace adt::gnss {

// Sky-visibility preset: random blockages (all antennas) and CLAS float episodes.
enum class Environment : std::uint8_t { kCustom = 0, kOpenSky = 1, kSuburban = 2, kMountain = 3 };
std::span<const EnumName<Environment>> EnumNames(Environment);

// Status state machine of one receiver solution (CLAS per antenna, RTK per antenna, moving base
// per pair). After start: `acquire_single_sec` of single (absolute solutions only), then float
// until the first fix at TTFF = ttff_min_sec + Exponential(ttff_mean_extra_sec). While fixed,
// float episodes arrive as a Poisson process. After a loss of sky of duration d the solution is
// re-fixed after mean(d) * (1 + refix_spread_fraction * U(-1, 1)), mean(d) = refix_short_outage_sec
// if d <= long_outage_threshold_sec else refix_long_outage_sec.
struct FixStateOptions {
  double acquire_single_sec = 5.0;
  double ttff_min_sec = 15.0;
  double ttff_mean_extra_sec = 12.0;
  double float_episode_rate_per_hour = 4.0;
  double float_episode_mean_sec = 30.0;
  double refix_short_outage_sec = 13.0;
  double refix_long_outage_sec = 37.0;
  double long_outage_threshold_sec = 10.0;
  double refix_spread_fraction = 0.5;

  template <class V>
  void VisitFields(V& v) {
    v("acquire_single_sec", acquire_single_sec,
      Field("s", "single (standalone) solution after start / reacquisition before float (assumption)").NonNegative());
    v("ttff_min_sec", ttff_min_sec, Field("s", "minimum time to first fix after start").NonNegative());
    v("ttff_mean_extra_sec", ttff_mean_extra_sec,
      Field("s", "mean of the exponential part of TTFF; CLAS defaults give p95 = 15 + 12 ln 20 = 51 s <= 60 s (CLAS spec)")
          .NonNegative());
    v("float_episode_rate_per_hour", float_episode_rate_per_hour,
      Field("1/h", "random float episodes while fixed (CLAS: used only with environment custom)").NonNegative());
    v("float_episode_mean_sec", float_episode_mean_sec,
      Field("s", "mean duration of a float episode, exponential (CLAS: environment custom only)").Positive());
    v("refix_short_outage_sec", refix_short_outage_sec,
      Field("s", "mean re-fix time after a short loss of sky (CLAS 13 s after a bridge, RTK 3 s; FACTS.md)").NonNegative());
    v("refix_long_outage_sec", refix_long_outage_sec,
      Field("s", "mean re-fix time after a long loss of sky (CLAS 37 s after a tunnel, RTK 7 s; FACTS.md)").NonNegative());
    v("long_outage_threshold_sec", long_outage_threshold_sec,
      Field("s", "outages longer than this count as long (tunnel) (assumption)").NonNegative());
    v("refix_spread_fraction", refix_spread_fraction,
      Field("-", "re-fix time is uniform in mean * [1 - f, 1 + f]").Range(0.0, 1.0));
  }
};

struct ClasOptions {
  // Calibration (per axis; H = E and N each, split by north_east_ratio). Static totals 2.45 cm H /
  // 6.1 cm V reproduce the CLAS spec static 95% H 6 cm (radial = 2.448 sigma) / V 12 cm (1.96
  // sigma). The per-antenna part (independent + white, 4 mm H) reproduces the paper's CLAS-only
  // static heading std 0.112 deg over the 2.8 m baseline (sqrt(2) * 4 mm / 2.8 m = 0.115 deg),
  // hence the high shared fraction. Moving: the correlated parts grow, the white noise does not
  // (receiver noise does not depend on speed): the independent part by 9.35 H (paper CLAS-only
  // moving heading RMS 0.936 deg -> 3.2 cm per antenna) and the common part by 1.55, so the totals
  // double (spec moving 12/24 cm; the vertical independent growth is 8.8 for the spec's 24 cm).
  // The paper's scenarios set their own factors (scenarios/README.md, "Calibration").
  // The common tau of 2 min makes a 5-minute std ~0.7 sigma (paper static E 1.8 / N 2.3 cm).
  double correlated_sigma_h_m = 0.02442;
  double correlated_sigma_v_m = 0.06107;
  double shared_fraction = 0.98;
  double common_tau_h_sec = 120.0;
  double common_tau_v_sec = 120.0;
  double independent_tau_sec = 30.0;
  std::array<double, 4> multipath_scale = {1.0, 1.0, 1.0, 1.0};
  double white_sigma_h_m = 0.002;
  double white_sigma_v_m = 0.004;
  double north_east_ratio = 1.0;
  // Moving antennas: the common sigma grows by k_c = 1 + (moving_common_factor_* - 1) m and the
  // independent variance becomes sigma_ind^2 (multipath_scale_i^2 + k_i^2 - 1) with
  // k_i = 1 + (moving_independent_factor_* - 1) m, m = min(speed / moving_speed_mps, 1): the
  // growth is the same for every antenna (multipath_scale is the site multipath of a standing
  // truck), and the white noise does not grow.
  double moving_common_factor_h = 1.55;
  double moving_common_factor_v = 1.55;
  double moving_independent_factor_h = 9.35;
  double moving_independent_factor_v = 8.8;
  double moving_speed_mps = 1.0;
  // Status-dependent errors (per antenna GM) and the reported covariance.
  double float_sigma_h_m = 0.20;
  double float_sigma_v_m = 0.40;
  double float_tau_sec = 20.0;
  double single_sigma_h_m = 1.0;
  double single_sigma_v_m = 2.0;
  double single_tau_sec = 60.0;
  double reported_cov_scale_fix = 1.0;
  double reported_cov_scale_float = 1.5;
  double reported_cov_scale_single = 1.5;
  std::array<double, 3> datum_offset_W_m = {0.0, 0.0, 0.0};
  // A fresh per-receiver bias drawn at every re-fix (not the first fix), held while fixed. Off.
  double refix_bias_sigma_h_m = 0.0;
  double refix_bias_sigma_v_m = 0.0;
  Environment environment = Environment::kOpenSky;
  double blockage_rate_per_hour = 0.0;
  double blockage_mean_sec = 3.0;
  FixStateOptions status;

  template <class V>
  void VisitFields(V& v) {
    v("correlated_sigma_h_m", correlated_sigma_h_m,
      Field("m", "static 1-sigma per horizontal axis of common + independent GM error; total with white 2.45 cm = "
                 "CLAS spec static 95% H 6 cm / 2.448")
          .NonNegative());
    v("correlated_sigma_v_m", correlated_sigma_v_m,
      Field("m", "static vertical 1-sigma of common + independent GM error; total with white 6.1 cm = CLAS spec "
                 "static 95% V 12 cm / 1.96")
          .NonNegative());
    v("shared_fraction", shared_fraction,
      Field("-", "fraction of the correlated variance common to all antennas; 0.98 with white 2 mm gives the "
                 "paper's static CLAS-only heading std 0.112 deg (FACTS.md: largely shared)")
          .Fraction());
    v("common_tau_h_sec", common_tau_h_sec,
      Field("s", "correlation time of the common horizontal error (paper 5-min static std ~0.7 x spec sigma; sweep it)")
          .Positive());
    v("common_tau_v_sec", common_tau_v_sec, Field("s", "correlation time of the common vertical error (assumption)").Positive());
    v("independent_tau_sec", independent_tau_sec, Field("s", "correlation time of the per-antenna (multipath) error (assumption)").Positive());
    v("multipath_scale", multipath_scale,
      Field("-", "per-antenna factor on the static independent sigma (antennas 1..4), the site multipath of a "
                 "standing truck, e.g. rear antennas near the dump body; the moving growth adds the same for all"));
    v("white_sigma_h_m", white_sigma_h_m, Field("m", "white noise per horizontal axis, not growing when moving (assumption)").NonNegative());
    v("white_sigma_v_m", white_sigma_v_m, Field("m", "white noise vertical, not growing when moving (assumption)").NonNegative());
    v("north_east_ratio", north_east_ratio,
      Field("-", "north / east sigma of every horizontal part (the *_h sigmas are the RMS of E and N); 1 = equal")
          .Positive());
    v("moving_common_factor_h", moving_common_factor_h,
      Field("-", "horizontal common-sigma growth when moving; with the per-antenna growth the totals double (spec "
                 "moving 12 cm vs static 6 cm)")
          .Min(0.0));
    v("moving_common_factor_v", moving_common_factor_v,
      Field("-", "vertical common-sigma growth when moving (spec moving 24 cm vs static 12 cm)").Min(0.0));
    v("moving_independent_factor_h", moving_independent_factor_h,
      Field("-", "horizontal growth k of the independent (correlated, per-antenna) sigma when moving, the same for "
                 "every antenna: paper CLAS-only moving heading RMS 0.936 deg; white noise does not grow")
          .Min(1.0));
    v("moving_independent_factor_v", moving_independent_factor_v,
      Field("-", "vertical growth of the independent sigma when moving (spec moving 24 cm)").Min(1.0));
    v("moving_speed_mps", moving_speed_mps, Field("m/s", "speed at which the full moving factor applies (assumption)").Positive());
    v("float_sigma_h_m", float_sigma_h_m, Field("m", "extra error per horizontal axis while float (decimetre level, FACTS.md)").NonNegative());
    v("float_sigma_v_m", float_sigma_v_m, Field("m", "extra vertical error while float").NonNegative());
    v("float_tau_sec", float_tau_sec, Field("s", "correlation time of the float error").Positive());
    v("single_sigma_h_m", single_sigma_h_m, Field("m", "extra error per horizontal axis while single (metre level)").NonNegative());
    v("single_sigma_v_m", single_sigma_v_m, Field("m", "extra vertical error while single").NonNegative());
    v("single_tau_sec", single_tau_sec, Field("s", "correlation time of the single error").Positive());
    v("reported_cov_scale_fix", reported_cov_scale_fix, Field("-", "reported sigma / model sigma when fixed").Positive());
    v("reported_cov_scale_float", reported_cov_scale_float, Field("-", "reported sigma / model sigma when float").Positive());
    v("reported_cov_scale_single", reported_cov_scale_single, Field("-", "reported sigma / model sigma when single").Positive());
    v("datum_offset_W_m", datum_offset_W_m,
      Field("m", "CLAS datum offset against the reference frame, E N U (FACTS.md: 0.5-0.6 m possible; default 0)"));
    v("refix_bias_sigma_h_m", refix_bias_sigma_h_m,
      Field("m", "per-axis sigma of a fresh bias after each re-fix, stamped clas_refix_bias (field evaluations: the "
                 "bias differs after re-initialisation); 0 = off")
          .NonNegative());
    v("refix_bias_sigma_v_m", refix_bias_sigma_v_m, Field("m", "vertical sigma of the re-fix bias; 0 = off").NonNegative());
    v("environment", environment,
      Field("", "open_sky | suburban | mountain (blockages and float episodes; FACTS.md fix rates) | custom"));
    v("blockage_rate_per_hour", blockage_rate_per_hour,
      Field("1/h", "random losses of sky for all antennas (environment custom only)").NonNegative());
    v("blockage_mean_sec", blockage_mean_sec, Field("s", "mean random blockage duration (environment custom only)").Positive());
    v("status", status, Field("", "CLAS status state machine"));
  }
};

// Where the moving-base baselines come from: this solution-level emulator, or raw observations
// emulated per antenna and solved by RTKLIB's rnx2rtkp (sim/gnss_obs, the scenario's
// `observation` block).
enum class MovingBaseSource : std::uint8_t { kEmulated = 0, kRtklib = 1 };
inline constexpr std::array<EnumName<MovingBaseSource>, 2> kMovingBaseSourceNames = {
    {{MovingBaseSource::kEmulated, "emulated"}, {MovingBaseSource::kRtklib, "rtklib"}}};
inline std::span<const EnumName<MovingBaseSource>> EnumNames(MovingBaseSource) { return kMovingBaseSourceNames; }

struct MovingBaseOptions {
  MovingBaseSource source = MovingBaseSource::kEmulated;
  // Per-axis 1-sigma of a fixed baseline after RTKLIB moving base on open sky (FACTS.md wave 2:
  // 1.9 / 3.0 / 6.9 mm E/N/U): h is the RMS of E and N, split by fixed_north_east_ratio. Of that,
  // pair_sigma_m is per-pair white noise; each antenna carries the rest / sqrt(2) so the
  // difference of two antennas has it.
  double fixed_sigma_h_m = 0.00251;
  double fixed_sigma_v_m = 0.0069;
  double fixed_north_east_ratio = 1.58;
  double pair_sigma_m = 0.0015;
  double fixed_tau_sec = 5.0;
  double white_variance_fraction = 0.2;
  double float_sigma_h_m = 0.10;
  double float_sigma_v_m = 0.20;
  double float_tau_sec = 10.0;
  double reported_cov_scale_fix = 1.0;
  double reported_cov_scale_float = 1.5;
  double ratio_threshold = 3.0;
  double fix_ratio_mean_extra = 10.0;
  FixStateOptions status{.acquire_single_sec = 0.0,
                         .ttff_min_sec = 3.0,
                         .ttff_mean_extra_sec = 2.0,
                         .float_episode_rate_per_hour = 2.0,
                         .float_episode_mean_sec = 5.0,
                         .refix_short_outage_sec = 5.0,
                         .refix_long_outage_sec = 5.0,
                         .long_outage_threshold_sec = 10.0,
                         .refix_spread_fraction = 0.4};

  template <class V>
  void VisitFields(V& v) {
    v("source", source,
      Field("", "emulated (this solution-level model) | rtklib (observations per antenna solved by rnx2rtkp; see the "
                "scenario's observation block)"));
    v("fixed_sigma_h_m", fixed_sigma_h_m,
      Field("m", "fixed baseline 1-sigma, RMS of E and N (RTKLIB open sky 1.9 / 3.0 mm E/N, FACTS.md wave 2)").NonNegative());
    v("fixed_sigma_v_m", fixed_sigma_v_m, Field("m", "fixed baseline 1-sigma vertical (RTKLIB open sky 6.9 mm)").NonNegative());
    v("fixed_north_east_ratio", fixed_north_east_ratio,
      Field("-", "north / east sigma of a fixed baseline (RTKLIB open sky 3.0 / 1.9 mm); 1 = equal").Positive());
    v("pair_sigma_m", pair_sigma_m,
      Field("m", "per-pair white noise per axis, part of the fixed sigma, so correct baselines do not close triangles "
                 "exactly (1-2 mm, assumption)")
          .NonNegative());
    v("fixed_tau_sec", fixed_tau_sec, Field("s", "correlation time of the per-antenna carrier multipath (assumption)").Positive());
    v("white_variance_fraction", white_variance_fraction, Field("-", "white part of the fixed baseline variance").Fraction());
    v("float_sigma_h_m", float_sigma_h_m, Field("m", "extra per-pair error per horizontal axis while float (decimetre)").NonNegative());
    v("float_sigma_v_m", float_sigma_v_m, Field("m", "extra per-pair vertical error while float").NonNegative());
    v("float_tau_sec", float_tau_sec, Field("s", "correlation time of the float error").Positive());
    v("reported_cov_scale_fix", reported_cov_scale_fix, Field("-", "reported sigma / model sigma when fixed").Positive());
    v("reported_cov_scale_float", reported_cov_scale_float, Field("-", "reported sigma / model sigma when float").Positive());
    v("ratio_threshold", ratio_threshold, Field("-", "ambiguity ratio threshold (RTKLIB default 3.0)").Min(1.0));
    v("fix_ratio_mean_extra", fix_ratio_mean_extra,
      Field("-", "fixed ratio = threshold + Exponential(mean); float ratio uniform in [1, threshold)").Positive());
    v("status", status, Field("", "per-pair state machine; default re-fix uniform 3-7 s (FACTS.md)"));
  }
};

struct RtkOptions {
  // 1 cm + 1 ppm (FACTS.md). The ppm part (atmosphere, growing with the distance to the base)
  // and shared_fraction of the constant part (base-station errors, same satellites) are common
  // to all antennas; the rest is per antenna. 0.94 leaves 2.45 mm per antenna, the paper's RTK
  // static heading std 0.072 deg over 2.8 m.
  double sigma_h_m = 0.010;
  double shared_fraction = 0.94;
  double sigma_v_m = 0.020;
  double north_east_ratio = 1.0;
  double ppm_h = 1.0;
  double ppm_v = 2.0;
  double tau_sec = 10.0;
  double common_tau_sec = 300.0;
  double white_variance_fraction = 0.2;
  std::array<double, 3> base_position_W_m = {0.0, 0.0, 0.0};
  double float_sigma_h_m = 0.10;
  double float_sigma_v_m = 0.20;
  double float_tau_sec = 10.0;
  double single_sigma_h_m = 1.0;
  double single_sigma_v_m = 2.0;
  double single_tau_sec = 60.0;
  double reported_cov_scale = 1.0;
  FixStateOptions status{.acquire_single_sec = 1.0,
                         .ttff_min_sec = 5.0,
                         .ttff_mean_extra_sec = 3.0,
                         .float_episode_rate_per_hour = 1.0,
                         .float_episode_mean_sec = 5.0,
                         .refix_short_outage_sec = 3.0,
                         .refix_long_outage_sec = 7.0,
                         .long_outage_threshold_sec = 10.0,
                         .refix_spread_fraction = 0.5};

  template <class V>
  void VisitFields(V& v) {
    v("sigma_h_m", sigma_h_m, Field("m", "constant part, 1-sigma per horizontal axis (1 cm + 1 ppm, FACTS.md)").NonNegative());
    v("sigma_v_m", sigma_v_m, Field("m", "constant part, vertical 1-sigma (assumption: twice horizontal)").NonNegative());
    v("shared_fraction", shared_fraction,
      Field("-", "common fraction of the constant variance (paper: RTK static heading std 0.072 deg -> 0.94)").Fraction());
    v("north_east_ratio", north_east_ratio,
      Field("-", "north / east sigma of the constant part (sigma_h_m is the RMS of E and N); 1 = equal").Positive());
    v("ppm_h", ppm_h, Field("ppm", "distance-dependent horizontal sigma per axis, parts per million").NonNegative());
    v("ppm_v", ppm_v, Field("ppm", "distance-dependent vertical sigma").NonNegative());
    v("tau_sec", tau_sec, Field("s", "correlation time of the per-antenna part (assumption)").Positive());
    v("common_tau_sec", common_tau_sec, Field("s", "correlation time of the common part (assumption)").Positive());
    v("white_variance_fraction", white_variance_fraction, Field("-", "white part of the per-antenna variance").Fraction());
    v("base_position_W_m", base_position_W_m, Field("m", "reference station position in W (E N U); sets the ppm distance"));
    v("float_sigma_h_m", float_sigma_h_m, Field("m", "extra error per horizontal axis while float").NonNegative());
    v("float_sigma_v_m", float_sigma_v_m, Field("m", "extra vertical error while float").NonNegative());
    v("float_tau_sec", float_tau_sec, Field("s", "correlation time of the float error").Positive());
    v("single_sigma_h_m", single_sigma_h_m, Field("m", "extra error per horizontal axis while single").NonNegative());
    v("single_sigma_v_m", single_sigma_v_m, Field("m", "extra vertical error while single").NonNegative());
    v("single_tau_sec", single_tau_sec, Field("s", "correlation time of the single error").Positive());
    v("reported_cov_scale", reported_cov_scale, Field("-", "reported sigma / model sigma").Positive());
    v("status", status, Field("", "state machine; re-fix 3 s after a bridge, 7 s after a tunnel (FACTS.md)"));
  }
};

// A fault at a fixed time window [start_sec, start_sec + duration_sec), one per list entry; its
// fault id in the side stream is its 1-based position in `scheduled`. Kinds (adt::FaultKind names):
//   clas_wrong_fix     target antenna: CLAS reports fix with an offset
//   pair_wrong_fix     target pair: the baseline reports fix with an offset
//   antenna_wrong_fix  target antenna: one antenna's carrier error, the same offset on all three of
//                      its baselines (+ as rover, - as base), reported as fix
//   antenna_slip       target antenna: like antenna_wrong_fix on the pairs already fixed, default
//                      offset one satellite's cycle (geometry) instead of an integer vector
//   stale_base         target antenna as base: every pair with that base reports fix with the base
//                      observations age_sec old, offset = base displacement over the age (~ v x age)
//   clas_jump_common   every CLAS antenna jumps by offset_W_m
//   dropout            target antenna (its CLAS, RTK and pairs), pair, or "all": no output
//   stuck              target antenna: CLAS repeats its last solution (age grows)
//   latency            target antenna: CLAS output is latency_sec old
// Offsets of the wrong-fix kinds: offset_W_m if non-zero; else from the sky geometry if
// `geometry`; else cycles * wavelength_m along direction_W (zero = a random line of sight).
struct ScheduledFault {
  FaultKind kind = FaultKind::kClasWrongFix;
  std::string target = "1";
  double start_sec = 0.0;
  double duration_sec = 10.0;
  double wavelength_m = 0.1903;
  int cycles = 1;
  std::array<double, 3> direction_W = {0.0, 0.0, 0.0};
  std::array<double, 3> offset_W_m = {0.0, 0.0, 0.0};
  double latency_sec = 0.5;
  bool geometry = false;
  double age_sec = 0.0;

  template <class V>
  void VisitFields(V& v) {
    v("kind", kind, Field("", "clas_wrong_fix | pair_wrong_fix | antenna_wrong_fix | antenna_slip | stale_base | "
                              "clas_jump_common | dropout | stuck | latency (older names wrong_fix_clas, "
                              "wrong_fix_baseline, dropout_antenna, dropout_pair still read)"));
    v("target", target, Field("", "antenna \"1\"..\"4\", pair \"1-2\"..\"3-4\" or \"all\" (dropout); ignored by clas_jump_common"));
    v("start_sec", start_sec, Field("s", "fault start time"));
    v("duration_sec", duration_sec, Field("s", "fault duration (hold time)").Positive());
    v("wavelength_m", wavelength_m, Field("m", "wrong fix / slip: L1 0.1903, L2 0.2442, wide-lane 0.8619").Positive());
    v("cycles", cycles, Field("-", "wrong fix / slip: whole cycles (non-zero integer)"));
    v("direction_W", direction_W, Field("-", "wrong fix: direction in W (normalised); zero = random line of sight"));
    v("offset_W_m", offset_W_m, Field("m", "clas_jump_common: offset E N U; wrong fix / slip: explicit offset if non-zero"));
    v("latency_sec", latency_sec, Field("s", "latency: age of the output").Positive());
    v("geometry", geometry,
      Field("", "wrong fix / slip: offset from the sky model's geometry at the fault start ((G'WG)^-1 G'W lambda dn)"));
    v("age_sec", age_sec,
      Field("s", "stale_base: base age; 0 = drawn uniform in [faults.stale_base_age_min_sec, max]").NonNegative());
  }
};

// A loss of sky for every antenna: a time window (radius_m = 0) or a zone, a circle in E/N that
// blocks each antenna while it is inside (a bridge), at any time.
struct Outage {
  double start_sec = 0.0;
  double duration_sec = 0.0;
  double center_e_m = 0.0;
  double center_n_m = 0.0;
  double radius_m = 0.0;

  template <class V>
  void VisitFields(V& v) {
    v("start_sec", start_sec, Field("s", "time window start (when radius_m = 0)"));
    v("duration_sec", duration_sec, Field("s", "time window length (when radius_m = 0)").NonNegative());
    v("center_e_m", center_e_m, Field("m", "zone centre east (when radius_m > 0)"));
    v("center_n_m", center_n_m, Field("m", "zone centre north"));
    v("radius_m", radius_m, Field("m", "zone radius; 0 = time window").NonNegative());
  }
};

struct FaultOptions {
  // Random wrong fixes: probability per fix event; higher within burst_window_sec of a
  // (re)initialisation (FACTS.md: wrong fixes come mostly in the first ~10 s). Off by default.
  double clas_wrong_fix_probability = 0.0;
  double mb_wrong_fix_probability = 0.0;
  double burst_window_sec = 10.0;
  double burst_wrong_fix_probability = 0.0;
  double wrong_fix_mean_duration_sec = 60.0;
  std::vector<double> wrong_fix_wavelengths_m = {0.1903, 0.2442};
  // Random per-antenna faults and stale bases (Poisson arrivals, exponential hold). Off by default.
  double antenna_wrong_fix_rate_per_hour = 0.0;
  double antenna_slip_rate_per_hour = 0.0;
  double antenna_fault_mean_duration_sec = 60.0;
  double stale_base_rate_per_hour = 0.0;
  double stale_base_mean_duration_sec = 2.0;
  double stale_base_age_min_sec = 0.1;
  double stale_base_age_max_sec = 1.0;
  bool mb_reports_age = true;
  // Wrong-fix offsets from the sky geometry (random wrong fixes of pairs and antennas).
  bool geometry_offsets = false;
  double geometry_offset_min_m = 0.02;
  double geometry_offset_max_m = 10.0;
  int geometry_candidates = 3;
  double wrong_fix_ratio_mean_extra = 1.0;
  std::vector<ScheduledFault> scheduled;
  std::vector<Outage> outages;

  template <class V>
  void VisitFields(V& v) {
    v("clas_wrong_fix_probability", clas_wrong_fix_probability, Field("-", "CLAS: probability a fix event is wrong").Fraction());
    v("mb_wrong_fix_probability", mb_wrong_fix_probability, Field("-", "moving base: probability a fix event is wrong").Fraction());
    v("burst_window_sec", burst_window_sec, Field("s", "window after (re)initialisation with the burst probability (FACTS.md ~10 s)").NonNegative());
    v("burst_wrong_fix_probability", burst_wrong_fix_probability, Field("-", "wrong-fix probability of fix events in the window").Fraction());
    v("wrong_fix_mean_duration_sec", wrong_fix_mean_duration_sec,
      Field("s", "mean time until the receiver resets a random wrong fix (or the next loss of lock)").Positive());
    v("wrong_fix_wavelengths_m", wrong_fix_wavelengths_m, Field("m", "wavelengths a random wrong fix picks from (L1, L2)"));
    v("antenna_wrong_fix_rate_per_hour", antenna_wrong_fix_rate_per_hour,
      Field("1/h", "random antenna_wrong_fix per antenna (one antenna's carrier error on all its baselines)").NonNegative());
    v("antenna_slip_rate_per_hour", antenna_slip_rate_per_hour,
      Field("1/h", "random undetected cycle slips per antenna, on its fixed baselines").NonNegative());
    v("antenna_fault_mean_duration_sec", antenna_fault_mean_duration_sec,
      Field("s", "mean hold time of a random antenna fault (fix-and-hold can keep one for minutes)").Positive());
    v("stale_base_rate_per_hour", stale_base_rate_per_hour,
      Field("1/h", "random stale-base fixes per base antenna (1, 2, 3)").NonNegative());
    v("stale_base_mean_duration_sec", stale_base_mean_duration_sec,
      Field("s", "mean duration of a random stale-base episode (assumption)").Positive());
    v("stale_base_age_min_sec", stale_base_age_min_sec,
      Field("s", "stale base: smallest drawn age (RTKLIB degraded runs 0.1-1.0 s, FACTS.md wave 2)").Positive());
    v("stale_base_age_max_sec", stale_base_age_max_sec, Field("s", "stale base: largest drawn age").Positive());
    v("mb_reports_age", mb_reports_age,
      Field("", "moving base reports the base age (RTKLIB 'age'); false = age_sec not reported (NaN), also when stale"));
    v("geometry_offsets", geometry_offsets,
      Field("", "random wrong fixes of pairs and antennas take their offset from the sky geometry instead of one "
                "wavelength along a line of sight"));
    v("geometry_offset_min_m", geometry_offset_min_m,
      Field("m", "geometry offsets: smallest offset norm accepted (real wrong fixes 2 cm to metres)").NonNegative());
    v("geometry_offset_max_m", geometry_offset_max_m, Field("m", "geometry offsets: largest offset norm accepted").Positive());
    v("geometry_candidates", geometry_candidates,
      Field("-", "geometry offsets: a random wrong fix picks uniformly among this many best-ranked candidates").Min(1.0));
    v("wrong_fix_ratio_mean_extra", wrong_fix_ratio_mean_extra,
      Field("-", "ratio reported by a wrong fix = threshold + Exponential(mean) (wrong fixes sit barely above 3, "
                 "FACTS.md)")
          .Positive());
    v("scheduled", scheduled, Field("", "scheduled faults"));
    v("outages", outages, Field("", "scheduled losses of sky (time windows or zones)"));
  }
};

// The simple deterministic sky of sim/gnss/sky_model.h (geometry of wrong fixes).
struct SkyOptions {
  int num_satellites = 32;
  double elevation_mask_deg = 15.0;
  double period_sec = 43082.0;

  template <class V>
  void VisitFields(V& v) {
    v("num_satellites", num_satellites,
      Field("-", "satellites on the sky sphere; about (1 - sin(mask)) / 2 of them are above the mask (32 at 15 deg: ~12)")
          .Range(1.0, 200.0));
    v("elevation_mask_deg", elevation_mask_deg, Field("deg", "elevation mask (RTKLIB default 15)").Range(0.0, 90.0, true));
    v("period_sec", period_sec, Field("s", "orbital period (GPS 11 h 58 min)").Positive());
  }
};

struct GnssOptions {
  double rate_hz = 20.0;
  double noise_scale = 1.0;
  double reported_sigma_floor_m = 0.001;
  int reported_sd_decimals = 0;
  SkyOptions sky;
  ClasOptions clas;
  MovingBaseOptions moving_base;
  RtkOptions rtk;
  FaultOptions faults;

  template <class V>
  void VisitFields(V& v) {
    v("rate_hz", rate_hz, Field("Hz", "epoch rate (paper: 20 Hz)").Range(0.1, 100.0));
    v("noise_scale", noise_scale,
      Field("-", "scales every random error; 0 = exact truth: no TTFF, no random episodes or wrong fixes, instant re-fix (scheduled faults, outages and datum offset still apply)")
          .NonNegative());
    v("reported_sigma_floor_m", reported_sigma_floor_m, Field("m", "lower bound of every reported sigma (keeps covariances invertible)").Positive());
    v("reported_sd_decimals", reported_sd_decimals,
      Field("-", "round reported sigmas (and signed square roots of covariances) to this many decimals in metres as a "
                 "receiver prints them (RTKLIB .pos: 4, giving 0.0000 on some fixes); 0 = off")
          .Range(0.0, 9.0));
    v("sky", sky, Field("", "simple sky model for wrong-fix geometry"));
    v("clas", clas, Field("", "QZSS CLAS per antenna"));
    v("moving_base", moving_base, Field("", "moving-base RTK for the six antenna pairs"));
    v("rtk", rtk, Field("", "reference-station RTK per antenna (comparison)"));
    v("faults", faults, Field("", "fault injection"));
  }
  bool IsValid(std::string* why) const;
};

// Random blockage and CLAS float-episode parameters of an environment (custom: from `clas`).
struct EnvironmentParams {
  double blockage_rate_per_hour;
  double blockage_mean_sec;
  double clas_float_episode_rate_per_hour;
  double clas_float_episode_mean_sec;
};
EnvironmentParams ResolveEnvironment(const ClasOptions& clas);

// Parses a target "1".."4" into an antenna index 0..3; -1 if not an antenna.
int ParseAntennaTarget(const std::string& target);
// Parses "1-2".."3-4" (either order) into a pair index in kPairs; -1 if not a pair.
int ParsePairTarget(const std::string& target);
// The scheduled kinds (every core kind but none and the emergent clas_refix_bias).
bool IsSchedulableKind(FaultKind kind);

}  // namespace adt::gnss

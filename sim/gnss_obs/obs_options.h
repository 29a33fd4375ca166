// Options of the observation-level GNSS source (the scenario's `observation` block): where and
// when the sky is, what the four receivers track, the errors they see, and how rnx2rtkp is run.
// Used when `gnss.moving_base.source: rtklib`. Every random part is scaled by `gnss.noise_scale`
// (0 = noise-free observations: the self-tests).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/fields.h"
#include "sim/gnss_obs/orbits.h"

namespace adt::gnss_obs {

// A piece of horizon (pit wall, valley side): satellites in [az_from, az_to] (clockwise from
// north, wrapping through 360) below elevation_deg are not tracked.
struct HorizonSegment {
  double az_from_deg = 0.0;
  double az_to_deg = 360.0;
  double elevation_deg = 0.0;

  template <class V>
  void VisitFields(V& v) {
    v("az_from_deg", az_from_deg, Field("deg", "segment start azimuth (from north, clockwise)").Range(0.0, 360.0));
    v("az_to_deg", az_to_deg, Field("deg", "segment end azimuth (wraps through 360 if < az_from_deg)").Range(0.0, 360.0));
    v("elevation_deg", elevation_deg, Field("deg", "horizon elevation over the segment").Range(0.0, 90.0));
  }
};

enum class BodySection : std::uint8_t { kFront = 0, kRear = 1 };
inline constexpr std::array<EnumName<BodySection>, 2> kBodySectionNames = {
    {{BodySection::kFront, "front"}, {BodySection::kRear, "rear"}}};
inline std::span<const EnumName<BodySection>> EnumNames(BodySection) { return kBodySectionNames; }

// A box of the truck body in its section's frame (origin at the joint, x forward, y left, z up):
// it moves and turns with the section, so the shade of the dump body on the front antennas
// rotates with the articulation. A box that contains an antenna does not shade that antenna.
struct BodyBox {
  BodySection section = BodySection::kRear;
  std::array<double, 3> min_m = {-7.2, -1.6, -1.2};
  std::array<double, 3> max_m = {-1.8, 1.6, 2.0};

  template <class V>
  void VisitFields(V& v) {
    v("section", section, Field("", "front | rear: the section frame the box is fixed in"));
    v("min_m", min_m, Field("m", "lower corner x y z in the section frame (origin at the joint)"));
    v("max_m", max_m, Field("m", "upper corner x y z"));
  }
};

enum class ArMode : std::uint8_t { kContinuous = 1, kInstantaneous = 2, kFixAndHold = 3 };
inline constexpr std::array<EnumName<ArMode>, 3> kArModeNames = {
    {{ArMode::kContinuous, "continuous"}, {ArMode::kInstantaneous, "instantaneous"}, {ArMode::kFixAndHold, "fix_and_hold"}}};
inline std::span<const EnumName<ArMode>> EnumNames(ArMode) { return kArModeNames; }

// How rnx2rtkp (Debian `rtklib`, 2.4.3 b34) is run for each of the six pairs.
struct RtklibOptions {
  std::string program = "rnx2rtkp";  // looked up on PATH unless it contains '/'
  double elevation_mask_deg = 15.0;
  ArMode ar_mode = ArMode::kContinuous;
  double ratio_threshold = 3.0;
  double slip_threshold_m = 0.05;  // geometry-free detector (pos2-slipthres)
  double max_age_sec = 30.0;       // oldest base epoch RTKLIB still uses (pos2-maxage)
  int min_lock_to_fix = 0;         // pos2-arlockcnt
  double code_error_ratio = 100.0;  // stats-eratio1: code / phase sigma
  double phase_sigma_m = 0.003;     // stats-errphase and stats-errphaseel
  bool keep_files = true;           // keep RINEX, options and .pos in <run>/rtklib

  template <class V>
  void VisitFields(V& v) {
    v("program", program, Field("", "rnx2rtkp executable (PATH lookup unless it contains '/')"));
    v("elevation_mask_deg", elevation_mask_deg, Field("deg", "pos1-elmask").Range(0.0, 60.0));
    v("ar_mode", ar_mode, Field("", "continuous | instantaneous | fix_and_hold (pos2-armode)"));
    v("ratio_threshold", ratio_threshold, Field("-", "pos2-arthres (RTKLIB default 3.0)").Min(1.0));
    v("slip_threshold_m", slip_threshold_m, Field("m", "pos2-slipthres, geometry-free slip detector").Positive());
    v("max_age_sec", max_age_sec, Field("s", "pos2-maxage: oldest base epoch still used").Positive());
    v("min_lock_to_fix", min_lock_to_fix, Field("-", "pos2-arlockcnt").Range(0, 1000));
    v("code_error_ratio", code_error_ratio, Field("-", "stats-eratio1 (code/phase sigma ratio)").Positive());
    v("phase_sigma_m", phase_sigma_m, Field("m", "stats-errphase and stats-errphaseel").Positive());
    v("keep_files", keep_files, Field("", "keep RINEX, options and .pos files in <run>/rtklib (replayable in RTKLIB)"));
  }
};

struct ObservationOptions {
  double origin_lat_deg = 35.0;
  double origin_lon_deg = 137.0;
  double origin_height_m = 50.0;
  int gps_week = 2300;
  double start_tow_sec = 475200.0;  // Friday 12:00 GPST
  ConstellationOptions constellation;
  std::string nav_file;  // a RINEX 3 NAV file to use instead of the synthetic constellation
  bool gps = true;
  bool galileo = true;
  bool dual_frequency = true;  // GPS L1 C/A + L2C, Galileo E1 + E5b; false: L1/E1 only
  double tracking_mask_deg = 5.0;
  std::vector<HorizonSegment> horizon;
  std::vector<BodyBox> body = {BodyBox{}, BodyBox{BodySection::kFront, {0.0, -1.4, -1.2}, {4.0, 1.4, 2.4}}};
  // Errors (1 sigma at zenith; sigma(el) = zenith * (0.5 + 0.5 / sin el)).
  double code_sigma_m = 0.25;
  double phase_sigma_m = 0.0015;
  double doppler_sigma_hz = 0.05;
  double multipath_code_sigma_m = 0.3;
  double multipath_phase_sigma_m = 0.002;
  double multipath_tau_sec = 15.0;
  std::array<double, 4> multipath_scale = {1.0, 1.0, 1.5, 1.5};  // antennas 1..4 (rear near the body)
  double iono_model_error = 0.15;   // truth = Klobuchar * (1 + this * N(0,1) per satellite)
  double tropo_model_error = 0.03;  // truth = Saastamoinen * (1 + this * N(0,1)), shared
  double clock_offset_max_sec = 1e-6;
  double clock_drift_sigma = 1e-9;  // s/s
  double cn0_zenith_dbhz = 50.0;
  double slip_rate_per_hour = 0.0;      // per antenna and satellite at rest
  double slip_speed_gain_per_mps = 0.3;  // rate *= 1 + gain * speed (vibration)
  int max_slip_cycles = 3;
  bool flag_slips = true;               // LLI bit 0 on slips (b34 does not detect unflagged ones)
  double half_cycle_probability = 0.0;  // fraction of slips that are half a cycle
  double epoch_drop_rate_per_minute = 0.0;  // per receiver: gaps of [drop_min, drop_max] s
  double drop_min_sec = 0.1;
  double drop_max_sec = 1.0;
  RtklibOptions rtklib;

  template <class V>
  void VisitFields(V& v) {
    v("origin_lat_deg", origin_lat_deg, Field("deg", "latitude of W's origin").Range(-85.0, 85.0));
    v("origin_lon_deg", origin_lon_deg, Field("deg", "longitude of W's origin").Range(-180.0, 180.0));
    v("origin_height_m", origin_height_m, Field("m", "ellipsoidal height of W's origin").Range(-500.0, 9000.0));
    v("gps_week", gps_week, Field("-", "GPS week of the first epoch").Range(1, 9999));
    v("start_tow_sec", start_tow_sec, Field("s", "GPS time of week of the first epoch (>= 600: ephemerides are 600 s older)").Range(600.0, 600000.0));
    v("constellation", constellation, Field("", "synthetic Walker constellation (broadcast ephemeris)"));
    v("nav_file", nav_file,
      Field("", "RINEX 3 NAV file (GPS + Galileo records; per satellite the one with toe nearest the start) instead of "
                "the synthetic constellation; empty = synthetic"));
    v("gps", gps, Field("", "track GPS"));
    v("galileo", galileo, Field("", "track Galileo"));
    v("dual_frequency", dual_frequency, Field("", "L1+L2C / E1+E5b; false: L1 / E1 only"));
    v("tracking_mask_deg", tracking_mask_deg, Field("deg", "receiver tracking mask (RTKLIB applies its own)").Range(0.0, 60.0));
    v("horizon", horizon, Field("", "terrain horizon (pit wall, valley) as azimuth segments"));
    v("body", body, Field("", "truck-body boxes that shade the antennas (rotate with their section)"));
    v("code_sigma_m", code_sigma_m, Field("m", "code white noise at zenith").NonNegative());
    v("phase_sigma_m", phase_sigma_m, Field("m", "carrier white noise at zenith (keep mm: b34's slip detector fires on > 1 cm)").NonNegative());
    v("doppler_sigma_hz", doppler_sigma_hz, Field("Hz", "Doppler white noise").NonNegative());
    v("multipath_code_sigma_m", multipath_code_sigma_m, Field("m", "code multipath per antenna-satellite at zenith").NonNegative());
    v("multipath_phase_sigma_m", multipath_phase_sigma_m, Field("m", "carrier multipath per antenna-satellite at zenith").NonNegative());
    v("multipath_tau_sec", multipath_tau_sec, Field("s", "multipath correlation time (Gauss-Markov)").Positive());
    v("multipath_scale", multipath_scale, Field("-", "multipath factor per antenna 1..4 (rear antennas near the dump body)"));
    v("iono_model_error", iono_model_error, Field("-", "relative error of the broadcast ionosphere per satellite").NonNegative());
    v("tropo_model_error", tropo_model_error, Field("-", "relative error of the troposphere model").NonNegative());
    v("clock_offset_max_sec", clock_offset_max_sec, Field("s", "receiver clock offsets uniform in +-this").Range(0.0, 1e-3));
    v("clock_drift_sigma", clock_drift_sigma, Field("s/s", "receiver clock drift 1-sigma").Range(0.0, 1e-6));
    v("cn0_zenith_dbhz", cn0_zenith_dbhz, Field("dB-Hz", "C/N0 at zenith (falls with elevation)").Range(20.0, 60.0));
    v("slip_rate_per_hour", slip_rate_per_hour, Field("1/h", "cycle slips per antenna-satellite at rest").NonNegative());
    v("slip_speed_gain_per_mps", slip_speed_gain_per_mps, Field("s/m", "slip rate growth with speed (vibration)").NonNegative());
    v("max_slip_cycles", max_slip_cycles, Field("-", "slip size uniform in +-[1, this] cycles").Range(1, 1000));
    v("flag_slips", flag_slips, Field("", "set LLI on slips (b34 does not catch unflagged single-frequency slips)"));
    v("half_cycle_probability", half_cycle_probability, Field("-", "fraction of slips that are half a cycle").Fraction());
    v("epoch_drop_rate_per_minute", epoch_drop_rate_per_minute, Field("1/min", "receiver epoch gaps per receiver (stale base epochs)").NonNegative());
    v("drop_min_sec", drop_min_sec, Field("s", "shortest receiver gap").Positive());
    v("drop_max_sec", drop_max_sec, Field("s", "longest receiver gap").Positive());
    v("rtklib", rtklib, Field("", "rnx2rtkp options"));
  }
  bool IsValid(std::string* why) const;

  Geodetic Origin() const;
  GpsTime StartTime() const { return GpsTime{gps_week, start_tow_sec}; }
};

}  // namespace adt::gnss_obs

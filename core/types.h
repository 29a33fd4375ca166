// Types that cross module boundaries: what the truck is (TruthSample), what the receivers
// report (GnssEpoch), what was injected (GnssErrorTruth, evaluation only) and what the
// estimator concludes (StateEstimate).
//
// Frames: W = local ENU at the scenario origin (x east, y north, z up), F = front frame,
// R = rear frame, J = articulation joint (the control point), Ai = antenna i.
// Antennas are indexed 0..3 in code and named 1..4 in files and reports (as in the paper).
// Angles: heading is the yaw of a section's x axis, counter-clockwise from east; articulation =
// heading_front - heading_rear wrapped to (-pi, pi], positive when the front section is turned
// left (counter-clockwise) of the rear. Both are defined from the antenna positions through the
// layout's lever arms in core/truck_state.h (for antennas on the centreline, the paper's theta_12
// and theta_12 - theta_34).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

namespace adt {

inline constexpr int kNumAntennas = 4;
inline constexpr int kNumPairs = 6;

// A moving-base pair: the baseline is b_W = p_W(rover) - p_W(base). Indices are 0-based.
struct AntennaPair {
  int base;
  int rover;
};
// Fixed order of the six pairs everywhere (files, reports, metrics): 1-2, 1-3, 1-4, 2-3, 2-4, 3-4.
inline constexpr std::array<AntennaPair, kNumPairs> kPairs = {
    {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
// Index of the pair (a, b) in kPairs, order-insensitive; -1 if a == b or out of range.
int PairIndex(int a, int b);
// "1-2" style label of pair index m.
std::string_view PairLabel(int m);

// Receiver solution status, ordered by quality.
enum class FixStatus : std::uint8_t { kNone = 0, kSingle = 1, kFloat = 2, kFix = 3 };
std::string_view ToString(FixStatus status);
// Parses "none" / "single" / "float" / "fix"; returns false on anything else.
bool ParseFixStatus(std::string_view text, FixStatus* status);

// Ground truth of the truck at one instant (produced by sim/truck; never read by the estimator).
struct TruthSample {
  double t_sec = 0.0;
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();  // front frame pose
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();  // rear frame pose
  double articulation_rad = 0.0;  // heading_rad - heading_rear_rad (core/truck_state.h)
  double heading_rad = 0.0;       // yaw of the front section's x axis (core/truck_state.h)
  double heading_rear_rad = 0.0;  // yaw of the rear section's x axis
  std::array<Eigen::Vector3d, kNumAntennas> p_WA_W = {  // Eigen vectors are not zeroed by {}
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // antenna phase centres
  Eigen::Vector3d p_WC_W = Eigen::Vector3d::Zero();    // control point (articulation joint)
  Eigen::Vector3d v_WF_W = Eigen::Vector3d::Zero();    // front frame origin velocity
  double speed_mps = 0.0;                              // signed forward speed of the front frame
  // The paper's raw antenna angles: theta12 (azimuth of antenna 1 -> 2) and theta12 - theta34.
  // Equal to heading_rad and articulation_rad only for pairs along the sections' x axes.
  double antenna_azimuth_12_rad = 0.0;
  double antenna_azimuth_diff_rad = 0.0;
};

// One absolute position solution (CLAS or reference-station RTK) of one antenna.
struct PositionSolution {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov_W = Eigen::Matrix3d::Identity();  // as reported by the receiver, m^2
  FixStatus status = FixStatus::kNone;
  double age_sec = 0.0;  // age of the solution / corrections (latency, stuck outputs)
  int num_satellites = -1;  // satellites used (RTKLIB 'ns', NMEA GGA); -1 = not reported
};

// One moving-base RTK baseline.
struct BaselineSolution {
  Eigen::Vector3d b_W = Eigen::Vector3d::Zero();  // p_W(rover) - p_W(base), m
  Eigen::Matrix3d cov_W = Eigen::Matrix3d::Identity();
  FixStatus status = FixStatus::kNone;  // none, float or fix
  double ratio = 0.0;                   // ambiguity ratio test value as reported
  int num_satellites = -1;              // satellites used (RTKLIB 'ns'); -1 = not reported
  // Age of the base observations the solution used (RTKLIB 'age', rover time - base time), s.
  // NaN = not reported. A fix with age > 0 on a moving base is a stale-base candidate.
  double age_sec = std::numeric_limits<double>::quiet_NaN();
};

// Everything a set of four receivers reports at one epoch.
struct GnssEpoch {
  double t_sec = 0.0;
  std::array<PositionSolution, kNumAntennas> clas{};
  std::array<BaselineSolution, kNumPairs> moving_base{};  // in kPairs order
  std::array<PositionSolution, kNumAntennas> rtk{};       // reference-station RTK
};

// The kind of an injected or emergent fault, stamped on the measurements it affects so that
// evaluation reads fault spans instead of inferring them. File names via ToString /
// ParseFaultKind. Observation-level runs stamp what the wrong-fix oracle finds with the same
// kinds (an integer failure of one pair is kPairWrongFix; an old base epoch is kStaleBase).
enum class FaultKind : std::uint8_t {
  kNone = 0,
  kClasWrongFix,     // one CLAS antenna reports fix with a wrong solution
  kPairWrongFix,     // one moving-base pair fixed to wrong integers
  kAntennaWrongFix,  // one antenna's carrier error: the same offset on all its baselines
  kAntennaSlip,      // one antenna's cycle slip / half cycle, all its baselines
  kStaleBase,        // fix computed against an old base epoch: offset = base velocity x age
  kClasJumpCommon,   // every CLAS antenna jumps by one offset (a correction jump)
  kClasRefixBias,    // a fresh CLAS bias after a re-fix
  kDropout,          // no output (antenna, pair or all)
  kStuck,            // output repeats its last value
  kLatency,          // output is old
};
std::string_view ToString(FaultKind kind);
// Parses the names ToString gives ("none", "pair_wrong_fix", ...); false on anything else.
bool ParseFaultKind(std::string_view text, FaultKind* kind);

// What the emulator injected into one measurement (3-vector). Only evaluation reads it.
struct InjectedError {
  Eigen::Vector3d true_value = Eigen::Vector3d::Zero();
  Eigen::Vector3d common = Eigen::Vector3d::Zero();       // shared across antennas
  Eigen::Vector3d independent = Eigen::Vector3d::Zero();  // per antenna / per pair correlated
  Eigen::Vector3d white = Eigen::Vector3d::Zero();
  Eigen::Vector3d fault = Eigen::Vector3d::Zero();        // wrong fix, jump, datum offset
  bool is_wrong_fix = false;
  // The fault this measurement is under, if any: id unique within a run (0 = none) and kind.
  // Every epoch of one fault carries the same id, so a span is the epochs with that id.
  std::uint32_t fault_id = 0;
  FaultKind fault_kind = FaultKind::kNone;
  // Total error = measurement - true_value (includes status-dependent float/single error).
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
};

struct GnssErrorTruth {
  double t_sec = 0.0;
  std::array<InjectedError, kNumAntennas> clas{};
  std::array<InjectedError, kNumPairs> moving_base{};
  std::array<InjectedError, kNumAntennas> rtk{};
};

// What the estimator decided about one factor at one epoch.
enum class FactorVerdict : std::uint8_t {
  kAbsent = 0,        // no measurement, or status excluded it (e.g. CLAS none/single)
  kUsed = 1,          // in the solution at full weight
  kDownWeighted = 2,  // in the solution, robust kernel active
  kRejected = 3,      // excluded by a consistency check or gate
};
std::string_view ToString(FactorVerdict verdict);

// Why the estimator excluded, down-weighted or altered one factor at one epoch. Written as words
// in estimates.csv (`*_reason`) and counted per reason in metrics.json.
enum class FactorReason : std::uint8_t {
  kNone = 0,
  kCaller = 1,       // excluded by the caller (a mask passed to the estimator)
  kBadData = 2,      // non-finite value, or a covariance that is not one (refused)
  kLength = 3,       // baseline-length check
  kLoopClosure = 4,  // triangle-closure check
  kHinge = 5,        // hinge-radius check
  kTemporal = 6,     // jump against the last accepted value
  kGate = 7,         // chi-square gate after a solve
  kSigmaFloor = 8,   // used, with its reported sd raised to the floor (e.g. printed 0.0000)
  kKernel = 9,       // used, down-weighted by the robust kernel
  kHypothesis = 10,  // excluded by the fault-hypothesis search
  kBaseAge = 11,     // excluded: fix against an old base epoch (stale base) the search blamed
  kCorrelationShrunk = 12,  // used, its reported correlations shrunk until the covariance is one
};
inline constexpr int kNumFactorReasons = 13;
std::string_view ToString(FactorReason reason);
// Parses the names ToString gives; false on anything else.
bool ParseFactorReason(std::string_view text, FactorReason* reason);

enum class SolveTermination : std::uint8_t { kConverged = 0, kMaxIterations = 1, kFailed = 2, kNotRun = 3 };
std::string_view ToString(SolveTermination termination);

struct SolveReport {
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  SolveTermination termination = SolveTermination::kNotRun;
  double solve_time_us = 0.0;  // wall time; never written to files compared for determinism
};

// The estimator's output for one method at one epoch. A quantity whose *_valid flag is false was
// not determined by the epoch's measurements and its value must not be used.
struct StateEstimate {
  double t_sec = 0.0;
  std::array<Eigen::Vector3d, kNumAntennas> p_WA_W = {  // Eigen vectors are not zeroed by {}
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<bool, kNumAntennas> antenna_valid{};
  bool heading_valid = false;
  bool articulation_valid = false;
  bool control_point_valid = false;
  double heading_rad = 0.0;
  double articulation_rad = 0.0;
  Eigen::Vector3d p_WC_W = Eigen::Vector3d::Zero();
  double heading_var_rad2 = 0.0;
  double articulation_var_rad2 = 0.0;
  Eigen::Matrix3d cov_WC_W = Eigen::Matrix3d::Zero();
  SolveReport report;
  std::array<FactorVerdict, kNumAntennas> clas_verdict{};
  std::array<FactorVerdict, kNumPairs> moving_base_verdict{};
  std::array<FactorVerdict, 2> length_verdict{};  // pairs 1-2 and 3-4
  std::array<FactorVerdict, kNumAntennas> rtk_verdict{};
  FactorVerdict hinge_verdict = FactorVerdict::kAbsent;  // the two sections' joint (MethodOptions::use_hinge)
  // The paper's raw antenna angles from the estimated positions (valid with heading_valid and
  // articulation_valid); see TruthSample.
  double antenna_azimuth_12_rad = std::numeric_limits<double>::quiet_NaN();
  double antenna_azimuth_diff_rad = std::numeric_limits<double>::quiet_NaN();
  // Why each factor was excluded, down-weighted or altered (FactorReason below; kNone if used
  // as reported), same slots as the verdicts.
  std::array<FactorReason, kNumAntennas> clas_reason{};
  std::array<FactorReason, kNumPairs> moving_base_reason{};
  std::array<FactorReason, 2> length_reason{};
  std::array<FactorReason, kNumAntennas> rtk_reason{};
  FactorReason hinge_reason = FactorReason::kNone;
  // The method could not keep a consistent set of baselines: the angles come from its
  // CLAS-only fallback (valid wherever clas_only is).
  bool degraded = false;
};

}  // namespace adt

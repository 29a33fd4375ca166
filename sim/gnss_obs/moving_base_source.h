// The observation-level moving base end to end: emulate the four receivers' observations, write
// RINEX 3.04 (NAV + one OBS per receiver) and the rnx2rtkp options into a run directory, run
// rnx2rtkp for the six pairs (rover = kPairs[m].rover, base = kPairs[m].base), read the .pos
// files back into BaselineSolutions (status from Q, b and covariance rotated from the base's
// local ENU into W, ns, age, ratio), and judge every fix against the wrong-fix oracle. Wrong
// fixes are stamped into the side stream: fault_id unique per contiguous span of one pair and
// cause (ids from kObservationFaultIdBase up), fault_kind kPairWrongFix (integers) or kStaleBase.
//
//   ObservationMovingBase mb = RunObservationMovingBase(options, inputs, truths, run_dir + "/rtklib", 2);
//   epoch.moving_base = mb.baselines[k];  errors.moving_base = mb.errors[k];
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/types.h"
#include "sim/gnss_obs/observations.h"
#include "sim/gnss_obs/obs_options.h"

namespace adt::gnss_obs {

inline constexpr std::uint32_t kObservationFaultIdBase = 1u << 24;  // clear of scripted fault ids

struct ObservationTiming {
  double emulate_sec = 0.0;
  double rinex_sec = 0.0;
  double rtklib_sec = 0.0;  // wall time of the six rnx2rtkp runs
  double parse_sec = 0.0;   // .pos parsing, conversion and the oracle
};

struct PairSummary {
  std::size_t epochs = 0, fix = 0, float_ = 0, none = 0;
  std::size_t wrong_integer = 0, wrong_stale = 0;  // wrong-fix epochs by cause
  std::size_t spans = 0;                           // contiguous wrong spans
  std::size_t indefinite_covariance = 0;  // epochs whose printed covariance is not positive semidefinite
  double max_wrong_m = 0.0;
  std::vector<double> correct_fix_error_W[3];  // RTKLIB fix - truth, E N U, correct fixes only
  std::vector<double> correct_fix_vs_oracle_m;  // |RTKLIB fix - oracle| of correct fixes
};

struct ObservationMovingBase {
  std::vector<std::array<BaselineSolution, kNumPairs>> baselines;  // per epoch, kPairs order
  std::vector<std::array<InjectedError, kNumPairs>> errors;
  std::array<PairSummary, kNumPairs> pairs;
  EmulationReport emulation;
  ObservationTiming timing;
  std::string BriefReport() const;
};

struct ObservationRunOptions {
  std::string dir;        // where RINEX, options, .pos and logs go (created)
  int jobs = 1;           // rnx2rtkp processes at once
  double reported_sigma_floor_m = 0.001;  // lower bound of reported sigmas (gnss.reported_sigma_floor_m)
};

// Throws RunError (rnx2rtkp missing or failing, unwritable directory) and InputError (options,
// unreadable .pos). With rtklib.keep_files off the directory is removed afterwards.
ObservationMovingBase RunObservationMovingBase(const ObservationOptions& options, const EmulationInputs& inputs,
                                               const std::vector<TruthSample>& truths,
                                               const ObservationRunOptions& run);

// The base of pair m is kPairs[m].base; file names used in the run directory.
std::string ObsFileName(int antenna);  // "ant1.obs"
std::string PosFileName(int pair);     // "pair12.pos"

}  // namespace adt::gnss_obs

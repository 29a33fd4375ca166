// The bench's side of the observation-level moving base: builds the emulation inputs from a
// scenario (rate, noise scale, seed, outages) and runs sim/gnss_obs into <run>/rtklib.
//
//   if (UsesObservationLevel(s)) mb = ObservationMovingBaseOf(s, truths, out_dir + "/rtklib", jobs);
#pragma once

#include <string>
#include <vector>

#include "bench/scenario.h"
#include "sim/gnss_obs/moving_base_source.h"

namespace adt::bench {

// True when the scenario's moving-base baselines come from RTKLIB.
bool UsesObservationLevel(const Scenario& scenario);

// truths[k] at t = k / gnss.rate_hz. Throws RunError / InputError (see RunObservationMovingBase).
gnss_obs::ObservationMovingBase ObservationMovingBaseOf(const Scenario& scenario, const std::vector<TruthSample>& truths,
                                                        const std::string& rtklib_dir, int jobs);

// Calibration: the same trajectory (scenario, seed) through the solution-level emulator's
// moving base and through the observation level, side by side: fix / float / none rates, the
// error sigma of correct fixes per axis, the wrong-fix rate with its size distribution, the
// stale-base rate, per pair and over all pairs. The observation-level run goes to
// <out_dir>/rtklib; the report (Markdown) is returned and written to <out_dir>/calibration.md.
std::string ObservationCalibrationReport(const Scenario& scenario, const std::string& out_dir, int jobs);

// The subdirectory of a run that holds RTKLIB's inputs and outputs.
inline constexpr const char* kRtklibDir = "rtklib";

}  // namespace adt::bench

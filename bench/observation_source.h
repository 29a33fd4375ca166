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

// The subdirectory of a run that holds RTKLIB's inputs and outputs.
inline constexpr const char* kRtklibDir = "rtklib";

}  // namespace adt::bench

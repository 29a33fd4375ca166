// Wrong-fix truth for the observation-level moving base: the baseline that the *true* integer
// ambiguities give with the same noise. For a pair and epoch it forms the carrier-phase double
// differences of the satellites both antennas track above the elevation mask (reference: the
// highest satellite of each system, per frequency), removes the true integers and the true
// geometry, and solves the weighted least-squares offset
//   delta = (H' W H)^-1 H' W DD(e),   H rows = -(u_s - u_ref),  W = DD covariance^-1
// where e is each antenna's phase error (atmosphere + multipath + noise). b_oracle = b_true +
// delta; an RTKLIB fix farther than 2 cm from it is wrong (FACTS.md: correct fixes stay within
// 3-7 mm at p99, a plain "error > 5 cm" test misclassifies hundreds of them).
//
//   OracleResult o = OracleBaselineError(obs, /*base=*/0, /*rover=*/1, k, 15.0 * kPi / 180.0);
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "sim/gnss_obs/observations.h"

namespace adt::gnss_obs {

struct OracleResult {
  bool valid = false;  // false: fewer than 4 common satellites
  Eigen::Vector3d delta_W = Eigen::Vector3d::Zero();  // b_oracle - b_true in W, m
  int num_double_differences = 0;
};

// Uses the base's epoch k even when the base dropped it (the oracle is what a correct fix with a
// current base epoch would give); `frequencies` 1 or 2.
OracleResult OracleBaselineError(const ObservationSet& obs, int base, int rover, std::size_t k,
                                 double elevation_mask_rad, int frequencies, double phase_sigma_m);

// Why a fix is wrong, from its offset against the oracle and the base's motion.
enum class WrongFixCause { kNone, kInteger, kStaleBase };
// offset_W = b_rtklib - b_oracle; v_base_W the base antenna's velocity; age_sec RTKLIB's age.
// Wrong when |offset| > threshold_m; stale base when age > 0 and the offset is within
// max(threshold, 30 %) of +v_base * age (the base phase is from where the base was `age` ago,
// its model position from where it is now).
WrongFixCause ClassifyWrongFix(const Eigen::Vector3d& offset_W, const Eigen::Vector3d& v_base_W, double age_sec,
                               double threshold_m = 0.02);

}  // namespace adt::gnss_obs

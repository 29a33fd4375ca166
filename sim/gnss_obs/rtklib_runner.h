// Runs RTKLIB's rnx2rtkp (Debian `rtklib`, 2.4.3 b34) as a program, never as linked code: the
// options file generated from the scenario, one moving-base run per antenna pair, up to `jobs`
// of them at a time, each in its own process with its output and log in the run directory.
//
// b34 pitfalls the options file avoids (measured): enum values must be numbers (text such as
// "l1+l2" is silently ignored); pos1-navsys is a bitmask (1 GPS, 8 Galileo); broadcast
// ionosphere and Saastamoinen troposphere must be switched on or the single-point base is ~11 m
// off; the command line's -sys enables every system, so systems go through the options file.
//
//   RtklibJob job{"pair12.pos", "ant2.obs", "ant1.obs", "pair12.log"};
//   RunRnx2rtkp(program, dir, "rtklib.conf", "nav.rnx", {job}, 2);  // throws RunError
#pragma once

#include <string>
#include <vector>

#include "sim/gnss_obs/obs_options.h"

namespace adt::gnss_obs {

enum class RtklibMode { kSingle = 0, kMovingBase = 4 };

// The options file: moving base (or single point), systems, frequencies, masks, AR mode,
// ratio threshold, slip and age limits, solution format enu (rover - base in the base's local
// frame; xyz for single point), GPST week / time of week.
std::string RtklibOptionsText(const ObservationOptions& options, RtklibMode mode);

// Absolute path of `program` (PATH lookup unless it contains '/'). Throws RunError naming the
// Debian package when it is not there.
std::string FindProgram(const std::string& program);

struct RtklibJob {
  std::string pos_file;   // relative to the run directory
  std::string rover_obs;
  std::string base_obs;   // empty for single point
  std::string log_file;
  std::string label;      // "pair 1-2" (error messages)
};

// Runs every job with the working directory `dir` (relative names keep the .pos headers free of
// run-specific paths), at most `jobs` at once; returns when all have finished. Throws RunError
// with one sentence when a process cannot start, exits non-zero or writes no solution file.
// Children still running when an error is thrown are killed (RAII).
void RunRnx2rtkp(const std::string& program_path, const std::string& dir, const std::string& options_file,
                 const std::string& nav_file, const std::vector<RtklibJob>& jobs, int max_parallel);

}  // namespace adt::gnss_obs

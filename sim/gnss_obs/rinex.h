// RINEX 3.04 files for RTKLIB: the mixed GPS + Galileo navigation file of a constellation, one
// observation file per receiver, and a reader of RINEX 3 navigation files (a user's broadcast
// ephemerides instead of the synthetic ones).
//
// Layout as RINEX 3.04 prescribes and rnx2rtkp 2.4.3 b34 reads it: header labels in columns
// 61-80; observations F14.3 + LLI + signal strength; navigation values D19.12 with all seven
// broadcast-orbit lines. Times are GPST. Headers carry no wall-clock date (same inputs, same
// bytes).
//
//   WriteNavFile("run/rtklib/nav.rnx", obs.sky, obs.start);
//   WriteObsFile("run/rtklib/ant1.obs", obs, 0);
#pragma once

#include <string>

#include "sim/gnss_obs/observations.h"
#include "sim/gnss_obs/orbits.h"

namespace adt::gnss_obs {

// Text of the NAV file (header with the Klobuchar coefficients, one record per ephemeris).
std::string NavFileText(const Constellation& sky, const GpsTime& file_time);
void WriteNavFile(const std::string& path, const Constellation& sky, const GpsTime& file_time);

// Text of antenna `antenna`'s OBS file (dropped epochs left out).
std::string ObsFileText(const ObservationSet& obs, int antenna);
void WriteObsFile(const std::string& path, const ObservationSet& obs, int antenna);

// Reads the GPS and Galileo records and the GPSA/GPSB coefficients of a RINEX 3 NAV file (other
// systems are skipped). Throws InputError "file:line: ..." on anything it cannot read.
Constellation ReadNavFile(const std::string& path);
Constellation ParseNavText(const std::string& text, const std::string& source_name);

// One ephemeris per satellite: the record whose toe is nearest `start` (Galileo: at or before it,
// which RTKLIB 2.4.3 requires), within 2 hours; ordered GPS then Galileo by PRN.
Constellation SelectEphemerides(const Constellation& all, const GpsTime& start);

}  // namespace adt::gnss_obs

// Reader of NMEA 0183 position logs (one receiver per file): GGA for position, quality and
// satellites, GST for the standard deviations, RMC or ZDA for the date (GGA and GST carry only the
// UTC time of day). Every sentence's checksum is verified. Talker ids are ignored ($GP, $GN, $GA...).
//
// Quality (GGA field 6) -> status: 4 fix, 5 float, 1 and 2 single, anything else none.
// Height: ellipsoidal = altitude above the geoid + geoid separation (both GGA fields).
// Time: UTC of the sentence -> GPST with the leap seconds of core/geodesy.h. A date sentence
// applies to the epochs from its own time on; epochs before the first one take its date; a time
// of day that drops by more than 12 h without a new date is the next day.
//
//   NmeaLog log = ReadNmea("ant1.nmea");       // throws adt::InputError "file:line: ..."
//   for (const NmeaFix& f : log.fixes) use(f.gpst_sec, f.position, f.sd_neu_m, f.quality);
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/geodesy.h"

namespace adt::io {

struct NmeaFix {
  int line = 0;              // line of the GGA sentence
  double gpst_sec = 0.0;     // seconds since 1980-01-06, GPST
  GeodeticPoint position;    // ellipsoidal height
  int quality = 0;           // GGA fix quality
  int num_satellites = -1;
  double age_sec = 0.0;      // GGA age of differential corrections (0 when empty)
  bool has_sd = false;       // a GST of the same time was seen
  Eigen::Vector3d sd_neu_m = Eigen::Vector3d::Zero();  // GST latitude, longitude, altitude sigmas
};

struct NmeaLog {
  std::vector<NmeaFix> fixes;  // in file order, time strictly increasing
  int sentences = 0;
  int ignored_sentences = 0;   // valid sentences of other types (GSA, GSV, VTG, ...)
};

// True if the first non-empty line looks like an NMEA sentence ("$..." with a '*hh' checksum).
bool LooksLikeNmea(const std::string& text);
NmeaLog ParseNmea(const std::string& text, const std::string& source_name);
NmeaLog ReadNmea(const std::string& path);

}  // namespace adt::io

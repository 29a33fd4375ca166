#include "sim/gnss_obs/obs_options.h"

namespace adt::gnss_obs {

bool ObservationOptions::IsValid(std::string* why) const {
  if (!gps && !galileo) {
    *why = "track at least one of gps, galileo";
    return false;
  }
  if (drop_max_sec < drop_min_sec) {
    *why = "drop_max_sec must be >= drop_min_sec";
    return false;
  }
  for (const BodyBox& b : body) {
    for (int i = 0; i < 3; ++i) {
      if (!(b.max_m[i] > b.min_m[i])) {
        *why = "every body box needs max_m > min_m on each axis";
        return false;
      }
    }
  }
  return true;
}

Geodetic ObservationOptions::Origin() const {
  return Geodetic{origin_lat_deg * kPi / 180.0, origin_lon_deg * kPi / 180.0, origin_height_m};
}

}  // namespace adt::gnss_obs

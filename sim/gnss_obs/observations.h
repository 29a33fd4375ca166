// Raw GNSS observations of the four receivers, emulated from the truck truth: code, carrier
// phase, Doppler and C/N0 on two frequencies for every tracked GPS / Galileo satellite.
//
// Model per antenna a, satellite s, frequency f (wavelength lambda_f), at the receiver's time tag
// t (GPST, on the epoch grid) whose true measurement instant is t - dt_a(t):
//   P = rho + c (dt_a - dts) + I_f + T + m_P + e_P
//   L = (rho + c (dt_a - dts) - I_f + T + m_L + e_L) / lambda_f + N      (cycles, sign of range)
//   D = -d/dt(rho + c (dt_a - dts) - I_f + T) / lambda_f + e_D          (Hz)
// rho: geometric range with light time and Earth rotation (Sagnac) to the antenna phase centre
// on the moving body; dts: broadcast clock incl. the relativistic term; I: Klobuchar x (1 + a
// per-satellite model error), T: Saastamoinen x (1 + a shared error) -- both mostly cancel in a
// moving-base double difference; m: Gauss-Markov multipath per antenna-satellite (scaled per
// antenna: the rear ones sit near the dump body); e: white noise growing at low elevation.
// A satellite is tracked when above the tracking mask and the terrain horizon, outside every
// outage (gnss.faults.outages, e.g. an overpass zone) and not shaded by a truck-body box of
// either section (boxes move with their section, so the shade rotates with the articulation).
// Losing lock re-draws N and sets LLI; random cycle slips (rate growing with speed) jump N by
// whole (or half) cycles, LLI-flagged unless flag_slips is off. Receiver epochs may be dropped
// in gaps (the base of a pair is then stale: RTKLIB uses its last epoch, age > 0).
//
// Every random process has its own named stream ("gnss_obs/antenna3/G05/multipath", ...).
//
//   ObservationSet obs = EmulateObservations(options, inputs, truths);
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/types.h"
#include "sim/gnss/gnss_options.h"
#include "sim/gnss_obs/obs_options.h"
#include "sim/gnss_obs/orbits.h"

namespace adt::gnss_obs {

inline constexpr int kNumFreqs = 2;

// One satellite at one receiver epoch.
struct SatObservation {
  int sat_index = 0;  // into Constellation::ephemerides
  std::array<bool, kNumFreqs> has = {false, false};
  std::array<double, kNumFreqs> code_m = {0.0, 0.0};
  std::array<double, kNumFreqs> phase_cyc = {0.0, 0.0};
  std::array<double, kNumFreqs> doppler_hz = {0.0, 0.0};
  std::array<double, kNumFreqs> cn0_dbhz = {0.0, 0.0};
  std::array<std::uint8_t, kNumFreqs> lli = {0, 0};
  // Truth for the wrong-fix oracle (never written to RINEX): phase * lambda - lambda N - rho -
  // c (dt_a - dts), i.e. atmosphere + multipath + noise, m; the line of sight; the elevation.
  std::array<double, kNumFreqs> phase_error_m = {0.0, 0.0};
  Eigen::Vector3d los_ecef = Eigen::Vector3d::Zero();  // unit, antenna -> satellite
  double elevation_rad = 0.0;
};

struct ReceiverEpoch {
  bool present = true;  // false: the receiver dropped this epoch (not written)
  double clock_sec = 0.0;  // receiver clock offset dt_a at this tag
  std::vector<SatObservation> sats;  // ascending sat_index
};

struct EmulationReport {
  std::size_t epochs = 0;
  std::size_t sat_epochs = 0;         // tracked antenna-satellite epochs
  std::size_t shaded_by_body = 0;     // antenna-satellite epochs lost to the truck body
  std::size_t below_horizon = 0;      // ... to the terrain horizon or tracking mask (above 0 deg)
  std::size_t in_outage = 0;          // ... to outages (overpass)
  std::size_t slips = 0;              // random cycle slips
  std::size_t dropped_epochs = 0;     // receiver epochs dropped (all receivers)
  std::array<double, 2> mean_visible = {0.0, 0.0};  // GPS, Galileo satellites tracked by antenna 1
};

struct ObservationSet {
  Constellation sky;
  GpsTime start;        // tag of epoch 0
  double rate_hz = 10.0;
  Geodetic origin;      // W's origin; p_ecef = r0 + R p_W
  bool dual_frequency = true;
  std::array<std::vector<ReceiverEpoch>, kNumAntennas> receivers;  // [antenna][epoch]
  EmulationReport report;

  GpsTime Tag(std::size_t k) const { return start.Plus(static_cast<double>(k) / rate_hz); }
  Eigen::Vector3d ToEcef(const Eigen::Vector3d& p_W) const;
  Eigen::Matrix3d R_EcefW() const { return EnuToEcefRotation(origin); }
};

struct EmulationInputs {
  double rate_hz = 10.0;
  double noise_scale = 1.0;  // 0: noise-free (no noise, multipath, slips, drops, model errors; clocks stay)
  std::uint64_t seed = 1;
  std::vector<gnss::Outage> outages;
};

// truths[k] is the truck at epoch k (t = k / rate). Throws InputError on invalid options.
ObservationSet EmulateObservations(const ObservationOptions& options, const EmulationInputs& inputs,
                                   const std::vector<TruthSample>& truths);

}  // namespace adt::gnss_obs

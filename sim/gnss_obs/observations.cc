#include "sim/gnss_obs/observations.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "sim/gnss/gauss_markov.h"
#include "sim/gnss_obs/rinex.h"

namespace adt::gnss_obs {

Eigen::Vector3d ObservationSet::ToEcef(const Eigen::Vector3d& p_W) const {
  return GeodeticToEcef(origin) + R_EcefW() * p_W;
}

namespace {

constexpr double kDeg = kPi / 180.0;

// Geometric range from a satellite (at its transmit time) to an antenna at ECEF r_rx at true
// receive time t_rx, with Earth rotation during the light time. Returns the satellite state.
double LightTimeRange(const Ephemeris& eph, const GpsTime& t_rx, const Eigen::Vector3d& r_rx, SatState* state,
                      Eigen::Vector3d* r_sat_rot) {
  double tau = 0.075;
  Eigen::Vector3d rs;
  double range = 0.0;
  for (int i = 0; i < 4; ++i) {
    *state = SatPositionClock(eph, t_rx.Plus(-tau));
    const double a = kOmegaEarth * tau;
    rs << std::cos(a) * state->r_ecef.x() + std::sin(a) * state->r_ecef.y(),
        -std::sin(a) * state->r_ecef.x() + std::cos(a) * state->r_ecef.y(), state->r_ecef.z();
    range = (rs - r_rx).norm();
    tau = range / kSpeedOfLight;
  }
  *r_sat_rot = rs;
  return range;
}

// Slab test: does the ray p + s d (s > 0) cross the axis-aligned box?
bool RayHitsBox(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const BodyBox& box) {
  double s_min = 0.0, s_max = 1e9;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(d[i]) < 1e-12) {
      if (p[i] < box.min_m[i] || p[i] > box.max_m[i]) return false;
      continue;
    }
    double s1 = (box.min_m[i] - p[i]) / d[i], s2 = (box.max_m[i] - p[i]) / d[i];
    if (s1 > s2) std::swap(s1, s2);
    s_min = std::max(s_min, s1);
    s_max = std::min(s_max, s2);
    if (s_min > s_max) return false;
  }
  return true;
}

bool Inside(const Eigen::Vector3d& p, const BodyBox& box) {
  for (int i = 0; i < 3; ++i) {
    if (p[i] < box.min_m[i] || p[i] > box.max_m[i]) return false;
  }
  return true;
}

bool InSegment(double az_deg, const HorizonSegment& s) {
  if (s.az_from_deg <= s.az_to_deg) return az_deg >= s.az_from_deg && az_deg <= s.az_to_deg;
  return az_deg >= s.az_from_deg || az_deg <= s.az_to_deg;
}

bool InOutage(const std::vector<gnss::Outage>& outages, double t_sec, const Eigen::Vector3d& p_W) {
  for (const auto& o : outages) {
    if (o.radius_m > 0.0) {
      if (std::hypot(p_W.x() - o.center_e_m, p_W.y() - o.center_n_m) <= o.radius_m) return true;
    } else if (t_sec >= o.start_sec && t_sec < o.start_sec + o.duration_sec) {
      return true;
    }
  }
  return false;
}

double ElevationFactor(double el_rad) { return 0.5 + 0.5 / std::sin(std::max(el_rad, 5.0 * kDeg)); }

// Per antenna-satellite channel state: lock, ambiguities, multipath, and its streams.
struct Channel {
  Channel(std::uint64_t seed, const std::string& prefix, double tau_sec)
      : noise(seed, prefix + "/noise"),
        slips(seed, prefix + "/slips"),
        ambiguity(seed, prefix + "/ambiguity"),
        multipath(Eigen::Vector3d::Constant(tau_sec), RandomStream(seed, prefix + "/multipath")),
        multipath_f2(Eigen::Vector3d::Constant(tau_sec), RandomStream(seed, prefix + "/multipath_f2")) {}
  RandomStream noise, slips, ambiguity;
  gnss::GaussMarkov3 multipath;     // code f1, phase f1, code f2
  gnss::GaussMarkov3 multipath_f2;  // phase f2 (other components unused)
  bool locked = false;
  std::array<double, kNumFreqs> n_cyc = {0.0, 0.0};
};

}  // namespace

ObservationSet EmulateObservations(const ObservationOptions& options, const EmulationInputs& in,
                                   const std::vector<TruthSample>& truths) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("observation: " + why);
  if (!options.constellation.IsValid(&why)) throw InputError("observation.constellation: " + why);
  ObservationSet set;
  set.start = options.StartTime();
  set.rate_hz = in.rate_hz;
  set.origin = options.Origin();
  set.dual_frequency = options.dual_frequency;
  set.sky = options.nav_file.empty() ? MakeConstellation(options.constellation, set.start.Plus(-600.0), in.seed)
                                     : SelectEphemerides(ReadNavFile(options.nav_file), set.start);
  if (set.sky.ephemerides.empty()) throw InputError(options.nav_file + ": no GPS or Galileo ephemeris near the start time");
  const double ns = in.noise_scale;
  const double dt = 1.0 / in.rate_hz;
  const std::size_t epochs = truths.size();
  set.report.epochs = epochs;
  const Eigen::Matrix3d R = set.R_EcefW();
  const Eigen::Vector3d r0 = GeodeticToEcef(set.origin);
  const int nsat = static_cast<int>(set.sky.ephemerides.size());
  const int nfreq = options.dual_frequency ? 2 : 1;

  // Shared atmosphere errors: one ionosphere factor per satellite, one troposphere factor.
  std::vector<double> iono_factor(nsat);
  {
    RandomStream atm(in.seed, "gnss_obs/atmosphere");
    for (int s = 0; s < nsat; ++s) iono_factor[s] = 1.0 + ns * options.iono_model_error * atm.Normal();
  }
  const double tropo_factor = 1.0 + ns * options.tropo_model_error * RandomStream(in.seed, "gnss_obs/troposphere").Normal();

  for (int a = 0; a < kNumAntennas; ++a) {
    const std::string rx = "gnss_obs/antenna" + std::to_string(a + 1);
    RandomStream clock_rng(in.seed, rx + "/clock");
    // Receiver clocks are not noise: they stay when noise_scale is 0 (the self-tests need them).
    const double clock0 = clock_rng.Uniform(-1.0, 1.0) * options.clock_offset_max_sec;
    const double drift = options.clock_drift_sigma * clock_rng.Normal();
    // Receiver epoch gaps.
    std::vector<bool> present(epochs, true);
    {
      RandomStream drops(in.seed, rx + "/drops");
      const double p_start = ns > 0.0 ? options.epoch_drop_rate_per_minute / 60.0 * dt : 0.0;
      for (std::size_t k = 1; k < epochs; ++k) {
        const bool start = drops.Bernoulli(p_start);
        const double len = drops.Uniform(options.drop_min_sec, options.drop_max_sec);
        if (!start || !present[k - 1]) continue;
        const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(len * in.rate_hz)));
        for (std::size_t j = k; j < std::min(epochs, k + n); ++j) present[j] = false;
      }
    }
    std::vector<Channel> channels;
    channels.reserve(nsat);
    for (int s = 0; s < nsat; ++s) {
      channels.emplace_back(in.seed, rx + "/" + set.sky.ephemerides[s].sat.Name(), options.multipath_tau_sec);
    }
    const double mp_scale = options.multipath_scale[a] * ns;
    auto& track = set.receivers[a];
    track.resize(epochs);
    for (std::size_t k = 0; k < epochs; ++k) {
      const TruthSample& truth = truths[k];
      const std::size_t k0 = k > 0 ? k - 1 : 0, k1 = std::min(epochs - 1, k + 1);
      const Eigen::Vector3d v_W =
          k1 > k0 ? Eigen::Vector3d((truths[k1].p_WA_W[a] - truths[k0].p_WA_W[a]) / ((k1 - k0) * dt))
                  : Eigen::Vector3d::Zero();
      const GpsTime tag = set.Tag(k);
      const double tag_rel = static_cast<double>(k) * dt;
      const double clock = clock0 + drift * tag_rel;
      // The antenna at the true measurement instant (tag - clock), ECEF.
      const Eigen::Vector3d p_W = truth.p_WA_W[a] - v_W * clock;
      const Eigen::Vector3d r_rx = r0 + R * p_W;
      const Eigen::Vector3d v_rx = R * v_W;
      const GpsTime t_true = tag.Plus(-clock);
      const Geodetic g = EcefToGeodetic(r_rx);
      const bool outage = InOutage(in.outages, truth.t_sec, truth.p_WA_W[a]);
      // Antenna in both section frames, for the body shade.
      const Eigen::Isometry3d X_FW = truth.X_WF.inverse(), X_RW = truth.X_WR.inverse();
      ReceiverEpoch& ep = track[k];
      ep.present = present[k];
      ep.clock_sec = clock;
      if (!ep.present) ++set.report.dropped_epochs;
      for (int s = 0; s < nsat; ++s) {
        const Ephemeris& eph = set.sky.ephemerides[s];
        Channel& ch = channels[s];
        // Draw every epoch whatever happens, so streams never depend on visibility.
        ch.multipath.Step(dt);
        ch.multipath_f2.Step(dt);
        std::array<double, 6> white;
        for (double& w : white) w = ch.noise.Normal();
        const double slip_u = ch.slips.Uniform();
        const double slip_f = ch.slips.Uniform();
        const double slip_n = ch.slips.Uniform();
        const double slip_half = ch.slips.Uniform();
        const bool system_on = eph.sat.system == GnssSystem::kGps ? options.gps : options.galileo;
        if (!system_on) continue;
        SatState st;
        Eigen::Vector3d rs;
        const double rho = LightTimeRange(eph, t_true, r_rx, &st, &rs);
        const Eigen::Vector3d los = (rs - r_rx) / rho;
        double az, el;
        AzimuthElevation(g, los, &az, &el);
        bool tracked = el >= options.tracking_mask_deg * kDeg;
        if (tracked) {
          for (const auto& seg : options.horizon) {
            if (InSegment(az / kDeg, seg) && el < seg.elevation_deg * kDeg) tracked = false;
          }
          if (!tracked) ++set.report.below_horizon;
        }
        if (tracked && outage) {
          tracked = false;
          ++set.report.in_outage;
        }
        if (tracked) {
          const Eigen::Vector3d d_W = R.transpose() * los;
          for (const BodyBox& box : options.body) {
            const Eigen::Isometry3d& X_SW = box.section == BodySection::kFront ? X_FW : X_RW;
            const Eigen::Vector3d p_S = X_SW * truth.p_WA_W[a];
            if (Inside(p_S, box)) continue;
            if (RayHitsBox(p_S, X_SW.linear() * d_W, box)) {
              tracked = false;
              ++set.report.shaded_by_body;
              break;
            }
          }
        }
        if (!tracked) {
          ch.locked = false;
          continue;
        }
        SatObservation ob;
        ob.sat_index = s;
        ob.los_ecef = los;
        ob.elevation_rad = el;
        std::array<std::uint8_t, kNumFreqs> lli = {0, 0};
        if (!ch.locked) {
          // (Re)acquisition: fresh ambiguities, loss of lock flagged.
          for (int f = 0; f < kNumFreqs; ++f) {
            ch.n_cyc[f] = std::round(ch.ambiguity.Uniform(-2e6, 2e6)) + 1e7;
            lli[f] = 1;
          }
          ch.locked = true;
        } else if (ns > 0.0 && options.slip_rate_per_hour > 0.0) {
          const double p = options.slip_rate_per_hour / 3600.0 * dt *
                           (1.0 + options.slip_speed_gain_per_mps * std::fabs(truth.speed_mps));
          if (slip_u < p) {
            const int f = std::min(nfreq - 1, static_cast<int>(slip_f * nfreq));
            double cycles = slip_n < 0.5 ? -(1.0 + std::floor(slip_n * 2.0 * options.max_slip_cycles))
                                  : 1.0 + std::floor((slip_n - 0.5) * 2.0 * options.max_slip_cycles);
            if (slip_half < options.half_cycle_probability) cycles = cycles > 0 ? 0.5 : -0.5;
            ch.n_cyc[f] += cycles;
            if (options.flag_slips) lli[f] = 1;
            ++set.report.slips;
          }
        }
        // Range rate by a central difference of the full light-time range (includes Sagnac).
        const double h = 1e-3;
        SatState st_p, st_m;
        Eigen::Vector3d rs_p, rs_m;
        const double rho_p = LightTimeRange(eph, t_true.Plus(h), r_rx + v_rx * h, &st_p, &rs_p);
        const double rho_m = LightTimeRange(eph, t_true.Plus(-h), r_rx - v_rx * h, &st_m, &rs_m);
        const double rho_dot = (rho_p - rho_m) / (2.0 * h);
        const double clock_term = kSpeedOfLight * (clock - st.clock_sec);
        const double clock_rate = kSpeedOfLight * (drift - st.clock_drift);
        auto iono_at = [&](const GpsTime& t, double az_a, double el_a) {
          return KlobucharDelayM(t, g, az_a, el_a, set.sky.klobuchar) * iono_factor[s];
        };
        const double iono_l1 = iono_at(t_true, az, el);
        const double tropo = SaastamoinenDelayM(g, el) * tropo_factor;
        // The atmosphere's rate belongs in the Doppler too (it is the carrier's rate): low
        // satellites' mapping functions change by cm/s.
        double az_p, el_p, az_m, el_m;
        AzimuthElevation(g, rs_p - (r_rx + v_rx * h), &az_p, &el_p);
        AzimuthElevation(g, rs_m - (r_rx - v_rx * h), &az_m, &el_m);
        const double iono_rate = (iono_at(t_true.Plus(h), az_p, el_p) - iono_at(t_true.Plus(-h), az_m, el_m)) / (2.0 * h);
        const double tropo_rate = (SaastamoinenDelayM(g, el_p) - SaastamoinenDelayM(g, el_m)) * tropo_factor / (2.0 * h);
        const double ef = ElevationFactor(el);
        const Eigen::Vector3d mp1 = ch.multipath.unit(), mp2 = ch.multipath_f2.unit();
        for (int f = 0; f < nfreq; ++f) {
          const double lambda = WavelengthM(eph.sat.system, f);
          const double ratio = kFreqL1 / CarrierHz(eph.sat.system, f);
          const double iono = iono_l1 * ratio * ratio;
          const double mp_code = mp_scale * options.multipath_code_sigma_m * ef * (f == 0 ? mp1.x() : mp1.z());
          const double mp_phase = mp_scale * options.multipath_phase_sigma_m * ef * (f == 0 ? mp1.y() : mp2.x());
          const double e_code = ns * options.code_sigma_m * ef * white[3 * f];
          const double e_phase = ns * options.phase_sigma_m * ef * white[3 * f + 1];
          const double e_dopp = ns * options.doppler_sigma_hz * white[3 * f + 2];
          ob.has[f] = true;
          ob.code_m[f] = rho + clock_term + iono + tropo + mp_code + e_code;
          ob.phase_error_m[f] = -iono + tropo + mp_phase + e_phase;
          ob.phase_cyc[f] = (rho + clock_term + ob.phase_error_m[f]) / lambda + ch.n_cyc[f];
          ob.doppler_hz[f] = -(rho_dot + clock_rate - iono_rate * ratio * ratio + tropo_rate) / lambda + e_dopp;
          ob.cn0_dbhz[f] = std::round(options.cn0_zenith_dbhz - 18.0 * (1.0 - std::sin(el)) - (f == 1 ? 3.0 : 0.0));
          ob.lli[f] = lli[f];
        }
        ep.sats.push_back(ob);
        ++set.report.sat_epochs;
        if (a == 0) set.report.mean_visible[static_cast<int>(eph.sat.system)] += 1.0;
      }
    }
  }
  if (epochs > 0) {
    for (double& m : set.report.mean_visible) m /= static_cast<double>(epochs);
  }
  return set;
}

}  // namespace adt::gnss_obs

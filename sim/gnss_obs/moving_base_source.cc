#include "sim/gnss_obs/moving_base_source.h"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"
#include "core/stats.h"
#include "io/rtklib_pos.h"
#include "sim/gnss_obs/oracle.h"
#include "sim/gnss_obs/rinex.h"
#include "sim/gnss_obs/rtklib_runner.h"

namespace adt::gnss_obs {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Removes the run directory on scope exit unless the files are to be kept.
class DirectoryGuard {
 public:
  DirectoryGuard(std::string dir, bool keep) : dir_(std::move(dir)), keep_(keep) {}
  ~DirectoryGuard() {
    if (!keep_) {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    }
  }

 private:
  std::string dir_;
  bool keep_;
};

constexpr double kDeg = kPi / 180.0;

}  // namespace

std::string ObsFileName(int antenna) { return "ant" + std::to_string(antenna + 1) + ".obs"; }
std::string PosFileName(int pair) {
  return "pair" + std::to_string(kPairs[pair].base + 1) + std::to_string(kPairs[pair].rover + 1) + ".pos";
}

std::string ObservationMovingBase::BriefReport() const {
  std::ostringstream os;
  os << "observation-level moving base (rnx2rtkp): " << emulation.epochs << " epochs, " << emulation.slips
     << " slips, " << emulation.dropped_epochs << " dropped receiver epochs, mean tracked by antenna 1: GPS "
     << emulation.mean_visible[0] << ", Galileo " << emulation.mean_visible[1] << "\n";
  for (int m = 0; m < kNumPairs; ++m) {
    const PairSummary& p = pairs[m];
    const double n = std::max<std::size_t>(1, p.epochs);
    os << "  pair " << PairLabel(m) << ": fix " << 100.0 * p.fix / n << " %, float " << 100.0 * p.float_ / n
       << " %, none " << 100.0 * p.none / n << " %, wrong fixes " << p.wrong_integer << " integer + " << p.wrong_stale
       << " stale-base epochs in " << p.spans << " spans (max " << p.max_wrong_m << " m)";
    if (!p.correct_fix_error_W[0].empty()) {
      os << "; correct fixes RMS E/N/U " << 1e3 * ComputeStats(p.correct_fix_error_W[0]).rms << " / "
         << 1e3 * ComputeStats(p.correct_fix_error_W[1]).rms << " / " << 1e3 * ComputeStats(p.correct_fix_error_W[2]).rms
         << " mm";
    }
    if (!p.correct_fix_vs_oracle_m.empty()) {
      os << ", |fix - oracle| p99 " << 1e3 * Percentile(p.correct_fix_vs_oracle_m, 0.99) << " mm";
    }
    os << ", printed covariance indefinite on " << p.indefinite_covariance << " epochs\n";
  }
  os << "  timing: emulate " << timing.emulate_sec << " s, RINEX " << timing.rinex_sec << " s, rnx2rtkp "
     << timing.rtklib_sec << " s, parse + oracle " << timing.parse_sec << " s\n";
  return os.str();
}

ObservationMovingBase RunObservationMovingBase(const ObservationOptions& options, const EmulationInputs& inputs,
                                               const std::vector<TruthSample>& truths,
                                               const ObservationRunOptions& run) {
  if (inputs.rate_hz > 20.0) throw InputError("observation-level moving base: gnss.rate_hz must be <= 20 (RTKLIB matches rover and base tags within 25 ms)");
  const std::string program = FindProgram(options.rtklib.program);
  std::error_code ec;
  fs::create_directories(run.dir, ec);
  if (ec) throw RunError("cannot create '" + run.dir + "': " + ec.message());
  DirectoryGuard guard(run.dir, options.rtklib.keep_files);
  ObservationMovingBase out;

  auto t0 = Clock::now();
  const ObservationSet obs = EmulateObservations(options, inputs, truths);
  out.emulation = obs.report;
  out.timing.emulate_sec = Since(t0);

  t0 = Clock::now();
  const fs::path dir(run.dir);
  WriteNavFile((dir / "nav.rnx").string(), obs.sky, obs.start);
  for (int a = 0; a < kNumAntennas; ++a) WriteObsFile((dir / ObsFileName(a)).string(), obs, a);
  WriteFileAtomic((dir / "rtklib.conf").string(), RtklibOptionsText(options, RtklibMode::kMovingBase));
  out.timing.rinex_sec = Since(t0);

  t0 = Clock::now();
  std::vector<RtklibJob> jobs;
  for (int m = 0; m < kNumPairs; ++m) {
    const std::string stem = PosFileName(m).substr(0, 6);
    jobs.push_back({PosFileName(m), ObsFileName(kPairs[m].rover), ObsFileName(kPairs[m].base), stem + ".log",
                    "pair " + std::string(PairLabel(m))});
  }
  RunRnx2rtkp(program, run.dir, "rtklib.conf", "nav.rnx", jobs, run.jobs);
  out.timing.rtklib_sec = Since(t0);

  t0 = Clock::now();
  const std::size_t epochs = truths.size();
  out.baselines.assign(epochs, {});
  out.errors.assign(epochs, {});
  const Eigen::Matrix3d R_WE = obs.R_EcefW().transpose();
  const double floor2 = run.reported_sigma_floor_m * run.reported_sigma_floor_m;
  const double t_start = obs.start.week * kSecondsPerWeek + obs.start.tow_sec;
  const int nfreq = options.dual_frequency ? 2 : 1;
  const double dt = 1.0 / inputs.rate_hz;
  std::uint32_t next_id = kObservationFaultIdBase;
  for (int m = 0; m < kNumPairs; ++m) {
    const int base = kPairs[m].base, rover = kPairs[m].rover;
    PairSummary& sum = out.pairs[m];
    sum.epochs = epochs;
    for (std::size_t k = 0; k < epochs; ++k) {
      out.errors[k][m].true_value = truths[k].p_WA_W[rover] - truths[k].p_WA_W[base];
    }
    const io::PosFile pos = io::ReadRtklibPos((dir / PosFileName(m)).string());
    if (pos.format != io::PosFormat::kEnu) {
      throw InputError((dir / PosFileName(m)).string() + ": expected an e/n/u-baseline solution file");
    }
    for (const io::PosRecord& r : pos.records) {
      const double t = r.gps_week * kSecondsPerWeek + r.tow_sec;
      const long long k_signed = std::llround((t - t_start) * inputs.rate_hz);
      if (k_signed < 0 || k_signed >= static_cast<long long>(epochs)) continue;
      const std::size_t k = static_cast<std::size_t>(k_signed);
      if (std::fabs(t - t_start - k * dt) > 0.25 * dt) continue;
      BaselineSolution& b = out.baselines[k][m];
      b.status = r.q == io::kPosQFix ? FixStatus::kFix : r.q == io::kPosQFloat ? FixStatus::kFloat : FixStatus::kNone;
      if (b.status == FixStatus::kNone) continue;
      const Geodetic g_base = EcefToGeodetic(obs.ToEcef(truths[k].p_WA_W[base]));
      const Eigen::Matrix3d R_WEnu = R_WE * EnuToEcefRotation(g_base);
      b.b_W = R_WEnu * r.value;
      Eigen::Matrix3d cov = r.Covariance();
      for (int i = 0; i < 3; ++i) cov(i, i) = std::max(cov(i, i), floor2);
      // Beyond the sigma floor every emulated receiver applies, RTKLIB's printed covariance goes on
      // as printed, indefinite or not (30 % of good open-sky fixes): the estimator's one input rule
      // (SqrtInformation) repairs it, as for an imported .pos file.
      if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::EigenvaluesOnly).eigenvalues()(0) < 0.0) {
        ++sum.indefinite_covariance;
      }
      b.cov_W = R_WEnu * cov * R_WEnu.transpose();
      b.num_satellites = r.ns;
      b.age_sec = r.age_sec;
      b.ratio = r.ratio;
    }
    // Oracle and stamping, in time order so that spans get consecutive ids.
    WrongFixCause prev = WrongFixCause::kNone;
    std::uint32_t span_id = 0;
    for (std::size_t k = 0; k < epochs; ++k) {
      const BaselineSolution& b = out.baselines[k][m];
      InjectedError& e = out.errors[k][m];
      WrongFixCause cause = WrongFixCause::kNone;
      if (b.status == FixStatus::kNone) {
        ++sum.none;
      } else {
        e.total = b.b_W - e.true_value;
        if (b.status == FixStatus::kFloat) {
          ++sum.float_;
        } else {
          ++sum.fix;
          const OracleResult o = OracleBaselineError(obs, base, rover, k, options.rtklib.elevation_mask_deg * kDeg, nfreq,
                                                     options.rtklib.phase_sigma_m);
          e.white = o.delta_W;
          const Eigen::Vector3d offset = e.total - o.delta_W;
          const std::size_t k0 = k > 0 ? k - 1 : 0, k1 = std::min(epochs - 1, k + 1);
          const Eigen::Vector3d v_base =
              k1 > k0 ? Eigen::Vector3d((truths[k1].p_WA_W[base] - truths[k0].p_WA_W[base]) / ((k1 - k0) * dt))
                      : Eigen::Vector3d::Zero();
          cause = o.valid ? ClassifyWrongFix(offset, v_base, std::isfinite(b.age_sec) ? b.age_sec : 0.0)
                          : WrongFixCause::kNone;
          if (cause == WrongFixCause::kNone) {
            for (int i = 0; i < 3; ++i) sum.correct_fix_error_W[i].push_back(e.total[i]);
            if (o.valid) sum.correct_fix_vs_oracle_m.push_back(offset.norm());
          } else {
            e.fault = offset;
            e.is_wrong_fix = true;
            e.fault_kind = cause == WrongFixCause::kInteger ? FaultKind::kPairWrongFix : FaultKind::kStaleBase;
            (cause == WrongFixCause::kInteger ? sum.wrong_integer : sum.wrong_stale) += 1;
            sum.max_wrong_m = std::max(sum.max_wrong_m, offset.norm());
          }
        }
      }
      if (cause != WrongFixCause::kNone) {
        if (cause != prev) {
          span_id = next_id++;
          ++sum.spans;
        }
        e.fault_id = span_id;
      }
      prev = cause;
    }
  }
  out.timing.parse_sec = Since(t0);
  return out;
}

}  // namespace adt::gnss_obs

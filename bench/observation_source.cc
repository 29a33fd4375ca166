#include "bench/observation_source.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/csv.h"
#include "core/stats.h"
#include "sim/gnss/gnss_emulator.h"
#include "sim/truck/truck_simulation.h"

namespace adt::bench {

bool UsesObservationLevel(const Scenario& scenario) {
  return scenario.gnss.moving_base.source == gnss::MovingBaseSource::kRtklib;
}

gnss_obs::ObservationMovingBase ObservationMovingBaseOf(const Scenario& scenario, const std::vector<TruthSample>& truths,
                                                        const std::string& rtklib_dir, int jobs) {
  gnss_obs::EmulationInputs in;
  in.rate_hz = scenario.gnss.rate_hz;
  in.noise_scale = scenario.gnss.noise_scale;
  in.seed = scenario.seed;
  in.outages = scenario.gnss.faults.outages;
  gnss_obs::ObservationRunOptions run;
  run.dir = rtklib_dir;
  run.jobs = jobs;
  run.reported_sigma_floor_m = scenario.gnss.reported_sigma_floor_m;
  return gnss_obs::RunObservationMovingBase(scenario.observation, in, truths, run);
}

namespace {

// Moving-base statistics of one source over a run.
struct SourceStats {
  std::size_t epochs = 0, fix = 0, float_ = 0, wrong = 0, stale = 0;
  std::vector<double> err[3];     // correct fixes, E N U
  std::vector<double> wrong_m;    // |fault| of wrong fixes
};

void Add(SourceStats* st, const BaselineSolution& b, const InjectedError& e) {
  ++st->epochs;
  if (b.status == FixStatus::kFloat) ++st->float_;
  if (b.status != FixStatus::kFix) return;
  ++st->fix;
  if (e.is_wrong_fix) {
    ++st->wrong;
    if (e.fault_kind == FaultKind::kStaleBase) ++st->stale;
    st->wrong_m.push_back((b.b_W - e.true_value).norm());
  } else {
    for (int i = 0; i < 3; ++i) st->err[i].push_back(b.b_W[i] - e.true_value[i]);
  }
}

std::string Row(const std::string& label, const SourceStats& st) {
  auto pct = [](std::size_t a, std::size_t b) { return b > 0 ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 0.0; };
  auto sd = [](const std::vector<double>& v) { return v.size() > 1 ? 1e3 * ComputeStats(v).std : 0.0; };
  auto pc = [](const std::vector<double>& v, double q) { return v.empty() ? 0.0 : Percentile(v, q); };
  char buf[512];
  std::snprintf(buf, sizeof(buf), "| %s | %.1f | %.1f | %.1f | %.2f / %.2f / %.2f | %.2f | %.3f / %.3f / %.3f | %.2f |\n",
                label.c_str(), pct(st.fix, st.epochs), pct(st.float_, st.epochs),
                pct(st.epochs - st.fix - st.float_, st.epochs), sd(st.err[0]), sd(st.err[1]), sd(st.err[2]),
                pct(st.wrong, st.fix), pc(st.wrong_m, 0.5), pc(st.wrong_m, 0.95), pc(st.wrong_m, 1.0),
                pct(st.stale, st.fix));
  return buf;
}

}  // namespace

std::string ObservationCalibrationReport(const Scenario& scenario, const std::string& out_dir, int jobs) {
  std::filesystem::create_directories(out_dir);
  const std::size_t epochs =
      static_cast<std::size_t>(std::floor(scenario.duration_sec * scenario.gnss.rate_hz + 1e-9)) + 1;
  std::vector<TruthSample> truths;
  truths.reserve(epochs);
  sim::TruckSimulation truck(scenario.truck, scenario.terrain, scenario.route);
  for (std::size_t k = 0; k < epochs; ++k) {
    const double t = static_cast<double>(k) / scenario.gnss.rate_hz;
    truck.AdvanceTo(t);
    truths.push_back(truck.Truth());
    truths.back().t_sec = t;
  }
  std::array<SourceStats, kNumPairs + 1> emulated, observed;
  {
    gnss::GnssEmulator emulator(scenario.gnss, scenario.seed);
    GnssEpoch epoch;
    GnssErrorTruth errors;
    for (const TruthSample& truth : truths) {
      emulator.Measure(truth, &epoch, &errors);
      for (int m = 0; m < kNumPairs; ++m) {
        Add(&emulated[m], epoch.moving_base[m], errors.moving_base[m]);
        Add(&emulated[kNumPairs], epoch.moving_base[m], errors.moving_base[m]);
      }
    }
  }
  const gnss_obs::ObservationMovingBase mb =
      ObservationMovingBaseOf(scenario, truths, (std::filesystem::path(out_dir) / kRtklibDir).string(), jobs);
  for (std::size_t k = 0; k < epochs; ++k) {
    for (int m = 0; m < kNumPairs; ++m) {
      Add(&observed[m], mb.baselines[k][m], mb.errors[k][m]);
      Add(&observed[kNumPairs], mb.baselines[k][m], mb.errors[k][m]);
    }
  }
  std::ostringstream os;
  os << "# Moving-base calibration: " << scenario.name << "\n\n"
     << "Same trajectory and seed through the solution-level emulator (`gnss.moving_base` defaults of this scenario) "
        "and the observation level (rnx2rtkp on emulated observations). sigma: standard deviation of correct fixes "
        "against truth; wrong: % of fixed epochs the oracle (or the scripted fault) marks wrong; size: |error| of "
        "wrong fixes p50 / p95 / max; stale: % of fixed epochs wrong because of an old base epoch.\n\n"
     << "| source, pair | fix % | float % | none % | sigma E / N / U mm | wrong % | size p50 / p95 / max m | stale % |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (int m = 0; m <= kNumPairs; ++m) {
    const std::string pair = m < kNumPairs ? std::string(PairLabel(m)) : std::string("all");
    os << Row("emulated " + pair, emulated[m]) << Row("rtklib " + pair, observed[m]);
  }
  os << "\n```\n" << mb.BriefReport() << "```\n";
  WriteFileAtomic((std::filesystem::path(out_dir) / "calibration.md").string(), os.str());
  return os.str();
}

}  // namespace adt::bench

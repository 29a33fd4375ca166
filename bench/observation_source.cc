#include "bench/observation_source.h"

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

}  // namespace adt::bench

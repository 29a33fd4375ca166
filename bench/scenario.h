// A scenario: every option of one run, as plain structs with in-class defaults, one per module.
// YAML keys equal field names (bench/yaml_fields.h); `scenarios/README.md` documents each key.
//
//   Scenario s = LoadScenarioFile("scenarios/figure8.yaml");   // throws adt::InputError
//   std::string resolved = ResolvedScenarioYaml(s);             // every default filled in
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bench/eval/road_metrics.h"
#include "core/fields.h"
#include "estimator/estimator_options.h"
#include "render/figures.h"
#include "sim/gnss/gnss_options.h"
#include "sim/gnss_obs/obs_options.h"
#include "sim/truck/route_follower.h"
#include "sim/truck/truck_options.h"

namespace YAML {
class Node;
}

namespace adt::bench {

// Which of the paper's tables the report uses.
enum class TableKind { kAuto, kStatic, kKinematic };
inline constexpr std::array<EnumName<TableKind>, 3> kTableKindNames = {
    {{TableKind::kAuto, "auto"}, {TableKind::kStatic, "static"}, {TableKind::kKinematic, "kinematic"}}};
inline std::span<const EnumName<TableKind>> EnumNames(TableKind) { return kTableKindNames; }

struct OutputOptions {
  std::string dir = "results";    // parent directory; the run goes to <dir>/<scenario name>
  bool write_truth = true;         // truth.csv
  bool write_gnss = true;          // gnss.csv and gnss_errors.csv
  bool write_estimates = true;     // estimates.csv
  bool plots = true;               // plots/*.png
  TableKind table = TableKind::kAuto;  // auto: static route -> Table 1 (std), else Table 2 (RMS)
  double progress_interval_sec = 0.5;  // terminal progress refresh (wall time)
  // The figures of longer runs use every k-th epoch so that at most this many are kept in memory
  // (a 60-minute run would otherwise hold ~500 MB for its figures). 0 keeps every epoch.
  int plot_max_epochs = 6001;
  // Figure layout. SVG is opt-in here: a 10-minute run's scatter makes multi-MB SVG files.
  render::FigureOptions figures = [] {
    render::FigureOptions f;
    f.write_svg = false;
    return f;
  }();

  template <class V>
  void VisitFields(V& v) {
    v("dir", dir, Field("", "parent directory of the run's results (overridden by --out)"));
    v("write_truth", write_truth, Field("", "write truth.csv"));
    v("write_gnss", write_gnss, Field("", "write gnss.csv and gnss_errors.csv"));
    v("write_estimates", write_estimates, Field("", "write estimates.csv"));
    v("plots", plots, Field("", "render plots/*.png (off-screen)"));
    v("table", table, Field("", "paper table layout of the report: auto picks static for the static route"));
    v("progress_interval_sec", progress_interval_sec, Field("s", "terminal progress refresh interval").Positive());
    v("plot_max_epochs", plot_max_epochs,
      Field("-", "figures of longer runs use every k-th epoch to keep at most this many in memory; 0 = all").Min(0));
    v("figures", figures, Field("", "figure size, fonts, 3-D view instants (joint_height_m is taken from the truck)"));
  }
};

// What the route follower steers on (closed loop), its safety reaction, and the corridors of the
// road metrics. `truth` is the follower on the truck's own pose at every physics step (open loop,
// the default); a method's name closes the loop on that method's estimate, delivered at the GNSS
// rate with `latency_epochs` of latency (scenarios/README.md, "Closed loop").
struct ControlOptions {
  std::string feedback = "truth";
  int latency_epochs = 1;
  sim::ClosedLoopOptions follower;
  eval::RoadMetricsOptions road;

  template <class V>
  void VisitFields(V& v) {
    v("feedback", feedback,
      Field("", "what the route follower steers on: truth (open loop) or the name of a method in estimator.methods"));
    v("latency_epochs", latency_epochs,
      Field("-", "closed loop: the estimate of epoch k reaches the follower at epoch k + latency_epochs").Range(0, 100));
    follower.VisitFields(v);  // flat under control.
    road.VisitFields(v);
  }
  bool IsValid(std::string* why) const { return road.IsValid(why); }
};

struct Scenario {
  std::string name = "scenario";  // run name: results go to <output.dir>/<name>
  std::string description;
  std::uint64_t seed = 1;         // every random stream derives from it and its name
  double duration_sec = 600.0;    // simulated time
  sim::TruckOptions truck;
  sim::TerrainOptions terrain;
  sim::RouteOptions route;
  gnss::GnssOptions gnss;
  gnss_obs::ObservationOptions observation;  // used when gnss.moving_base.source is rtklib
  est::EstimatorOptions estimator;
  OutputOptions output;
  ControlOptions control;

  template <class V>
  void VisitFields(V& v) {
    v("name", name, Field("", "run name; results go to <output.dir>/<name>"));
    v("description", description, Field("", "free text for the report"));
    v("seed", seed, Field("", "scenario seed: every random stream is derived from it and the stream's name"));
    v("duration_sec", duration_sec, Field("s", "simulated time").Positive().Max(86400.0));
    v("truck", truck, Field("", "truck geometry, actuators, physics"));
    v("terrain", terrain, Field("", "ground"));
    v("route", route, Field("", "path and speed"));
    v("gnss", gnss, Field("", "GNSS emulator"));
    v("observation", observation,
      Field("", "observation-level GNSS and RTKLIB (used when gnss.moving_base.source is rtklib; docs/OBSERVATION.md)"));
    v("estimator", estimator, Field("", "estimation methods"));
    v("output", output, Field("", "what to write"));
    v("control", control, Field("", "closed loop (what the route follower steers on), safety reaction, road corridors"));
  }
  bool IsValid(std::string* why) const;
};

// Loads and validates a scenario file. `overrides` are "key.path=value" strings (value in YAML
// syntax) applied on top of the file before validation, e.g. "gnss.clas.shared_fraction=0"; a key
// given twice is an error (one would silently win). Validation is the whole of it: keys, ranges,
// IsValid of every struct, names used in paths, and ValidateScenario, so what loads also runs.
Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario LoadScenarioText(const std::string& text, const std::string& source_name,
                          const std::vector<std::string>& overrides = {});
// Sets `key.path` (dots between map keys) in a YAML tree to `value_yaml`; throws InputError.
void ApplyOverride(YAML::Node& root, const std::string& assignment, const std::string& source_name);

// The checks that span modules: what the truck simulation, the GNSS emulator and the estimators
// reject when they are built (nothing is stepped), method names (distinct, safe in file names and
// CSV cells) and the figure size. InputError "<key.path>: <why>" (LoadScenario* add file:line).
void ValidateScenario(const Scenario& scenario);
// The largest figure the bench renders (width_px x height_px); a canvas holds 4 bytes a pixel.
inline constexpr double kMaxFigurePixels = 16e6;

// The resolved scenario: every field, defaults filled in, as YAML that reloads to the same values.
std::string ResolvedScenarioYaml(const Scenario& scenario);
// The Markdown table of every key (for scenarios/README.md and `adtbench schema`).
std::string ScenarioSchemaMarkdown();
// The table kind the report uses for this scenario (resolves kAuto).
TableKind ResolveTableKind(const Scenario& scenario);

}  // namespace adt::bench

#include "test/conformance/conformance_cells.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "bench/eval/run_files.h"
#include "bench/pipeline.h"
#include "core/angles.h"
#include "core/csv.h"
#include "core/error.h"
#include "render/figures.h"
#include "render/image.h"
#include "sim/truck/route.h"

namespace adt::conformance {
namespace fs = std::filesystem;
namespace {

constexpr double kDurationSec = 40.0;
constexpr double kStaticDurationSec = 20.0;
const std::vector<RouteCase> kRoutes = {RouteCase::kStatic180,     RouteCase::kStraight0,
                                        RouteCase::kStraight90,    RouteCase::kStraightMinus90,
                                        RouteCase::kStraight180,   RouteCase::kCircleAtLimit,
                                        RouteCase::kFigure8,       RouteCase::kWaypointsAcross180};
const std::vector<TerrainCase> kTerrains = {TerrainCase::kFlat, TerrainCase::kUp15, TerrainCase::kDown15,
                                            TerrainCase::kCrossfall25, TerrainCase::kHeightfield};
const std::vector<double> kRates = {1.0, 3.0, 20.0, 50.0};
const std::vector<double> kSpeeds = {0.3, 2.8, 12.0};

const char* RouteName(RouteCase r) {
  switch (r) {
    case RouteCase::kStatic180: return "static180";
    case RouteCase::kStraight0: return "straight0";
    case RouteCase::kStraight90: return "straight90";
    case RouteCase::kStraightMinus90: return "straight-90";
    case RouteCase::kStraight180: return "straight180";
    case RouteCase::kCircleAtLimit: return "circle_limit";
    case RouteCase::kFigure8: return "figure8";
    case RouteCase::kWaypointsAcross180: return "waypoints180";
  }
  return "?";
}

const char* TerrainName(TerrainCase t) {
  switch (t) {
    case TerrainCase::kFlat: return "flat";
    case TerrainCase::kUp15: return "up15";
    case TerrainCase::kDown15: return "down15";
    case TerrainCase::kCrossfall25: return "crossfall25";
    case TerrainCase::kHeightfield: return "heightfield";
  }
  return "?";
}

double RouteHeadingDeg(RouteCase r) {
  switch (r) {
    case RouteCase::kStatic180: return 180.0;
    case RouteCase::kStraight90: return 90.0;
    case RouteCase::kStraightMinus90: return -90.0;
    case RouteCase::kStraight180: return 180.0;
    case RouteCase::kWaypointsAcross180: return 180.0;
    default: return 0.0;
  }
}

// Radius whose steady articulation is 78 % of the limit (the simulation accepts up to 80 %).
double CircleAtLimitRadius(const sim::TruckOptions& truck) {
  const double gamma = 0.78 * DegToRad(truck.articulation.limit_deg);
  return 1.0 / sim::CurvatureForArticulation(gamma, truck.geometry.l_f_m, truck.geometry.l_r_m);
}

double RadiusOf(const Cell& cell, const sim::TruckOptions& truck) {
  if (cell.route == RouteCase::kCircleAtLimit) return CircleAtLimitRadius(truck);
  if (cell.route == RouteCase::kFigure8) return sim::RouteOptions{}.figure8_lobe_radius_m;
  return std::numeric_limits<double>::infinity();
}

bool IsStatic(const Cell& cell) { return cell.route == RouteCase::kStatic180; }

double SettleSec(const Cell& cell) { return 10.0 + cell.speed_mps / sim::DriveOptions{}.max_accel_mps2; }

std::string Fmt(double x) {
  std::ostringstream os;
  os.precision(4);
  os << x;
  return os.str();
}

}  // namespace

std::string Cell::Name() const {
  std::ostringstream os;
  os << RouteName(route) << "_" << TerrainName(terrain) << "_" << rate_hz << "hz";
  if (route != RouteCase::kStatic180) os << "_" << speed_mps << "mps";
  std::string s = os.str();
  std::replace(s.begin(), s.end(), '.', 'p');
  std::replace(s.begin(), s.end(), '-', 'm');
  return s;
}

Expectation ExpectationOf(const Cell& cell) {
  const sim::TruckOptions truck;
  const double lateral_g = cell.speed_mps * cell.speed_mps / RadiusOf(cell, truck) / 9.81;
  const bool steep = cell.terrain == TerrainCase::kCrossfall25 || cell.terrain == TerrainCase::kHeightfield;
  // Curved routes on the crossfall climb its 25 %; straights run along it (15 % is the bound).
  const bool curved_on_crossfall = cell.terrain == TerrainCase::kCrossfall25 &&
                                   (cell.route == RouteCase::kCircleAtLimit || cell.route == RouteCase::kFigure8);
  if (lateral_g > 0.3 || curved_on_crossfall || cell.terrain == TerrainCase::kHeightfield) {
    return Expectation::kHoldOrStop;
  }
  (void)steep;
  return Expectation::kHold;
}

std::vector<Cell> FullMatrix() {
  std::vector<Cell> cells;
  for (RouteCase r : kRoutes) {
    for (TerrainCase t : kTerrains) {
      for (double rate : kRates) {
        for (double v : kSpeeds) {
          if (r == RouteCase::kStatic180 && v != kSpeeds[1]) continue;  // speed means nothing parked
          Cell c;
          c.route = r;
          c.terrain = t;
          c.rate_hz = rate;
          c.speed_mps = r == RouteCase::kStatic180 ? 0.0 : v;
          cells.push_back(c);
        }
      }
    }
  }
  return cells;
}

std::vector<Cell> SampledMatrix() {
  std::vector<Cell> cells;
  int i = 0;
  for (RouteCase r : kRoutes) {
    for (TerrainCase t : kTerrains) {
      Cell c;
      c.route = r;
      c.terrain = t;
      c.rate_hz = kRates[static_cast<std::size_t>(i) % kRates.size()];
      // Rate cycles fastest, speed every four cells: twelve consecutive cells hold every pair.
      c.speed_mps = r == RouteCase::kStatic180 ? 0.0 : kSpeeds[static_cast<std::size_t>(i / 4) % kSpeeds.size()];
      c.figures = i % 5 == 0;
      cells.push_back(c);
      ++i;
    }
  }
  return cells;
}

bench::Scenario ScenarioOf(const Cell& cell) {
  bench::Scenario s;
  s.name = cell.Name();
  s.seed = 7;
  s.duration_sec = IsStatic(cell) ? kStaticDurationSec : kDurationSec;
  s.gnss.rate_hz = cell.rate_hz;
  // Pitch-aware control point: the paper's yaw-only model errs by lever arm x pitch on every
  // grade (and by ~1 cm from the tyres' static pitch on flat ground), which would hide real faults.
  s.estimator.control_point_model = est::ControlPointModel::kYawPitch;
  s.output.plots = cell.figures;
  s.output.figures.width_px = 800;
  s.output.figures.height_px = 500;
  s.output.figures.font_px = 10.0;
  s.output.figures.scene_supersample = 1;

  sim::RouteOptions& route = s.route;
  const double heading_deg = RouteHeadingDeg(cell.route);
  route.heading_deg = heading_deg;
  route.speed_mps = cell.speed_mps;
  const double length_m = cell.speed_mps * s.duration_sec + 100.0;
  switch (cell.route) {
    case RouteCase::kStatic180:
      route.kind = sim::RouteKind::kStatic;
      break;
    case RouteCase::kStraight0:
    case RouteCase::kStraight90:
    case RouteCase::kStraightMinus90:
    case RouteCase::kStraight180:
      route.kind = sim::RouteKind::kStraight;
      route.straight_length_m = length_m;
      break;
    case RouteCase::kCircleAtLimit:
      route.kind = sim::RouteKind::kCircle;
      route.circle_radius_m = CircleAtLimitRadius(s.truck);
      break;
    case RouteCase::kFigure8:
      route.kind = sim::RouteKind::kFigure8;
      break;
    case RouteCase::kWaypointsAcross180: {
      // West along the E axis, zig-zagging 2 m either side: the heading crosses +-180 deg.
      route.kind = sim::RouteKind::kWaypoints;
      for (int k = 0; k * 30.0 <= length_m + 30.0; ++k) {
        route.waypoints.push_back({-30.0 * k, k == 0 ? 0.0 : (k % 2 == 1 ? 2.0 : -2.0)});
      }
      break;
    }
  }
  sim::TerrainOptions& terrain = s.terrain;
  switch (cell.terrain) {
    case TerrainCase::kFlat:
      terrain.kind = sim::TerrainKind::kFlat;
      break;
    case TerrainCase::kUp15:
    case TerrainCase::kDown15:
      terrain.kind = sim::TerrainKind::kSlope;
      terrain.slope_grade_pct = 15.0;
      terrain.slope_direction_deg = heading_deg + (cell.terrain == TerrainCase::kDown15 ? 180.0 : 0.0);
      break;
    case TerrainCase::kCrossfall25:
      terrain.kind = sim::TerrainKind::kSlope;
      terrain.slope_grade_pct = 25.0;
      terrain.slope_direction_deg = heading_deg + 90.0;
      break;
    case TerrainCase::kHeightfield:
      terrain.kind = sim::TerrainKind::kHeightfield;
      terrain.heightfield_amplitude_m = 0.5;
      terrain.heightfield_wavelength_m = 15.0;
      break;
  }
  return s;
}

namespace {

struct Run {
  std::vector<TruthSample> truth;
  eval::MethodEstimates estimates;
  std::map<std::string, double> metrics;
};

Run ReadRun(const std::string& dir) {
  Run r;
  r.truth = eval::ReadTruthCsv(dir + "/truth.csv");
  r.estimates = eval::ReadEstimatesCsv(dir + "/estimates.csv");
  const std::string text = ReadTextFile(dir + "/" + bench::kFlatMetricsFile);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    r.metrics[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
  }
  return r;
}

// RMS of the errors against truth over valid epochs, recomputed from the CSVs (not through the
// bench's accumulators).
struct Rms {
  double heading_deg = 0, articulation_deg = 0, horizontal_m = 0, position_3d_m = 0;
};
Rms Recompute(const std::vector<TruthSample>& truth, const std::vector<StateEstimate>& est) {
  double sh = 0, sa = 0, sxy = 0, s3 = 0;
  int nh = 0, na = 0, np = 0;
  for (std::size_t k = 0; k < truth.size() && k < est.size(); ++k) {
    const StateEstimate& e = est[k];
    if (e.heading_valid) {
      const double d = RadToDeg(WrapToPi(e.heading_rad - truth[k].heading_rad));
      sh += d * d, ++nh;
    }
    if (e.articulation_valid) {
      const double d = RadToDeg(WrapToPi(e.articulation_rad - truth[k].articulation_rad));
      sa += d * d, ++na;
    }
    if (e.control_point_valid) {
      const Eigen::Vector3d d = e.p_WC_W - truth[k].p_WC_W;
      sxy += d.head<2>().squaredNorm(), s3 += d.squaredNorm(), ++np;
    }
  }
  Rms r;
  r.heading_deg = nh ? std::sqrt(sh / nh) : std::nan("");
  r.articulation_deg = na ? std::sqrt(sa / na) : std::nan("");
  r.horizontal_m = np ? std::sqrt(sxy / np) : std::nan("");
  r.position_3d_m = np ? std::sqrt(s3 / np) : std::nan("");
  return r;
}

void CheckTruth(const Cell& cell, const bench::Scenario& s, const std::vector<TruthSample>& truth, CellResult* r) {
  auto fail = [&](const std::string& what) { r->failures.push_back(what); };
  const std::size_t expected = static_cast<std::size_t>(std::floor(s.duration_sec * cell.rate_hz + 1e-9)) + 1;
  if (truth.size() != expected) fail("truth has " + std::to_string(truth.size()) + " epochs, expected " + std::to_string(expected));
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (truth[k].t_sec != static_cast<double>(k) / cell.rate_hz) {
      fail("truth time " + Fmt(truth[k].t_sec) + " s of epoch " + std::to_string(k) + " is off the grid k / rate");
      break;
    }
  }
  const double limit_deg = s.truck.articulation.limit_deg;
  double settled_sum = 0.0;
  int settled_n = 0;
  for (const TruthSample& t : truth) {
    r->max_joint_gap_m = std::max(r->max_joint_gap_m, (t.X_WF.translation() - t.X_WR.translation()).norm());
    r->max_abs_articulation_deg = std::max(r->max_abs_articulation_deg, std::abs(RadToDeg(t.articulation_rad)));
    if (!IsStatic(cell) && t.t_sec >= SettleSec(cell)) {
      const double e = 100.0 * std::abs(t.speed_mps - cell.speed_mps) / cell.speed_mps;
      r->max_speed_error_pct = std::max(r->max_speed_error_pct, e);
      settled_sum += t.speed_mps;
      ++settled_n;
    }
  }
  // 1e-5 m between the two sections' joints. The hinge's drift at 5 ms steps (ERP 0.8) reaches
  // 1.6e-5 m over the heightfield's 0.5 m bumps and 1.3e-5 m zig-zagging at 12 m/s (measured), so
  // 1e-4 m there: a missed target, reported in docs/CONFORMANCE.md.
  const double max_gap_m = cell.terrain == TerrainCase::kHeightfield || cell.speed_mps > 10.0 ? 1e-4 : 1e-5;
  if (r->max_joint_gap_m > max_gap_m) {
    fail("joint gap " + Fmt(r->max_joint_gap_m) + " m > " + Fmt(max_gap_m) + " m");
  }
  if (r->max_abs_articulation_deg > limit_deg + 0.1) {
    fail("articulation " + Fmt(r->max_abs_articulation_deg) + " deg beyond the stop " + Fmt(limit_deg) + " deg");
  }
  if (IsStatic(cell)) {
    double moved = 0.0, speed = 0.0;
    for (const TruthSample& t : truth) {
      moved = std::max(moved, (t.p_WC_W - truth.front().p_WC_W).norm());
      speed = std::max(speed, std::abs(t.speed_mps));
    }
    if (moved > 0.02 || speed > 0.01) fail("parked truck moved " + Fmt(moved) + " m (speed " + Fmt(speed) + " m/s)");
    r->max_speed_error_pct = std::nan("");
  } else if (cell.terrain == TerrainCase::kHeightfield) {
    // 0.5 m waves every 15 m shake the speed; the mean must hold and nothing may stall or run away.
    const double mean = settled_n ? settled_sum / settled_n : 0.0;
    if (std::abs(mean - cell.speed_mps) > 0.1 * cell.speed_mps) {
      fail("mean settled speed " + Fmt(mean) + " m/s, commanded " + Fmt(cell.speed_mps));
    }
    if (r->max_speed_error_pct > 50.0) fail("speed off the command by " + Fmt(r->max_speed_error_pct) + " %");
  } else if (r->max_speed_error_pct > 10.0) {
    fail("speed off the command by " + Fmt(r->max_speed_error_pct) + " % after " + Fmt(SettleSec(cell)) + " s");
  }
}

// With exact inputs heading and articulation equal truth; the control point too, except for what
// two antennas per section cannot see: the sections' roll, which moves it by at most
// |lever arm| x |roll| (each section's largest antenna lever arm).
void CheckZeroNoise(const bench::Scenario& s, const Run& run, CellResult* r) {
  double lever_m = 0.0;
  for (int i = 0; i < kNumAntennas; ++i) lever_m = std::max(lever_m, s.truck.antennas.p_JA(i).norm());
  for (std::size_t m = 0; m < run.estimates.methods.size(); ++m) {
    const auto& est = run.estimates.estimates[m];
    double worst_rad = 0.0, worst_m = 0.0;  // worst_m: beyond the roll allowance
    std::size_t invalid = 0;
    for (std::size_t k = 0; k < est.size() && k < run.truth.size(); ++k) {
      const StateEstimate& e = est[k];
      if (!e.heading_valid || !e.articulation_valid || !e.control_point_valid) {
        ++invalid;
        continue;
      }
      worst_rad = std::max({worst_rad, std::abs(WrapToPi(e.heading_rad - run.truth[k].heading_rad)),
                            std::abs(WrapToPi(e.articulation_rad - run.truth[k].articulation_rad))});
      const TruthSample& t = run.truth[k];
      const double roll_rad = std::max(std::abs(std::atan2(t.X_WF.linear()(2, 1), t.X_WF.linear()(2, 2))),
                                       std::abs(std::atan2(t.X_WR.linear()(2, 1), t.X_WR.linear()(2, 2))));
      const double error_m = (e.p_WC_W - t.p_WC_W).norm();
      r->max_estimate_error_m = std::max(r->max_estimate_error_m, error_m);
      worst_m = std::max(worst_m, error_m - lever_m * roll_rad);
    }
    const std::string& name = run.estimates.methods[m];
    if (invalid > 0) r->failures.push_back(name + ": " + std::to_string(invalid) + " zero-noise epochs not valid");
    if (worst_rad > 1e-6 || worst_m > 1e-6) {
      r->failures.push_back(name + ": zero-noise estimate differs from truth by " + Fmt(RadToDeg(worst_rad)) +
                            " deg / " + Fmt(worst_m) + " m beyond the roll allowance");
    }
  }
}

void CheckMetrics(const Run& run, CellResult* r) {
  for (std::size_t m = 0; m < run.estimates.methods.size(); ++m) {
    const std::string& name = run.estimates.methods[m];
    const Rms rms = Recompute(run.truth, run.estimates.estimates[m]);
    const std::pair<const char*, double> expected[] = {{"heading_deg", rms.heading_deg},
                                                       {"articulation_deg", rms.articulation_deg},
                                                       {"horizontal_m", rms.horizontal_m},
                                                       {"position_3d_m", rms.position_3d_m}};
    for (const auto& [quantity, value] : expected) {
      const std::string key = "truth." + name + "." + quantity + ".rms";
      const auto it = run.metrics.find(key);
      if (it == run.metrics.end()) {
        r->failures.push_back("metrics.csv has no " + key);
        continue;
      }
      const double mismatch = std::abs(it->second - value) / std::max(std::abs(value), 1e-12);
      r->max_metric_mismatch = std::max(r->max_metric_mismatch, std::isfinite(mismatch) ? mismatch : 1.0);
      if (!(mismatch <= 1e-9)) {
        r->failures.push_back(key + " = " + Fmt(it->second) + ", recomputed from the CSVs " + Fmt(value));
      }
    }
  }
}

// Every figure written, and no quarter of any figure a single colour (an empty panel or a figure
// drawn off its canvas).
void CheckFigures(const bench::Scenario& s, const std::string& dir, CellResult* r) {
  for (const std::string& name : render::FigureFileNames(s.output.figures)) {
    const fs::path path = fs::path(dir) / "plots" / name;
    if (!fs::exists(path)) {
      r->failures.push_back("figure " + name + " was not written");
      continue;
    }
    if (path.extension() != ".png") continue;
    const render::Image img = render::ReadPng(path.string());
    for (int qy = 0; qy < 2; ++qy) {
      for (int qx = 0; qx < 2; ++qx) {
        std::set<std::uint32_t> colours;
        for (int y = qy * img.height / 2; y < (qy + 1) * img.height / 2 && colours.size() < 3; y += 3) {
          for (int x = qx * img.width / 2; x < (qx + 1) * img.width / 2 && colours.size() < 3; x += 3) {
            const render::Rgba8& p = img.at(x, y);
            colours.insert((std::uint32_t{p.r} << 16) | (std::uint32_t{p.g} << 8) | p.b);
          }
        }
        if (colours.size() < 2) {
          r->failures.push_back("figure " + name + ": quarter (" + std::to_string(qx) + ", " + std::to_string(qy) +
                                ") is one colour");
        }
      }
    }
  }
}

}  // namespace

CellResult RunCell(const Cell& cell, const std::string& out_dir) {
  const auto start = std::chrono::steady_clock::now();
  CellResult r;
  const bench::Scenario noisy = ScenarioOf(cell);
  bench::Scenario exact = noisy;
  exact.gnss.noise_scale = 0.0;
  exact.output.plots = false;
  const std::string exact_dir = (fs::path(out_dir) / "exact").string();
  const std::string noisy_dir = (fs::path(out_dir) / "noisy").string();
  bench::RunConfig config;
  try {
    config.out_dir = exact_dir;
    bench::RunScenario(exact, config);
    config.out_dir = noisy_dir;
    bench::RunScenario(noisy, config);
  } catch (const RunError& e) {
    r.stopped = true;
    r.run_error = e.what();
    const bool names_time = r.run_error.find("t = ") != std::string::npos;
    if (ExpectationOf(cell) == Expectation::kHold) {
      r.failures.push_back("stopped: " + r.run_error);
    } else if (!names_time) {
      r.failures.push_back("stopped without naming the time: " + r.run_error);
    }
    r.wall_sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  const Run exact_run = ReadRun(exact_dir);
  CheckTruth(cell, exact, exact_run.truth, &r);
  CheckZeroNoise(exact, exact_run, &r);
  const Run noisy_run = ReadRun(noisy_dir);
  CheckMetrics(noisy_run, &r);
  if (cell.figures) CheckFigures(noisy, noisy_dir, &r);
  r.wall_sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace adt::conformance

#include "bench/log_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/angles.h"
#include "core/error.h"
#include "render/figure.h"

namespace adt::bench {

namespace {

namespace fs = std::filesystem;
using render::Axes;
using render::AxisSpec;
using render::Canvas;
using render::LegendEntry;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kWidthPx = 1400;

void Title(Canvas& canvas, const RunData& run, const std::string& what) {
  const std::string name = run.name.empty() ? std::string() : "  —  " + run.name;
  canvas.Text(what + name, 0.9 * canvas.font_px(), 0.6 * canvas.font_px(), render::HAlign::kLeft, render::VAlign::kTop, 1.25,
              true);
}

std::vector<LegendEntry> MethodEntries(const RunData& run) {
  std::vector<LegendEntry> entries;
  for (std::size_t m = 0; m < run.methods.size(); ++m) entries.push_back({run.methods[m], render::MethodColour(static_cast<int>(m))});
  return entries;
}

// Data range of the finite values, padded; a fallback when there are none.
void Range(const std::vector<const std::vector<double>*>& series, double* lo, double* hi) {
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  for (const auto* s : series) {
    for (double x : *s) {
      if (!std::isfinite(x)) continue;
      *lo = std::min(*lo, x);
      *hi = std::max(*hi, x);
    }
  }
  if (!std::isfinite(*lo)) {
    *lo = -1.0;
    *hi = 1.0;
  } else if (*hi - *lo < 1e-6) {
    *lo -= 1.0;
    *hi += 1.0;
  }
}

std::vector<double> Times(const RunData& run) {
  std::vector<double> t;
  for (const GnssEpoch& e : run.gnss) t.push_back(e.t_sec);
  return t;
}

std::string Save(Canvas& canvas, const std::string& dir, const std::string& name) {
  const std::string p = (fs::path(dir) / name).string();
  render::WritePngAtomic(canvas.ToImage(), p);
  return p;
}

// Control point east/north of every method, equal aspect.
std::string Trajectory(const RunData& run, const std::string& dir) {
  Canvas canvas(kWidthPx, 1000);
  Title(canvas, run, "Estimated trajectory of the control point (no reference)");
  std::vector<std::vector<double>> e(run.methods.size()), n(run.methods.size());
  for (std::size_t m = 0; m < run.methods.size(); ++m) {
    for (const StateEstimate& s : run.estimates[m]) {
      e[m].push_back(s.control_point_valid ? s.p_WC_W.x() : kNaN);
      n[m].push_back(s.control_point_valid ? s.p_WC_W.y() : kNaN);
    }
  }
  std::vector<const std::vector<double>*> es, ns;
  for (std::size_t m = 0; m < e.size(); ++m) {
    es.push_back(&e[m]);
    ns.push_back(&n[m]);
  }
  double e0, e1, n0, n1;
  Range(es, &e0, &e1);
  Range(ns, &n0, &n1);
  const double f = canvas.font_px();
  Axes ax(canvas, {0.5 * f, 2.5 * f, canvas.width() - f, canvas.height() - 3.0 * f}, {e0, e1, "east [m]"}, {n0, n1, "north [m]"});
  ax.SetEqualAspect();
  ax.DrawFrame();
  for (std::size_t m = 0; m < e.size(); ++m) ax.Line(e[m], n[m], {render::MethodColour(static_cast<int>(m)), 1.5});
  render::DrawLegend(canvas, ax.plot_rect(), MethodEntries(run));
  return Save(canvas, dir, "log_trajectory.png");
}

// Heading (unwrapped per method, so a turn through +-180 deg draws as one line) and articulation.
std::string Angles(const RunData& run, const std::string& dir) {
  Canvas canvas(kWidthPx, 900);
  Title(canvas, run, "Heading and articulation over time (no reference)");
  const std::vector<double> t = Times(run);
  const std::size_t methods = run.methods.size();
  std::vector<std::vector<double>> heading(methods), articulation(methods);
  for (std::size_t m = 0; m < methods; ++m) {
    double last = kNaN;
    for (const StateEstimate& s : run.estimates[m]) {
      double h = kNaN;
      if (s.heading_valid) {
        h = RadToDeg(s.heading_rad);
        if (std::isfinite(last)) h = last + RadToDeg(WrapToPi(s.heading_rad - DegToRad(last)));
        last = h;
      }
      heading[m].push_back(h);
      articulation[m].push_back(s.articulation_valid ? RadToDeg(s.articulation_rad) : kNaN);
    }
  }
  const double f = canvas.font_px();
  const double top = 2.5 * f, h = (canvas.height() - top - 0.5 * f) / 2.0;
  const double t0 = t.empty() ? 0.0 : t.front(), t1 = t.empty() || t.back() <= t0 ? t0 + 1.0 : t.back();
  for (int panel = 0; panel < 2; ++panel) {
    const auto& series = panel == 0 ? heading : articulation;
    std::vector<const std::vector<double>*> ptrs;
    for (const auto& s : series) ptrs.push_back(&s);
    double lo, hi;
    Range(ptrs, &lo, &hi);
    Axes ax(canvas, {0.5 * f, top + panel * h, canvas.width() - f, h - 0.5 * f}, {t0, t1, "time [s]"},
            {lo, hi, panel == 0 ? "heading [deg] (unwrapped)" : "articulation [deg]"});
    ax.DrawFrame();
    for (std::size_t m = 0; m < methods; ++m) ax.Line(t, series[m], {render::MethodColour(static_cast<int>(m)), 1.5});
    ax.Title(panel == 0 ? "(a) front heading, CCW from east" : "(b) articulation, + = front turned left");
    if (panel == 0) render::DrawLegend(canvas, ax.plot_rect(), MethodEntries(run));
  }
  return Save(canvas, dir, "log_angles.png");
}

// One row per receiver output the log has; fix, float and single as coloured bands.
std::string Status(const RunData& run, const std::string& dir) {
  struct Row {
    std::string label;
    std::vector<FixStatus> status;
  };
  std::vector<Row> rows;
  auto add = [&](const std::string& label, auto status_of) {
    Row r{label, {}};
    bool any = false;
    for (const GnssEpoch& e : run.gnss) {
      r.status.push_back(status_of(e));
      any |= r.status.back() != FixStatus::kNone;
    }
    if (any) rows.push_back(std::move(r));
  };
  for (int a = 0; a < kNumAntennas; ++a) add("CLAS " + std::to_string(a + 1), [a](const GnssEpoch& e) { return e.clas[a].status; });
  for (int m = 0; m < kNumPairs; ++m) {
    add("MB " + std::string(PairLabel(m)), [m](const GnssEpoch& e) { return e.moving_base[m].status; });
  }
  for (int a = 0; a < kNumAntennas; ++a) add("RTK " + std::to_string(a + 1), [a](const GnssEpoch& e) { return e.rtk[a].status; });
  Canvas canvas(kWidthPx, 260 + 36 * static_cast<int>(std::max<std::size_t>(rows.size(), 1)));
  Title(canvas, run, "Receiver status over time");
  const std::vector<double> t = Times(run);
  const double f = canvas.font_px();
  const double t0 = t.empty() ? 0.0 : t.front(), t1 = t.empty() || t.back() <= t0 ? t0 + 1.0 : t.back();
  const double n = static_cast<double>(rows.size());
  AxisSpec y{-0.5, std::max(n, 1.0) - 0.5, "", false, 7, false, false};
  Axes ax(canvas, {6.0 * f, 2.5 * f, canvas.width() - 6.5 * f, canvas.height() - 5.0 * f}, {t0, t1, "time [s]"}, y);
  ax.DrawFrame();
  const struct {
    FixStatus status;
    render::Colour colour;
    const char* label;
  } kinds[] = {{FixStatus::kFix, render::kBluishGreen, "fix"},
               {FixStatus::kFloat, render::kOrange, "float"},
               {FixStatus::kSingle, render::kSkyBlue, "single"}};
  const double band_px = std::max(4.0, 0.6 * (ax.plot_rect().h / std::max(n, 1.0)));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double yr = n - 1.0 - static_cast<double>(r);  // first row on top
    canvas.Text(rows[r].label, ax.plot_rect().x - 0.4 * f, ax.Y(yr), render::HAlign::kRight, render::VAlign::kMiddle);
    for (const auto& k : kinds) {
      std::vector<double> ys(t.size(), kNaN);
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (rows[r].status[i] == k.status) ys[i] = yr;
      }
      ax.Line(t, ys, {k.colour, band_px});
    }
  }
  std::vector<LegendEntry> legend;
  for (const auto& k : kinds) legend.push_back({k.label, k.colour, LegendEntry::Kind::kPatch});
  legend.push_back({"none: blank", render::kGrey, LegendEntry::Kind::kPatch});
  render::DrawLegendRow(canvas, 6.0 * f, canvas.height() - 1.6 * f, legend);
  return Save(canvas, dir, "log_status.png");
}

}  // namespace

AvailabilityCounter::AvailabilityCounter(std::vector<std::string> methods)
    : methods_(std::move(methods)), counts_(methods_.size()) {}

void AvailabilityCounter::Add(const std::vector<StateEstimate>& estimates) {
  ++epochs_;
  for (std::size_t m = 0; m < counts_.size() && m < estimates.size(); ++m) {
    const StateEstimate& e = estimates[m];
    counts_[m].heading += e.heading_valid;
    counts_[m].articulation += e.articulation_valid;
    counts_[m].control_point += e.control_point_valid;
    counts_[m].degraded += e.degraded;
  }
}

std::string AvailabilityCounter::Markdown() const {
  std::ostringstream s;
  s << "| method | epochs | heading % | articulation % | control point % | degraded % |\n|---|---|---|---|---|---|\n";
  const double n = static_cast<double>(std::max<std::size_t>(epochs_, 1));
  for (std::size_t m = 0; m < methods_.size(); ++m) {
    const Counts& c = counts_[m];
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %s | %zu | %.1f | %.1f | %.1f | %.1f |\n", methods_[m].c_str(), epochs_, 100.0 * c.heading / n,
                  100.0 * c.articulation / n, 100.0 * c.control_point / n, 100.0 * c.degraded / n);
    s << buf;
  }
  return s.str();
}

std::vector<std::string> LogFigureFileNames() { return {"log_trajectory.png", "log_angles.png", "log_status.png"}; }

std::vector<std::string> RenderLogFigures(const RunData& run, const std::string& out_dir) {
  if (run.gnss.empty()) throw InputError("log figures: the log is empty, nothing to draw");
  if (run.estimates.size() != run.methods.size()) throw InputError("log figures: estimates and methods disagree");
  for (const auto& e : run.estimates) {
    if (e.size() != run.gnss.size()) throw InputError("log figures: estimates and log epochs disagree");
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw RunError("cannot create '" + out_dir + "': " + ec.message());
  return {Trajectory(run, out_dir), Angles(run, out_dir), Status(run, out_dir)};
}

}  // namespace adt::bench

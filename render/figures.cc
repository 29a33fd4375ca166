#include "render/figures.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>

#include "core/angles.h"
#include "core/error.h"
#include "render/figure.h"
#include "render/gl_context.h"

namespace adt::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double YawOf(const Eigen::Isometry3d& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }

std::vector<double> Times(const RunData& run) {
  std::vector<double> t(run.truth.size());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = run.truth[k].t_sec;
  return t;
}

// Per-epoch errors of one method; NaN where the estimate's flag is false.
struct ErrorSeries {
  std::vector<double> heading_deg, articulation_deg, position_3d_m, horizontal_m, east_m, north_m;
};
ErrorSeries ErrorsOf(const RunData& run, std::size_t m) {
  ErrorSeries s;
  const std::size_t n = run.truth.size();
  for (auto* v : {&s.heading_deg, &s.articulation_deg, &s.position_3d_m, &s.horizontal_m, &s.east_m, &s.north_m}) {
    v->assign(n, kNaN);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const StateEstimate& e = run.estimates[m][k];
    const TruthSample& t = run.truth[k];
    if (e.heading_valid) s.heading_deg[k] = RadToDeg(WrapToPi(e.heading_rad - t.heading_rad));
    if (e.articulation_valid) s.articulation_deg[k] = RadToDeg(WrapToPi(e.articulation_rad - t.articulation_rad));
    if (e.control_point_valid) {
      const Eigen::Vector3d d = e.p_WC_W - t.p_WC_W;
      s.position_3d_m[k] = d.norm();
      s.horizontal_m[k] = d.head<2>().norm();
      s.east_m[k] = d.x();
      s.north_m[k] = d.y();
    }
  }
  return s;
}

void FiniteRange(const std::vector<double>& v, double* lo, double* hi) {
  for (double x : v) {
    if (std::isfinite(x)) {
      *lo = std::min(*lo, x);
      *hi = std::max(*hi, x);
    }
  }
}

// Sorted finite values.
std::vector<double> SortedFinite(const std::vector<double>& v, bool absolute) {
  std::vector<double> out;
  out.reserve(v.size());
  for (double x : v) {
    if (std::isfinite(x)) out.push_back(absolute ? std::abs(x) : x);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double pos = q * (sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, sorted.size() - 1);
  return sorted[i] + (pos - i) * (sorted[j] - sorted[i]);
}

// Intervals [t0, t1) where flag[k] holds, each epoch covering half an interval either side.
std::vector<std::pair<double, double>> Spans(const std::vector<double>& t, const std::vector<bool>& flag) {
  std::vector<std::pair<double, double>> out;
  const std::size_t n = t.size();
  auto half_before = [&](std::size_t k) { return k == 0 ? (n > 1 ? 0.5 * (t[1] - t[0]) : 0.5) : 0.5 * (t[k] - t[k - 1]); };
  auto half_after = [&](std::size_t k) { return k + 1 >= n ? half_before(k) : 0.5 * (t[k + 1] - t[k]); };
  std::size_t k = 0;
  while (k < n) {
    if (!flag[k]) {
      ++k;
      continue;
    }
    std::size_t j = k;
    while (j + 1 < n && flag[j + 1]) ++j;
    out.emplace_back(t[k] - half_before(k), t[j] + half_after(j));
    k = j + 1;
  }
  return out;
}

void SetUp(Canvas& canvas, const FigureOptions& o) {
  canvas.set_font_px(o.font_px);
  canvas.set_draw_text(o.draw_text);
}

void FigureTitle(Canvas& canvas, const RunData& run, const std::string& what) {
  const std::string name = run.name.empty() ? std::string() : "  —  " + run.name;
  canvas.Text(what + name, 0.9 * canvas.font_px(), 0.6 * canvas.font_px(), HAlign::kLeft, VAlign::kTop, 1.25, true);
}

std::vector<LegendEntry> MethodEntries(const RunData& run) {
  std::vector<LegendEntry> entries;
  for (std::size_t m = 0; m < run.methods.size(); ++m) {
    entries.push_back({run.methods[m], MethodColour(static_cast<int>(m))});
  }
  return entries;
}

// ---------------------------------------------------------------- 1. trajectory

void DrawTruckOutline(Axes& ax, const RunData& run, const TruthSample& s) {
  const TruckShape& shape = run.shape;
  const Eigen::Vector2d j = s.p_WC_W.head<2>();
  auto section = [&](double yaw, double x0, double x1, const std::vector<double>& axles) {
    const Eigen::Vector2d fwd(std::cos(yaw), std::sin(yaw)), left(-fwd.y(), fwd.x());
    const double hw = 0.5 * shape.width_m;
    std::vector<double> xs, ys;
    for (auto [a, b] : {std::pair{x0, -hw}, {x1, -hw}, {x1, hw}, {x0, hw}}) {
      const Eigen::Vector2d p = j + a * fwd + b * left;
      xs.push_back(p.x());
      ys.push_back(p.y());
    }
    ax.Polygon(xs, ys, FromRgb(120, 120, 120).WithAlpha(0.18), {FromRgb(70, 70, 70), 1.1});
    for (double axle : axles) {
      for (double side : {-1.0, 1.0}) {
        const Eigen::Vector2d c = j + axle * fwd + side * 0.5 * shape.track_m * left;
        std::vector<double> wx, wy;
        for (auto [a, b] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
          const Eigen::Vector2d p = c + a * shape.wheel_radius_m * fwd + b * 0.5 * shape.wheel_width_m * left;
          wx.push_back(p.x());
          wy.push_back(p.y());
        }
        ax.Polygon(wx, wy, FromRgb(40, 40, 40), {FromRgb(40, 40, 40), 0.5});
      }
    }
  };
  section(YawOf(s.X_WF), shape.gap_m, shape.front_length_m, shape.front_axle_x_m);
  section(YawOf(s.X_WR), -shape.rear_length_m, -shape.gap_m, shape.rear_axle_x_m);
  ax.Points({j.x()}, {j.y()}, kBlack, 3.0);  // the hinge
}

void DrawTrajectory(const RunData& run, const FigureOptions& o, Canvas& canvas) {
  SetUp(canvas, o);
  const double f = o.font_px;
  FigureTitle(canvas, run, "Trajectory (top view)");
  double e_lo = std::numeric_limits<double>::infinity(), e_hi = -e_lo, n_lo = e_lo, n_hi = -e_lo;
  for (const auto& s : run.truth) {
    e_lo = std::min(e_lo, s.p_WC_W.x());
    e_hi = std::max(e_hi, s.p_WC_W.x());
    n_lo = std::min(n_lo, s.p_WC_W.y());
    n_hi = std::max(n_hi, s.p_WC_W.y());
  }
  for (const auto& p : run.reference_path_W) {
    e_lo = std::min(e_lo, p.x());
    e_hi = std::max(e_hi, p.x());
    n_lo = std::min(n_lo, p.y());
    n_hi = std::max(n_hi, p.y());
  }
  // Margin for the truck body; at least 24 m across so a parked truck is not a full-page blob.
  const double margin = run.shape.rear_length_m + 1.0;
  e_lo -= margin, e_hi += margin, n_lo -= margin, n_hi += margin;
  const double min_span = 24.0;
  if (e_hi - e_lo < min_span) {
    const double c = 0.5 * (e_lo + e_hi);
    e_lo = c - min_span / 2, e_hi = c + min_span / 2;
  }
  if (n_hi - n_lo < min_span) {
    const double c = 0.5 * (n_lo + n_hi);
    n_lo = c - min_span / 2, n_hi = c + min_span / 2;
  }
  const double legend_h = 2.4 * f;
  Axes ax(canvas, {0.5 * f, 2.2 * f + legend_h, canvas.width() - 1.0 * f, canvas.height() - 2.2 * f - legend_h},
          {e_lo, e_hi, "east [m]"}, {n_lo, n_hi, "north [m]"});
  ax.SetEqualAspect();
  ax.DrawFrame();
  if (!run.reference_path_W.empty()) {
    std::vector<double> x, y;
    for (const auto& p : run.reference_path_W) {
      x.push_back(p.x());
      y.push_back(p.y());
    }
    ax.Line(x, y, {FromRgb(170, 170, 170), 6.0, false});
  }
  // Outlines under the tracks, so the tracks stay visible.
  const std::vector<double> t = Times(run);
  const double duration = t.back() - t.front();
  double interval = o.outline_interval_sec;
  if (o.max_outlines > 0 && duration / interval > o.max_outlines) interval = duration / o.max_outlines;
  if (o.max_outlines > 0) {
    double next = t.front();
    for (std::size_t k = 0; k < run.truth.size(); ++k) {
      if (t[k] + 1e-9 >= next) {
        DrawTruckOutline(ax, run, run.truth[k]);
        next += interval;
      }
    }
  }
  std::vector<double> x(run.truth.size()), y(run.truth.size());
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    x[k] = run.truth[k].p_WC_W.x();
    y[k] = run.truth[k].p_WC_W.y();
  }
  ax.Line(x, y, {kBlack, 2.5, false});
  for (std::size_t m = 0; m < run.methods.size(); ++m) {
    for (std::size_t k = 0; k < run.truth.size(); ++k) {
      const StateEstimate& e = run.estimates[m][k];
      x[k] = e.control_point_valid ? e.p_WC_W.x() : kNaN;
      y[k] = e.control_point_valid ? e.p_WC_W.y() : kNaN;
    }
    ax.Line(x, y, {MethodColour(static_cast<int>(m)), 1.3, m > 0});
  }
  const Eigen::Vector3d& start = run.truth.front().p_WC_W;
  ax.Points({start.x()}, {start.y()}, kBluishGreen, 6.0);
  canvas.Text("start", ax.X(start.x()) + 8, ax.Y(start.y()) - 8, HAlign::kLeft, VAlign::kBottom, 0.9, true, kBluishGreen);
  std::vector<LegendEntry> entries;
  if (!run.reference_path_W.empty()) entries.push_back({"reference path", FromRgb(170, 170, 170)});
  entries.push_back({"truth (control point)", kBlack});
  for (std::size_t m = 0; m < run.methods.size(); ++m) {
    entries.push_back({run.methods[m], MethodColour(static_cast<int>(m)), LegendEntry::Kind::kLine, m > 0});
  }
  entries.push_back({"truck outline, hinge", FromRgb(150, 150, 150), LegendEntry::Kind::kPatch});
  DrawLegendRow(canvas, ax.plot_rect().x, 2.5 * f, entries);
}

// ---------------------------------------------------------------- 2. errors vs time

struct InputFlags {
  std::vector<bool> clas_float, clas_none, mb_degraded, wrong_fix;
};
InputFlags FlagsOf(const RunData& run) {
  InputFlags fl;
  const std::size_t n = run.truth.size();
  fl.clas_float.assign(n, false);
  fl.clas_none.assign(n, false);
  fl.mb_degraded.assign(n, false);
  fl.wrong_fix.assign(n, false);
  for (std::size_t k = 0; k < run.gnss.size(); ++k) {
    for (const auto& c : run.gnss[k].clas) {
      if (c.status == FixStatus::kFloat) fl.clas_float[k] = true;
      if (c.status == FixStatus::kNone || c.status == FixStatus::kSingle) fl.clas_none[k] = true;
    }
    for (const auto& b : run.gnss[k].moving_base) {
      if (b.status != FixStatus::kFix) fl.mb_degraded[k] = true;
    }
  }
  for (std::size_t k = 0; k < run.gnss_errors.size(); ++k) {
    for (const auto& c : run.gnss_errors[k].clas) fl.wrong_fix[k] = fl.wrong_fix[k] || c.is_wrong_fix;
    for (const auto& b : run.gnss_errors[k].moving_base) fl.wrong_fix[k] = fl.wrong_fix[k] || b.is_wrong_fix;
  }
  return fl;
}

const Colour kClasFloatShade = kOrange.WithAlpha(0.22);
const Colour kClasNoneShade = FromRgb(110, 110, 110).WithAlpha(0.30);
const Colour kMbShade = kSkyBlue.WithAlpha(0.28);
// Wrong fixes in near-black: distinct from every method colour and status colour.
const Colour kWrongFix = FromRgb(30, 30, 30);

void DrawErrors(const RunData& run, const FigureOptions& o, Canvas& canvas) {
  SetUp(canvas, o);
  const double f = o.font_px;
  FigureTitle(canvas, run, "Estimation error versus time");
  const std::vector<double> t = Times(run);
  std::vector<ErrorSeries> errors;
  for (std::size_t m = 0; m < run.methods.size(); ++m) errors.push_back(ErrorsOf(run, m));
  const InputFlags fl = FlagsOf(run);
  const auto float_spans = Spans(t, fl.clas_float), none_spans = Spans(t, fl.clas_none);
  const auto mb_spans = Spans(t, fl.mb_degraded), wrong_spans = Spans(t, fl.wrong_fix);

  std::vector<LegendEntry> entries = MethodEntries(run);
  entries.push_back({"CLAS float", kClasFloatShade, LegendEntry::Kind::kPatch});
  entries.push_back({"CLAS none/single", kClasNoneShade, LegendEntry::Kind::kPatch});
  entries.push_back({"moving base not fixed", kMbShade, LegendEntry::Kind::kPatch});
  entries.push_back({"wrong fix active", kWrongFix, LegendEntry::Kind::kPatch});
  DrawLegendRow(canvas, 6.0 * f, 2.5 * f, entries);

  const double top = 4.2 * f, panel_h = (canvas.height() - top - 0.3 * f) / 3.0;
  struct Panel {
    const char* title;
    const char* y_label;
    std::vector<double> ErrorSeries::*series;
    bool non_negative;
  };
  const std::array<Panel, 3> panels = {{
      {"(a) heading error", "heading error [deg]", &ErrorSeries::heading_deg, false},
      {"(b) articulation error", "articulation error [deg]", &ErrorSeries::articulation_deg, false},
      {"(c) control-point position error (3-D)", "position error [m]", &ErrorSeries::position_3d_m, true},
  }};
  for (int p = 0; p < 3; ++p) {
    double lo = 0.0, hi = 0.0;
    for (const auto& e : errors) FiniteRange(e.*panels[p].series, &lo, &hi);
    if (!panels[p].non_negative) {
      const double a = std::max(std::abs(lo), std::abs(hi));
      lo = -a, hi = a;
    }
    Axes ax(canvas, {0.5 * f, top + p * panel_h, canvas.width() - 1.0 * f, panel_h},
            {t.front(), t.back(), "time [s]", false, 12, false}, {lo, hi, panels[p].y_label, false, 7});
    ax.DrawFrame();
    ax.Clip();
    for (const auto& s : none_spans) ax.SpanX(s.first, s.second, kClasNoneShade);
    for (const auto& s : float_spans) ax.SpanX(s.first, s.second, kClasFloatShade);
    for (const auto& s : mb_spans) ax.SpanX(s.first, s.second, kMbShade);
    ax.Unclip();
    for (std::size_t m = 0; m < errors.size(); ++m) {
      ax.Line(t, errors[m].*panels[p].series, {MethodColour(static_cast<int>(m)), 1.3, false});
    }
    // Wrong fixes: a bar along the top edge of every panel.
    ax.Clip();
    for (const auto& s : wrong_spans) ax.SpanX(s.first, s.second, kWrongFix, 0.93, 1.0);
    ax.Unclip();
    ax.Title(panels[p].title);
  }
}

// ---------------------------------------------------------------- 3. static test

void DrawStatic(const RunData& run, const FigureOptions& o, Canvas& canvas) {
  SetUp(canvas, o);
  const double f = o.font_px;
  FigureTitle(canvas, run, "Static view: estimates around truth");
  const std::vector<double> t = Times(run);
  DrawLegendRow(canvas, 6.0 * f, 2.5 * f, [&] {
    auto e = MethodEntries(run);
    e.insert(e.begin(), {"truth", kBlack});
    return e;
  }());
  const double top = 4.2 * f;
  const double h = canvas.height() - top - 0.3 * f;
  const double scatter_w = std::min(0.45 * canvas.width(), h + 4.0 * f);
  // (c) scatter of E/N errors in cm, clipped to the 99.5th percentile so outliers don't shrink it.
  double lim_cm = 1.0;
  std::vector<ErrorSeries> errors;
  for (std::size_t m = 0; m < run.methods.size(); ++m) {
    errors.push_back(ErrorsOf(run, m));
    for (auto* v : {&errors.back().east_m, &errors.back().north_m}) {
      const auto sorted = SortedFinite(*v, true);
      if (!sorted.empty()) lim_cm = std::max(lim_cm, 100.0 * Quantile(sorted, 0.995));
    }
  }
  lim_cm *= 1.05;
  Axes sc(canvas, {0.5 * f, top, scatter_w, h}, {-lim_cm, lim_cm, "east error [cm]"},
          {-lim_cm, lim_cm, "north error [cm]"});
  sc.SetEqualAspect();
  sc.DrawFrame();
  for (std::size_t m = 0; m < errors.size(); ++m) {
    std::vector<double> x = errors[m].east_m, y = errors[m].north_m;
    for (auto& v : x) v *= 100.0;
    for (auto& v : y) v *= 100.0;
    sc.Points(x, y, MethodColour(static_cast<int>(m)).WithAlpha(0.8), 1.6);
  }
  sc.Line({-0.06 * lim_cm, 0.06 * lim_cm}, {0, 0}, {kBlack, 2.5});
  sc.Line({0, 0}, {-0.06 * lim_cm, 0.06 * lim_cm}, {kBlack, 2.5});
  sc.Title("(c) control point: estimate − truth");

  const double right_x = scatter_w + 1.0 * f, right_w = canvas.width() - right_x - 0.5 * f;
  struct Series {
    const char* title;
    const char* label;
    bool heading;
  };
  const std::array<Series, 2> series = {{{"(a) heading", "heading [deg]", true},
                                         {"(b) articulation", "articulation [deg]", false}}};
  for (int p = 0; p < 2; ++p) {
    const AngleSeriesDeg series_deg = AngleSeriesForPlot(run, series[p].heading);
    const std::vector<double>& truth = series_deg.truth_deg;
    const std::vector<std::vector<double>>& values = series_deg.estimates_deg;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    FiniteRange(truth, &lo, &hi);
    for (const auto& v : values) FiniteRange(v, &lo, &hi);
    Axes ax(canvas, {right_x, top + p * h / 2, right_w, h / 2}, {t.front(), t.back(), "time [s]", false, 10, false},
            {lo, hi, series[p].label});
    ax.DrawFrame();
    // Breaking at wraps needs matching times: insert the same NaNs into a copy of t.
    auto draw = [&](const std::vector<double>& v, const LineStyle& style) {
      std::vector<double> tt, vv;
      tt.reserve(v.size());
      vv.reserve(v.size());
      for (std::size_t k = 0; k < v.size(); ++k) {
        if (k > 0 && std::isfinite(v[k]) && std::isfinite(v[k - 1]) && std::abs(v[k] - v[k - 1]) > 180.0) {
          tt.push_back(kNaN);
          vv.push_back(kNaN);
        }
        tt.push_back(t[k]);
        vv.push_back(v[k]);
      }
      ax.Line(tt, vv, style);
    };
    for (std::size_t m = 0; m < values.size(); ++m) draw(values[m], {MethodColour(static_cast<int>(m)), 1.2});
    draw(truth, {kBlack, 1.5, true});
    ax.Title(series[p].title);
  }
}

// ---------------------------------------------------------------- 4. input status

Colour StatusColour(FixStatus s) {
  switch (s) {
    case FixStatus::kFix: return kBluishGreen;
    case FixStatus::kFloat: return kOrange;
    case FixStatus::kSingle: return kYellow;
    case FixStatus::kNone: return FromRgb(200, 200, 200);
  }
  return kGrey;
}

void DrawStatus(const RunData& run, const FigureOptions& o, Canvas& canvas) {
  SetUp(canvas, o);
  const double f = o.font_px;
  FigureTitle(canvas, run, "Input status over time");
  DrawLegendRow(canvas, 9.0 * f, 2.5 * f,
                {{"fix", StatusColour(FixStatus::kFix), LegendEntry::Kind::kPatch},
                 {"float", StatusColour(FixStatus::kFloat), LegendEntry::Kind::kPatch},
                 {"single", StatusColour(FixStatus::kSingle), LegendEntry::Kind::kPatch},
                 {"none", StatusColour(FixStatus::kNone), LegendEntry::Kind::kPatch},
                 {"wrong fix (injected)", kWrongFix, LegendEntry::Kind::kPatch}});
  const std::vector<double> t = Times(run);
  struct Row {
    std::string label;
    std::function<FixStatus(std::size_t)> status;
    std::function<bool(std::size_t)> wrong;
  };
  std::vector<Row> rows;
  const bool have_gnss = !run.gnss.empty(), have_err = !run.gnss_errors.empty();
  for (int i = 0; i < kNumAntennas; ++i) {
    rows.push_back({"CLAS " + std::to_string(i + 1),
                    [&, i](std::size_t k) { return have_gnss ? run.gnss[k].clas[i].status : FixStatus::kNone; },
                    [&, i](std::size_t k) { return have_err && run.gnss_errors[k].clas[i].is_wrong_fix; }});
  }
  for (int m = 0; m < kNumPairs; ++m) {
    rows.push_back({"MB " + std::string(PairLabel(m)),
                    [&, m](std::size_t k) { return have_gnss ? run.gnss[k].moving_base[m].status : FixStatus::kNone; },
                    [&, m](std::size_t k) { return have_err && run.gnss_errors[k].moving_base[m].is_wrong_fix; }});
  }
  for (int i = 0; i < kNumAntennas; ++i) {
    rows.push_back({"RTK " + std::to_string(i + 1),
                    [&, i](std::size_t k) { return have_gnss ? run.gnss[k].rtk[i].status : FixStatus::kNone; },
                    [&, i](std::size_t k) { return have_err && run.gnss_errors[k].rtk[i].is_wrong_fix; }});
  }
  const double nrows = static_cast<double>(rows.size());
  const double right_margin = 6.5 * f;
  AxisSpec y{0.0, nrows, "", false, 2, false, false};
  Axes ax(canvas, {2.5 * f, 4.0 * f, canvas.width() - 2.5 * f - right_margin, canvas.height() - 4.0 * f},
          {t.front(), t.back(), "time [s]", false, 12, false}, y);
  ax.DrawFrame();
  const std::size_t n = t.size();
  ax.Clip();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y0 = nrows - r - 0.88, y1 = nrows - r - 0.12;  // row r from the top
    std::size_t k = 0;
    while (k < n) {
      const FixStatus s = rows[r].status(k);
      std::size_t j = k;
      while (j + 1 < n && rows[r].status(j + 1) == s) ++j;
      const double t0 = k == 0 ? t[0] : 0.5 * (t[k - 1] + t[k]);
      const double t1 = j + 1 >= n ? t[n - 1] : 0.5 * (t[j] + t[j + 1]);
      canvas.FillRect({ax.X(t0), ax.Y(y1), std::max(1.0, ax.X(t1) - ax.X(t0)), ax.Y(y0) - ax.Y(y1)}, StatusColour(s));
      k = j + 1;
    }
    std::vector<bool> wrong(n);
    for (std::size_t q = 0; q < n; ++q) wrong[q] = rows[r].wrong(q);
    for (const auto& s : Spans(t, wrong)) {
      const double x0 = ax.X(s.first), x1 = ax.X(s.second);
      // Lower third of the row, so the reported status (usually "fix") stays visible above it.
      const double row_h = ax.Y(y0) - ax.Y(y1);
      canvas.FillRect({x0, ax.Y(y0) - 0.38 * row_h, std::max(2.0, x1 - x0), 0.38 * row_h}, kWrongFix);
    }
  }
  ax.Unclip();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double yc = ax.Y(nrows - r - 0.5);
    canvas.Text(rows[r].label, ax.plot_rect().x - 0.5 * f, yc, HAlign::kRight, VAlign::kMiddle, 0.9);
    std::size_t fixes = 0;
    for (std::size_t k = 0; k < n; ++k) fixes += rows[r].status(k) == FixStatus::kFix ? 1 : 0;
    char buf[32];
    std::snprintf(buf, sizeof(buf), "fix %.1f%%", 100.0 * fixes / std::max<std::size_t>(1, n));
    canvas.Text(buf, ax.plot_rect().right() + 0.5 * f, yc, HAlign::kLeft, VAlign::kMiddle, 0.85);
    if (r == 3 || r == 9) {  // separators between CLAS, moving base and RTK groups
      cairo_t* cr = canvas.cr();
      const double ys = std::round(ax.Y(nrows - r - 1)) + 0.5;
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_set_line_width(cr, 1.0);
      cairo_move_to(cr, ax.plot_rect().x, ys);
      cairo_line_to(cr, ax.plot_rect().right(), ys);
      cairo_stroke(cr);
    }
  }
}

// ---------------------------------------------------------------- 6. CDFs

void DrawCdf(const RunData& run, const FigureOptions& o, Canvas& canvas) {
  SetUp(canvas, o);
  const double f = o.font_px;
  FigureTitle(canvas, run, "Error distributions (CDF over all epochs; invalid epochs never count; dashed: 95th percentile)");
  DrawLegendRow(canvas, 6.0 * f, 2.5 * f, MethodEntries(run));
  std::vector<ErrorSeries> errors;
  for (std::size_t m = 0; m < run.methods.size(); ++m) errors.push_back(ErrorsOf(run, m));
  struct Panel {
    const char* title;
    const char* x_label;
    std::vector<double> ErrorSeries::*series;
  };
  const std::array<Panel, 3> panels = {{
      {"(a) |heading error|", "|heading error| [deg]", &ErrorSeries::heading_deg},
      {"(b) |articulation error|", "|articulation error| [deg]", &ErrorSeries::articulation_deg},
      {"(c) horizontal position error", "horizontal error [m]", &ErrorSeries::horizontal_m},
  }};
  const double top = 4.2 * f, w = (canvas.width() - 0.5 * f) / 3.0;
  for (int p = 0; p < 3; ++p) {
    std::vector<std::vector<double>> sorted;
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (const auto& e : errors) {
      sorted.push_back(SortedFinite(e.*panels[p].series, true));
      if (sorted.back().empty()) continue;
      // Log axis from the 2nd percentile: exact zeros cannot be drawn on it anyway.
      const double q01 = Quantile(sorted.back(), 0.02);
      if (q01 > 0.0) lo = std::min(lo, q01);
      hi = std::max(hi, sorted.back().back());
    }
    if (!std::isfinite(lo) || !(hi > 0.0)) {
      lo = 1e-3;
      hi = 1.0;
    }
    Axes ax(canvas, {0.5 * f + p * w, top, w, canvas.height() - top - 0.3 * f}, {lo, hi, panels[p].x_label, true},
            {0.0, 1.0, "fraction of epochs [-]", false, 6});
    ax.DrawFrame();
    ax.Line({ax.x_lo(), ax.x_hi()}, {0.95, 0.95}, {kGrey, 1.0, true});
    for (std::size_t m = 0; m < sorted.size(); ++m) {
      const auto& s = sorted[m];
      if (s.empty()) continue;
      const Colour c = MethodColour(static_cast<int>(m));
      // Fraction over all epochs, so invalid epochs show as a CDF that never reaches 1.
      const double total = static_cast<double>(run.truth.size());
      std::vector<double> x, y;
      x.reserve(2 * s.size());
      y.reserve(2 * s.size());
      for (std::size_t k = 0; k < s.size(); ++k) {
        x.push_back(s[k]);
        y.push_back(k / total);
        x.push_back(s[k]);
        y.push_back((k + 1) / total);
      }
      ax.Line(x, y, {c, 2.0});
      const double p95 = Quantile(s, 0.95);
      ax.Line({p95, p95}, {0.0, 1.0}, {c.WithAlpha(0.8), 1.0, true});
    }
    ax.Title(panels[p].title);
  }
}

using DrawFn = void (*)(const RunData&, const FigureOptions&, Canvas&);

Image RenderWith(DrawFn draw, const RunData& run, const FigureOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("figure options: " + why);
  ValidateRunData(run);
  Canvas canvas(o.width_px, o.height_px);
  draw(run, o, canvas);
  return canvas.ToImage();
}

struct Figure2d {
  const char* stem;
  DrawFn draw;
};
constexpr std::array<Figure2d, 5> kFigures2d = {{{"trajectory", &DrawTrajectory},
                                                 {"errors_vs_time", &DrawErrors},
                                                 {"static_test", &DrawStatic},
                                                 {"input_status", &DrawStatus},
                                                 {"error_cdf", &DrawCdf}}};
constexpr const char* kSceneStem = "scene_3d";

}  // namespace

bool FigureOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (width_px < 200 || height_px < 150) return fail("width_px/height_px: at least 200 x 150");
  if (width_px > 8000 || height_px > 8000) return fail("width_px/height_px: at most 8000");
  if (!(font_px >= 4.0 && font_px <= 100.0)) return fail("font_px: must be in [4, 100]");
  if (!(outline_interval_sec > 0.0)) return fail("outline_interval_sec: must be > 0");
  if (scene_supersample < 1 || scene_supersample > 4) return fail("scene_supersample: must be in [1, 4]");
  return true;
}

void ValidateRunData(const RunData& run) {
  const std::size_t n = run.truth.size();
  const std::string who = "run '" + run.name + "': ";
  if (n == 0) throw InputError(who + "truth is empty, nothing to draw");
  for (std::size_t k = 1; k < n; ++k) {
    if (!(run.truth[k].t_sec > run.truth[k - 1].t_sec)) {
      throw InputError(who + "truth times must increase (epoch " + std::to_string(k) + ")");
    }
  }
  if (!run.gnss.empty() && run.gnss.size() != n) {
    throw InputError(who + "gnss has " + std::to_string(run.gnss.size()) + " epochs, truth " + std::to_string(n));
  }
  if (!run.gnss_errors.empty() && run.gnss_errors.size() != n) {
    throw InputError(who + "gnss_errors has " + std::to_string(run.gnss_errors.size()) + " epochs, truth " +
                     std::to_string(n));
  }
  if (run.methods.size() != run.estimates.size()) {
    throw InputError(who + std::to_string(run.methods.size()) + " method names but " +
                     std::to_string(run.estimates.size()) + " estimate series");
  }
  for (std::size_t m = 0; m < run.methods.size(); ++m) {
    if (run.estimates[m].size() != n) {
      throw InputError(who + "method '" + run.methods[m] + "' has " + std::to_string(run.estimates[m].size()) +
                       " estimates, truth " + std::to_string(n));
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (std::abs(run.estimates[m][k].t_sec - run.truth[k].t_sec) > 1e-6) {
        throw InputError(who + "method '" + run.methods[m] + "' epoch " + std::to_string(k) + " at t = " +
                         std::to_string(run.estimates[m][k].t_sec) + " s, truth at " +
                         std::to_string(run.truth[k].t_sec) + " s");
      }
    }
  }
}

Image RenderTrajectoryFigure(const RunData& run, const FigureOptions& o) { return RenderWith(&DrawTrajectory, run, o); }
Image RenderErrorsFigure(const RunData& run, const FigureOptions& o) { return RenderWith(&DrawErrors, run, o); }
std::size_t PlotStride(std::size_t epochs, int plot_max_epochs) {
  if (plot_max_epochs <= 0) return 1;
  const auto max_epochs = static_cast<std::size_t>(plot_max_epochs);
  return std::max<std::size_t>(1, (epochs + max_epochs - 1) / max_epochs);
}

void DecimateRun(RunData* run, std::size_t stride) {
  if (stride <= 1) return;
  auto keep = [stride](auto& v) {
    std::size_t j = 0;
    for (std::size_t k = 0; k < v.size(); k += stride) v[j++] = v[k];
    v.resize(j);
  };
  keep(run->truth);
  keep(run->gnss);
  keep(run->gnss_errors);
  for (auto& e : run->estimates) keep(e);
}

AngleSeriesDeg AngleSeriesForPlot(const RunData& run, bool heading) {
  // Truth unwrapped along time, each estimate within +-180 deg of its truth: a heading near
  // +-180 deg must not span the whole circle (which hides the noise).
  const std::size_t n = run.truth.size();
  std::vector<double> truth_rad(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double a = heading ? run.truth[k].heading_rad : run.truth[k].articulation_rad;
    truth_rad[k] = k == 0 ? WrapToPi(a) : truth_rad[k - 1] + WrapToPi(a - truth_rad[k - 1]);
  }
  AngleSeriesDeg out;
  out.truth_deg.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.truth_deg[k] = RadToDeg(truth_rad[k]);
  for (std::size_t m = 0; m < run.estimates.size(); ++m) {
    std::vector<double> v(n, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t k = 0; k < n && k < run.estimates[m].size(); ++k) {
      const StateEstimate& e = run.estimates[m][k];
      if (heading ? e.heading_valid : e.articulation_valid) {
        const double a = heading ? e.heading_rad : e.articulation_rad;
        v[k] = RadToDeg(truth_rad[k] + WrapToPi(a - truth_rad[k]));
      }
    }
    out.estimates_deg.push_back(std::move(v));
  }
  return out;
}

Image RenderStaticFigure(const RunData& run, const FigureOptions& o) { return RenderWith(&DrawStatic, run, o); }
Image RenderStatusFigure(const RunData& run, const FigureOptions& o) { return RenderWith(&DrawStatus, run, o); }
Image RenderCdfFigure(const RunData& run, const FigureOptions& o) { return RenderWith(&DrawCdf, run, o); }

std::vector<std::string> FigureFileNames(const FigureOptions& options) {
  std::vector<std::string> names;
  for (const auto& fig : kFigures2d) names.push_back(std::string(fig.stem) + ".png");
  if (GlContext::Available()) names.push_back(std::string(kSceneStem) + ".png");
  if (options.write_svg) {
    for (const auto& fig : kFigures2d) names.push_back(std::string(fig.stem) + ".svg");
  }
  return names;
}

std::vector<std::string> RenderAllFigures(const RunData& run, const std::string& out_dir, const FigureOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("figure options: " + why);
  ValidateRunData(run);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw RunError("cannot create '" + out_dir + "': " + ec.message());
  std::vector<std::string> written;
  auto path_of = [&](const std::string& stem, const char* ext) {
    return (std::filesystem::path(out_dir) / (stem + ext)).string();
  };
  for (const auto& fig : kFigures2d) {
    Canvas canvas(o.width_px, o.height_px);
    fig.draw(run, o, canvas);
    WritePngAtomic(canvas.ToImage(), path_of(fig.stem, ".png"));
    written.push_back(path_of(fig.stem, ".png"));
  }
  if (GlContext::Available()) {
    WritePngAtomic(RenderSceneFigure(run, o), path_of(kSceneStem, ".png"));
    written.push_back(path_of(kSceneStem, ".png"));
  } else {
    std::fprintf(stderr, "adtbench: 3-D figure skipped: this build has no off-screen GL (ADT_GL=off)\n");
  }
  if (o.write_svg) {
    for (const auto& fig : kFigures2d) {
      Canvas canvas(CanvasKind::kSvg, o.width_px, o.height_px);
      fig.draw(run, o, canvas);
      canvas.WriteAtomic(path_of(fig.stem, ".svg"));
      written.push_back(path_of(fig.stem, ".svg"));
    }
  }
  return written;
}

}  // namespace adt::render

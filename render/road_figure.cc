#include "render/road_figure.h"

#include <algorithm>
#include <cmath>

#include "render/figure.h"
#include "render/image.h"

namespace adt::render {

std::vector<std::pair<double, double>> FlagSpans(const std::vector<double>& t, const std::vector<char>& flags) {
  std::vector<std::pair<double, double>> spans;
  const std::size_t n = std::min(t.size(), flags.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (!flags[k]) continue;
    const double start = t[k];
    while (k + 1 < n && flags[k + 1]) ++k;
    spans.emplace_back(start, k + 1 < n ? t[k + 1] : t[k]);
  }
  return spans;
}

namespace {

// The route offset by d to its left (vertex normals from the neighbouring vertices).
std::pair<std::vector<double>, std::vector<double>> Offset(const std::vector<Eigen::Vector2d>& p, bool closed, double d) {
  std::vector<double> x, y;
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i) {
    const int a = closed ? (i - 1 + n) % n : std::max(i - 1, 0);
    const int b = closed ? (i + 1) % n : std::min(i + 1, n - 1);
    const Eigen::Vector2d t = (p[b] - p[a]).normalized();
    x.push_back(p[i].x() - d * t.y());
    y.push_back(p[i].y() + d * t.x());
  }
  if (closed && n > 0) {
    x.push_back(x.front());
    y.push_back(y.front());
  }
  return {x, y};
}

}  // namespace

void WriteRoadFigure(const RoadFigureData& d, const std::string& png_path) {
  Canvas canvas(1400, 620);
  const double widest = d.corridor_half_widths_m.empty()
                            ? 1.0
                            : *std::max_element(d.corridor_half_widths_m.begin(), d.corridor_half_widths_m.end());
  // Left: top view.
  double e0 = 1e300, e1 = -1e300, n0 = 1e300, n1 = -1e300;
  for (const auto& p : d.route_W) {
    e0 = std::min(e0, p.x()), e1 = std::max(e1, p.x()), n0 = std::min(n0, p.y()), n1 = std::max(n1, p.y());
  }
  if (d.route_W.empty()) e0 = n0 = 0.0, e1 = n1 = 1.0;
  const double margin = widest + 2.0;
  Axes map(canvas, {10, 40, 600, 570}, {e0 - margin, e1 + margin, "East [m]"}, {n0 - margin, n1 + margin, "North [m]"});
  map.SetEqualAspect();
  map.DrawFrame();
  map.Title(d.title.empty() ? "Route, corridors and front axle (truth)" : d.title);
  map.Clip();
  std::vector<double> rx, ry;
  for (const auto& p : d.route_W) rx.push_back(p.x()), ry.push_back(p.y());
  if (d.closed && !d.route_W.empty()) rx.push_back(rx.front()), ry.push_back(ry.front());
  std::vector<LegendEntry> map_legend;
  for (std::size_t c = 0; c < d.corridor_half_widths_m.size(); ++c) {
    const double w = d.corridor_half_widths_m[c];
    const Colour colour = MethodColour(static_cast<int>(c) + 3);
    for (double side : {-1.0, 1.0}) {
      const auto [x, y] = Offset(d.route_W, d.closed, side * w);
      map.Line(x, y, {colour, 1.0, true});
    }
    char label[48];
    std::snprintf(label, sizeof(label), "corridor +-%g m", w);
    map_legend.push_back({label, colour, LegendEntry::Kind::kLine, true});
  }
  map.Line(rx, ry, {kGrey, 1.5, false});
  std::vector<double> fx, fy;
  for (const auto& p : d.p_front_W) fx.push_back(p.x()), fy.push_back(p.y());
  map.Line(fx, fy, {kBlue, 1.5, false});
  map.Unclip();
  map_legend.insert(map_legend.begin(), {{"route", kGrey, LegendEntry::Kind::kLine, false},
                                         {"front axle", kBlue, LegendEntry::Kind::kLine, false}});
  DrawLegend(canvas, map.plot_rect(), map_legend, Corner::kTopRight);

  // Right: cross-track against time.
  double peak = widest;
  for (double e : d.front_xte_m) peak = std::max(peak, std::abs(e));
  for (double e : d.rear_xte_m) peak = std::max(peak, std::abs(e));
  const double t0 = d.t_sec.empty() ? 0.0 : d.t_sec.front(), t1 = d.t_sec.empty() ? 1.0 : d.t_sec.back();
  Axes ax(canvas, {620, 40, 770, 570}, {t0, std::max(t1, t0 + 1e-3), "time [s]"},
          {-1.1 * peak, 1.1 * peak, "cross-track, left + [m]"});
  ax.DrawFrame();
  ax.Title("Cross-track error against the route (truth)");
  for (const auto& [a, b] : FlagSpans(d.t_sec, d.fault)) ax.SpanX(a, b, kVermillion.WithAlpha(0.15));
  for (const auto& [a, b] : FlagSpans(d.t_sec, d.reacting)) ax.SpanX(a, b, kReddishPurple.WithAlpha(0.6), 0.0, 0.02);
  for (std::size_t c = 0; c < d.corridor_half_widths_m.size(); ++c) {
    const double w = d.corridor_half_widths_m[c];
    const Colour colour = MethodColour(static_cast<int>(c) + 3);
    for (double side : {-1.0, 1.0}) ax.Line({t0, t1}, {side * w, side * w}, {colour, 1.0, true});
  }
  ax.Line(d.t_sec, d.front_xte_m, {kBlue, 1.3, false});
  ax.Line(d.t_sec, d.rear_xte_m, {kOrange, 1.3, false});
  DrawLegend(canvas, ax.plot_rect(),
             {{"front axle", kBlue, LegendEntry::Kind::kLine, false},
              {"rear bogie", kOrange, LegendEntry::Kind::kLine, false},
              {"injected fault", kVermillion.WithAlpha(0.3), LegendEntry::Kind::kPatch, false},
              {"safety reaction", kReddishPurple, LegendEntry::Kind::kPatch, false}},
             Corner::kTopRight);
  WritePngAtomic(canvas.ToImage(), png_path);
}

}  // namespace adt::render

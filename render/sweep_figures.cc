#include "render/sweep_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "render/figure.h"

namespace adt::render {

namespace {

std::string Compact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

// Sequential colour-blind-safe ramp (viridis-like, five anchors interpolated).
Colour Ramp(double t) {
  static const Colour kAnchors[] = {FromRgb(68, 1, 84), FromRgb(59, 82, 139), FromRgb(33, 145, 140),
                                    FromRgb(94, 201, 98), FromRgb(253, 231, 37)};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  const Colour& a = kAnchors[i];
  const Colour& b = kAnchors[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b), 1.0};
}

}  // namespace

Image RenderSweepLinePlot(const SweepLinePlot& plot, int width_px, int height_px) {
  for (const auto& s : plot.series) {
    if (s.mean.size() != plot.x.size() || s.lo.size() != plot.x.size() || s.hi.size() != plot.x.size()) {
      throw InputError("sweep figure '" + plot.title + "': series '" + s.label + "' does not match the parameter values");
    }
  }
  Canvas canvas(width_px, height_px);
  canvas.set_font_px(16.0);
  const double f = canvas.font_px();
  canvas.FillRect({0, 0, static_cast<double>(width_px), static_cast<double>(height_px)}, FromRgb(255, 255, 255));
  canvas.Text(plot.title, 0.9 * f, 0.6 * f, HAlign::kLeft, VAlign::kTop, 1.25, true);
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (double x : plot.x) {
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
  }
  for (const auto& s : plot.series) {
    for (std::size_t i = 0; i < plot.x.size(); ++i) {
      for (double v : {s.lo[i], s.hi[i], s.mean[i]}) {
        if (std::isfinite(v)) {
          y_lo = std::min(y_lo, v);
          y_hi = std::max(y_hi, v);
        }
      }
    }
  }
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1;
  if (x_hi <= x_lo) x_lo -= 0.5, x_hi += 0.5;
  if (!std::isfinite(y_lo)) y_lo = 0, y_hi = 1;
  y_lo = std::min(0.0, y_lo);  // errors are >= 0: show them from zero
  if (y_hi <= y_lo) y_hi = y_lo + 1;
  Axes ax(canvas, {0.5 * f, 4.5 * f, width_px - 1.0 * f, height_px - 5.0 * f}, {x_lo, x_hi, plot.x_label},
          {y_lo, y_hi, plot.y_label});
  ax.DrawFrame();
  std::vector<LegendEntry> entries;
  for (std::size_t m = 0; m < plot.series.size(); ++m) {
    const SweepSeries& s = plot.series[m];
    const Colour c = MethodColour(static_cast<int>(m));
    std::vector<double> px, py;
    for (std::size_t i = 0; i < plot.x.size(); ++i) {
      if (std::isfinite(s.lo[i]) && std::isfinite(s.hi[i])) {
        px.push_back(plot.x[i]);
        py.push_back(s.hi[i]);
      }
    }
    for (std::size_t i = plot.x.size(); i-- > 0;) {
      if (std::isfinite(s.lo[i]) && std::isfinite(s.hi[i])) {
        px.push_back(plot.x[i]);
        py.push_back(s.lo[i]);
      }
    }
    if (px.size() >= 4) ax.Polygon(px, py, c.WithAlpha(0.15), {c.WithAlpha(0.0), 0.0});
    ax.Line(plot.x, s.mean, {c, 2.0, m > 0});
    ax.Points(plot.x, s.mean, c, 4.0);
    entries.push_back({s.label + " (mean, band: min-max over seeds)", c, LegendEntry::Kind::kLine, m > 0});
  }
  DrawLegendRow(canvas, ax.plot_rect().x, 2.5 * f, entries);
  return canvas.ToImage();
}

Image RenderSweepHeatMap(const SweepHeatMap& map, int width_px, int height_px) {
  const std::size_t nx = map.x_values.size();
  const std::size_t ny = map.y_values.size();
  if (map.values.size() != ny) throw InputError("sweep heat map '" + map.title + "': row count does not match");
  for (const auto& row : map.values) {
    if (row.size() != nx) throw InputError("sweep heat map '" + map.title + "': column count does not match");
  }
  Canvas canvas(width_px, height_px);
  canvas.set_font_px(16.0);
  const double f = canvas.font_px();
  canvas.FillRect({0, 0, static_cast<double>(width_px), static_cast<double>(height_px)}, FromRgb(255, 255, 255));
  canvas.Text(map.title, 0.9 * f, 0.6 * f, HAlign::kLeft, VAlign::kTop, 1.25, true);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& row : map.values) {
    for (double v : row) {
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (hi <= lo) hi = lo + 1e-12;
  const Rect area{9.0 * f, 4.0 * f, width_px - 16.0 * f, height_px - 9.0 * f};
  const double cw = area.w / std::max<std::size_t>(1, nx);
  const double ch = area.h / std::max<std::size_t>(1, ny);
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const double v = map.values[j][i];
      const Rect cell{area.x + i * cw, area.y + (ny - 1 - j) * ch, cw - 1, ch - 1};
      const double t = (v - lo) / (hi - lo);
      canvas.FillRect(cell, std::isfinite(v) ? Ramp(t) : FromRgb(220, 220, 220));
      const Colour text = (!std::isfinite(v) || t > 0.6) ? kBlack : FromRgb(255, 255, 255);
      canvas.Text(std::isfinite(v) ? Compact(v) : "n/a", cell.x + 0.5 * cw, cell.y + 0.5 * ch, HAlign::kCenter,
                  VAlign::kMiddle, 1.0, false, text);
    }
  }
  for (std::size_t i = 0; i < nx; ++i) {
    canvas.Text(map.x_values[i], area.x + (i + 0.5) * cw, area.bottom() + 0.6 * f, HAlign::kCenter, VAlign::kTop);
  }
  for (std::size_t j = 0; j < ny; ++j) {
    canvas.Text(map.y_values[j], area.x - 0.5 * f, area.y + (ny - 1 - j + 0.5) * ch, HAlign::kRight, VAlign::kMiddle);
  }
  canvas.Text(map.x_label, area.x + 0.5 * area.w, area.bottom() + 2.4 * f, HAlign::kCenter, VAlign::kTop);
  canvas.Text(map.y_label, 0.9 * f, 2.6 * f, HAlign::kLeft, VAlign::kTop);
  // Colour bar.
  const Rect bar{area.right() + 2.0 * f, area.y, 1.5 * f, area.h};
  for (int k = 0; k < 100; ++k) {
    canvas.FillRect({bar.x, bar.y + bar.h * (1.0 - (k + 1) / 100.0), bar.w, bar.h / 100.0 + 1}, Ramp((k + 0.5) / 100.0));
  }
  canvas.Text(Compact(hi), bar.right() + 0.4 * f, bar.y, HAlign::kLeft, VAlign::kTop);
  canvas.Text(Compact(lo), bar.right() + 0.4 * f, bar.bottom(), HAlign::kLeft, VAlign::kBottom);
  return canvas.ToImage();
}

}  // namespace adt::render

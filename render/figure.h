// 2-D figure composition on cairo: a Canvas (raster image, SVG or PDF), Axes that map data to
// pixels with nice ticks, grid, tick labels and axis labels with units, polylines that keep their
// spikes when decimated, scatter points, shaded time spans, legends and titles, all in the
// Okabe-Ito palette (distinguishable with the common colour-vision deficiencies). Text is cairo's
// anti-aliased toy text in DejaVu Sans (fonts-dejavu-core).
//
// Usage:
//   Canvas canvas(800, 500);                            // white raster canvas, pixels
//   Axes ax(canvas, {70, 40, 700, 400},
//           AxisSpec{0.0, 600.0, "time [s]"}, AxisSpec{-1.0, 1.0, "heading error [deg]"});
//   ax.DrawFrame();
//   ax.Line(t_sec, err_deg, kPalette[1], 1.5);         // NaN values break the line
//   DrawLegend(canvas, ax.plot_rect(), {{"proposed", kPalette[1]}});
//   Image img = canvas.ToImage();
//
// Coordinates: canvas pixels, origin top-left, y down. Data y grows upwards.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "render/image.h"
#include "render/ticks.h"

typedef struct _cairo cairo_t;
typedef struct _cairo_surface cairo_surface_t;

namespace adt::render {

struct Colour {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;
  Colour WithAlpha(double alpha) const { return {r, g, b, alpha}; }
  Rgba8 ToRgba8() const;
};
constexpr Colour FromRgb(int r, int g, int b) { return {r / 255.0, g / 255.0, b / 255.0, 1.0}; }

// Okabe & Ito (2008) colour-blind-safe palette.
inline constexpr Colour kBlack = FromRgb(0, 0, 0);
inline constexpr Colour kOrange = FromRgb(230, 159, 0);
inline constexpr Colour kSkyBlue = FromRgb(86, 180, 233);
inline constexpr Colour kBluishGreen = FromRgb(0, 158, 115);
inline constexpr Colour kYellow = FromRgb(240, 228, 66);
inline constexpr Colour kBlue = FromRgb(0, 114, 178);
inline constexpr Colour kVermillion = FromRgb(213, 94, 0);
inline constexpr Colour kReddishPurple = FromRgb(204, 121, 167);
inline constexpr Colour kGrey = FromRgb(150, 150, 150);
// Colour of method i in every figure (cycles after 6): vermillion, blue, bluish green, purple,
// orange, sky blue. Black is reserved for truth.
Colour MethodColour(int method_index);

struct Rect {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;  // pixels, top-left corner and size
  double right() const { return x + w; }
  double bottom() const { return y + h; }
};

enum class CanvasKind { kImage, kSvg, kPdf };
enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

// A drawing surface that owns its cairo surface and context. Not copyable.
class Canvas {
 public:
  // A raster canvas, filled white.
  Canvas(int width_px, int height_px);
  // A vector canvas whose bytes are kept in memory until WriteAtomic(); kind must be kSvg or kPdf.
  Canvas(CanvasKind kind, int width_px, int height_px);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() { return cr_; }
  int width() const { return width_px_; }
  int height() const { return height_px_; }
  CanvasKind kind() const { return kind_; }

  // When false, all Text() calls draw nothing (golden images without font rasterisation).
  void set_draw_text(bool on) { draw_text_ = on; }
  bool draw_text() const { return draw_text_; }
  // Base font size in pixels; Text() sizes are multiples of it.
  void set_font_px(double px) { font_px_ = px; }
  double font_px() const { return font_px_; }

  // Draws `text` anchored at (x, y); size is relative to font_px(); angle in radians (ccw on
  // screen is negative, as in cairo). Returns the text advance width in pixels (0 if disabled).
  double Text(const std::string& text, double x, double y, HAlign h = HAlign::kLeft,
              VAlign v = VAlign::kBaseline, double size = 1.0, bool bold = false,
              const Colour& colour = kBlack, double angle_rad = 0.0);
  double TextWidth(const std::string& text, double size = 1.0, bool bold = false);

  void FillRect(const Rect& r, const Colour& c);
  // Pastes an image (e.g. a GL render) with its top-left corner at (x, y).
  void DrawImage(const Image& image, double x, double y);

  // Raster canvas only: the pixels so far.
  Image ToImage();
  // Vector canvas only: finishes the document and writes it atomically to `path`.
  void WriteAtomic(const std::string& path);

 private:
  CanvasKind kind_;
  int width_px_;
  int height_px_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  std::unique_ptr<std::string> vector_bytes_;  // stable address for cairo's write callback
  bool draw_text_ = true;
  double font_px_ = 14.0;
};

struct AxisSpec {
  double lo = 0.0;
  double hi = 1.0;
  std::string label;  // with unit, e.g. "time [s]"
  bool log = false;   // decade ticks; lo must be > 0
  int max_ticks = 7;
  bool expand_to_ticks = true;  // widen the range to the outer ticks
  bool show_ticks = true;       // false: no ticks, tick labels or grid on this axis
};

struct LineStyle {
  Colour colour = kBlack;
  double width_px = 1.5;
  bool dashed = false;
};

// One plotting area on a canvas.
class Axes {
 public:
  // `outer` is the area available for the plot including tick labels and axis labels.
  Axes(Canvas& canvas, const Rect& outer, const AxisSpec& x, const AxisSpec& y);

  // Widens the x or y range so one data unit has the same pixel length on both axes.
  void SetEqualAspect();
  // Background, grid, frame, ticks, tick labels, axis labels; call before drawing data.
  void DrawFrame();
  // Title above the plot area, left-aligned.
  void Title(const std::string& text);

  // Data -> canvas pixels.
  double X(double x) const;
  double Y(double y) const;
  const Rect& plot_rect() const { return plot_; }
  const Ticks& x_ticks() const { return x_ticks_; }
  const Ticks& y_ticks() const { return y_ticks_; }
  double x_lo() const { return x_lo_; }
  double x_hi() const { return x_hi_; }
  double y_lo() const { return y_lo_; }
  double y_hi() const { return y_hi_; }

  // A polyline clipped to the plot area. Non-finite values break it. Series whose x is
  // non-decreasing are reduced to first/min/max/last per pixel column (spikes survive); others
  // drop points closer than half a pixel to the last kept one.
  void Line(const std::vector<double>& x, const std::vector<double>& y, const LineStyle& style);
  // Filled circles of the given radius; points falling on an already drawn pixel are skipped.
  void Points(const std::vector<double>& x, const std::vector<double>& y, const Colour& colour,
              double radius_px);
  // A closed polygon in data coordinates, filled and/or outlined.
  void Polygon(const std::vector<double>& x, const std::vector<double>& y, const Colour& fill,
               const LineStyle& outline);
  // A vertical band between x0 and x1 over the full plot height, or over the fraction
  // [y_frac0, y_frac1] of it measured from the bottom.
  void SpanX(double x0, double x1, const Colour& colour, double y_frac0 = 0.0, double y_frac1 = 1.0);
  // Clip subsequent cairo drawing to the plot area (balanced by Unclip()).
  void Clip();
  void Unclip();

 private:
  Canvas& canvas_;
  Rect plot_;
  AxisSpec x_spec_, y_spec_;
  Ticks x_ticks_, y_ticks_;
  double x_lo_, x_hi_, y_lo_, y_hi_;
  void ComputeTicks();
};

struct LegendEntry {
  enum class Kind { kLine, kPatch, kMarker };
  std::string label;
  Colour colour = kBlack;
  Kind kind = Kind::kLine;
  bool dashed = false;
};
enum class Corner { kTopLeft, kTopRight, kBottomLeft, kBottomRight };
// A boxed legend inside `area`, at the given corner.
void DrawLegend(Canvas& canvas, const Rect& area, const std::vector<LegendEntry>& entries,
                Corner corner = Corner::kTopRight);
// A one-row legend starting at (x, y) (top-left), entries side by side. Returns its height.
double DrawLegendRow(Canvas& canvas, double x, double y, const std::vector<LegendEntry>& entries);

// Min/max decimation of one continuous polyline already in pixels, x non-decreasing: per integer
// pixel column keeps the first, the minimum-y, the maximum-y and the last point, in order.
struct PointPx {
  double x = 0.0, y = 0.0;
};
std::vector<PointPx> DecimateMinMax(const std::vector<PointPx>& points);

}  // namespace adt::render

#include "render/figure.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "core/angles.h"
#include "core/csv.h"
#include "core/error.h"

namespace adt::render {
namespace {

void SetColour(cairo_t* cr, const Colour& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// Keeps coordinates of far-off-screen points in a range cairo's fixed point handles.
double ClampPx(double v) { return std::clamp(v, -1e5, 1e5); }

}  // namespace

Rgba8 Colour::ToRgba8() const {
  auto q = [](double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  return Rgba8{q(r), q(g), q(b), q(a)};
}

Colour MethodColour(int method_index) {
  static constexpr std::array<Colour, 6> kCycle = {kVermillion, kBlue, kBluishGreen, kReddishPurple,
                                                   kOrange, kSkyBlue};
  return kCycle[static_cast<std::size_t>(method_index) % kCycle.size()];
}

Canvas::Canvas(int width_px, int height_px) : kind_(CanvasKind::kImage), width_px_(width_px), height_px_(height_px) {
  if (width_px <= 0 || height_px <= 0) throw RunError("canvas size must be positive");
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px);
  cr_ = cairo_create(surface_);
  FillRect({0, 0, static_cast<double>(width_px), static_cast<double>(height_px)}, FromRgb(255, 255, 255));
}

Canvas::Canvas(CanvasKind kind, int width_px, int height_px)
    : kind_(kind), width_px_(width_px), height_px_(height_px), vector_bytes_(std::make_unique<std::string>()) {
  if (width_px <= 0 || height_px <= 0) throw RunError("canvas size must be positive");
  if (kind == CanvasKind::kSvg) {
    surface_ = cairo_svg_surface_create_for_stream(&AppendToString, vector_bytes_.get(), width_px, height_px);
  } else if (kind == CanvasKind::kPdf) {
    surface_ = cairo_pdf_surface_create_for_stream(&AppendToString, vector_bytes_.get(), width_px, height_px);
  } else {
    throw RunError("Canvas(kind, ...) is for vector canvases; use Canvas(w, h) for images");
  }
  cr_ = cairo_create(surface_);
  FillRect({0, 0, static_cast<double>(width_px), static_cast<double>(height_px)}, FromRgb(255, 255, 255));
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

double Canvas::TextWidth(const std::string& text, double size, bool bold) {
  if (!draw_text_) return 0.0;
  cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, font_px_ * size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, text.c_str(), &ext);
  return ext.x_advance;
}

double Canvas::Text(const std::string& text, double x, double y, HAlign h, VAlign v, double size, bool bold,
                    const Colour& colour, double angle_rad) {
  if (!draw_text_ || text.empty()) return 0.0;
  cairo_save(cr_);
  cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, font_px_ * size);
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr_, options);
  cairo_font_options_destroy(options);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, text.c_str(), &ext);
  cairo_font_extents_t fext;
  cairo_font_extents(cr_, &fext);
  double dx = 0.0, dy = 0.0;
  if (h == HAlign::kCenter) dx = -ext.x_advance / 2.0;
  if (h == HAlign::kRight) dx = -ext.x_advance;
  // Vertical anchors use the font's ascent (not the string's ink) so labels line up.
  const double cap = 0.72 * font_px_ * size;
  if (v == VAlign::kTop) dy = cap;
  if (v == VAlign::kMiddle) dy = cap / 2.0;
  if (v == VAlign::kBottom) dy = -fext.descent;
  cairo_translate(cr_, x, y);
  cairo_rotate(cr_, angle_rad);
  cairo_move_to(cr_, dx, dy);
  SetColour(cr_, colour);
  cairo_show_text(cr_, text.c_str());
  cairo_restore(cr_);
  return ext.x_advance;
}

void Canvas::FillRect(const Rect& r, const Colour& c) {
  cairo_save(cr_);
  SetColour(cr_, c);
  cairo_rectangle(cr_, r.x, r.y, r.w, r.h);
  cairo_fill(cr_);
  cairo_restore(cr_);
}

void Canvas::DrawImage(const Image& image, double x, double y) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width, image.height);
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int j = 0; j < image.height; ++j) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(j) * stride);
    for (int i = 0; i < image.width; ++i) {
      const Rgba8& p = image.at(i, j);
      const std::uint32_t a = p.a;
      row[i] = (a << 24) | (((p.r * a + 127) / 255) << 16) | (((p.g * a + 127) / 255) << 8) | ((p.b * a + 127) / 255);
    }
  }
  cairo_surface_mark_dirty(s);
  cairo_save(cr_);
  cairo_set_source_surface(cr_, s, x, y);
  cairo_paint(cr_);
  cairo_restore(cr_);
  cairo_surface_destroy(s);
}

Image Canvas::ToImage() {
  if (kind_ != CanvasKind::kImage) throw RunError("Canvas::ToImage on a vector canvas");
  cairo_surface_flush(surface_);
  return ImageFromArgb32(cairo_image_surface_get_data(surface_), cairo_image_surface_get_stride(surface_), width_px_,
                         height_px_);
}

void Canvas::WriteAtomic(const std::string& path) {
  if (kind_ == CanvasKind::kImage) throw RunError("Canvas::WriteAtomic on a raster canvas; use ToImage");
  cairo_surface_finish(surface_);
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) throw RunError("cannot finish vector figure " + path);
  WriteFileAtomic(path, *vector_bytes_);
}

Axes::Axes(Canvas& canvas, const Rect& outer, const AxisSpec& x, const AxisSpec& y)
    : canvas_(canvas), x_spec_(x), y_spec_(y) {
  const double f = canvas.font_px();
  const double left = 5.2 * f, bottom = 3.3 * f, top = 1.9 * f, right = 1.0 * f;
  plot_ = {outer.x + left, outer.y + top, std::max(10.0, outer.w - left - right),
           std::max(10.0, outer.h - top - bottom)};
  x_lo_ = x.lo;
  x_hi_ = x.hi;
  y_lo_ = y.lo;
  y_hi_ = y.hi;
  ComputeTicks();
}

void Axes::ComputeTicks() {
  auto make = [](const AxisSpec& spec, double& lo, double& hi, double length_px) {
    const int max_ticks = std::clamp(static_cast<int>(length_px / 55.0) + 1, 3, std::max(3, spec.max_ticks));
    Ticks t = spec.log ? LogTicks(lo, hi) : NiceTicks(lo, hi, max_ticks);
    if (spec.expand_to_ticks || !(hi > lo)) {
      lo = t.lo;
      hi = t.hi;
    } else {
      // Keep only ticks inside the given range.
      Ticks kept = t;
      kept.values.clear();
      kept.labels.clear();
      for (std::size_t i = 0; i < t.values.size(); ++i) {
        if (t.values[i] >= lo - 1e-9 * t.step && t.values[i] <= hi + 1e-9 * t.step) {
          kept.values.push_back(t.values[i]);
          kept.labels.push_back(t.labels[i]);
        }
      }
      t = kept;
    }
    return t;
  };
  x_ticks_ = make(x_spec_, x_lo_, x_hi_, plot_.w);
  y_ticks_ = make(y_spec_, y_lo_, y_hi_, plot_.h);
  if (!x_spec_.show_ticks) x_ticks_.values.clear(), x_ticks_.labels.clear();
  if (!y_spec_.show_ticks) y_ticks_.values.clear(), y_ticks_.labels.clear();
}

void Axes::SetEqualAspect() {
  const double sx = (x_hi_ - x_lo_) / plot_.w, sy = (y_hi_ - y_lo_) / plot_.h;  // data units per px
  if (sx > sy) {
    const double mid = 0.5 * (y_lo_ + y_hi_), half = 0.5 * sx * plot_.h;
    y_lo_ = mid - half;
    y_hi_ = mid + half;
  } else {
    const double mid = 0.5 * (x_lo_ + x_hi_), half = 0.5 * sy * plot_.w;
    x_lo_ = mid - half;
    x_hi_ = mid + half;
  }
  // Ticks inside the widened range, without widening it again.
  x_spec_.expand_to_ticks = false;
  y_spec_.expand_to_ticks = false;
  ComputeTicks();
}

double Axes::X(double x) const {
  if (x_spec_.log) {
    return plot_.x + plot_.w * (std::log10(std::max(x, 1e-300)) - std::log10(x_lo_)) /
                         (std::log10(x_hi_) - std::log10(x_lo_));
  }
  return plot_.x + plot_.w * (x - x_lo_) / (x_hi_ - x_lo_);
}

double Axes::Y(double y) const {
  if (y_spec_.log) {
    return plot_.bottom() - plot_.h * (std::log10(std::max(y, 1e-300)) - std::log10(y_lo_)) /
                                (std::log10(y_hi_) - std::log10(y_lo_));
  }
  return plot_.bottom() - plot_.h * (y - y_lo_) / (y_hi_ - y_lo_);
}

void Axes::DrawFrame() {
  cairo_t* cr = canvas_.cr();
  const double f = canvas_.font_px();
  canvas_.FillRect(plot_, FromRgb(255, 255, 255));
  cairo_save(cr);
  cairo_set_line_width(cr, 1.0);
  SetColour(cr, FromRgb(225, 225, 225));
  // Grid on whole pixels + 0.5 so one-pixel lines stay sharp.
  for (double v : x_ticks_.values) {
    const double px = std::round(X(v)) + 0.5;
    cairo_move_to(cr, px, plot_.y);
    cairo_line_to(cr, px, plot_.bottom());
  }
  for (double v : y_ticks_.values) {
    const double py = std::round(Y(v)) + 0.5;
    cairo_move_to(cr, plot_.x, py);
    cairo_line_to(cr, plot_.right(), py);
  }
  cairo_stroke(cr);
  SetColour(cr, FromRgb(60, 60, 60));
  cairo_rectangle(cr, std::round(plot_.x) + 0.5, std::round(plot_.y) + 0.5, std::round(plot_.w), std::round(plot_.h));
  cairo_stroke(cr);
  for (std::size_t i = 0; i < x_ticks_.values.size(); ++i) {
    const double px = std::round(X(x_ticks_.values[i])) + 0.5;
    cairo_move_to(cr, px, plot_.bottom());
    cairo_line_to(cr, px, plot_.bottom() + 5);
    canvas_.Text(x_ticks_.labels[i], px, plot_.bottom() + 7, HAlign::kCenter, VAlign::kTop, 0.9);
  }
  for (std::size_t i = 0; i < y_ticks_.values.size(); ++i) {
    const double py = std::round(Y(y_ticks_.values[i])) + 0.5;
    cairo_move_to(cr, plot_.x - 5, py);
    cairo_line_to(cr, plot_.x, py);
    canvas_.Text(y_ticks_.labels[i], plot_.x - 7, py, HAlign::kRight, VAlign::kMiddle, 0.9);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
  canvas_.Text(x_spec_.label, plot_.x + plot_.w / 2, plot_.bottom() + 2.1 * f, HAlign::kCenter, VAlign::kTop);
  canvas_.Text(y_spec_.label, plot_.x - 4.4 * f, plot_.y + plot_.h / 2, HAlign::kCenter, VAlign::kTop, 1.0,
               false, kBlack, -kPi / 2);
}

void Axes::Title(const std::string& text) {
  canvas_.Text(text, plot_.x, plot_.y - 0.55 * canvas_.font_px(), HAlign::kLeft, VAlign::kBaseline, 1.1, true);
}

void Axes::Clip() {
  cairo_save(canvas_.cr());
  cairo_rectangle(canvas_.cr(), plot_.x, plot_.y, plot_.w, plot_.h);
  cairo_clip(canvas_.cr());
}

void Axes::Unclip() { cairo_restore(canvas_.cr()); }

std::vector<PointPx> DecimateMinMax(const std::vector<PointPx>& points) {
  std::vector<PointPx> out;
  std::size_t i = 0;
  while (i < points.size()) {
    const double column = std::floor(points[i].x);
    std::size_t j = i, i_min = i, i_max = i;
    while (j < points.size() && std::floor(points[j].x) == column) {
      if (points[j].y < points[i_min].y) i_min = j;
      if (points[j].y > points[i_max].y) i_max = j;
      ++j;
    }
    // First, extremes in time order, last: the drawn envelope is exact at pixel resolution.
    std::array<std::size_t, 4> keep = {i, std::min(i_min, i_max), std::max(i_min, i_max), j - 1};
    std::size_t prev = points.size();
    for (std::size_t k : keep) {
      if (k != prev) out.push_back(points[k]);
      prev = k;
    }
    i = j;
  }
  return out;
}

void Axes::Line(const std::vector<double>& x, const std::vector<double>& y, const LineStyle& style) {
  const std::size_t n = std::min(x.size(), y.size());
  bool monotone = true;
  for (std::size_t i = 1; i < n && monotone; ++i) {
    if (std::isfinite(x[i]) && std::isfinite(x[i - 1]) && x[i] < x[i - 1]) monotone = false;
  }
  cairo_t* cr = canvas_.cr();
  Clip();
  SetColour(cr, style.colour);
  cairo_set_line_width(cr, style.width_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (style.dashed) {
    const double dash[2] = {6.0, 4.0};
    cairo_set_dash(cr, dash, 2, 0.0);
  }
  std::vector<PointPx> piece;
  auto flush = [&]() {
    if (piece.empty()) return;
    const std::vector<PointPx> pts = monotone ? DecimateMinMax(piece) : piece;
    cairo_move_to(cr, ClampPx(pts[0].x), ClampPx(pts[0].y));
    if (pts.size() == 1) cairo_line_to(cr, ClampPx(pts[0].x), ClampPx(pts[0].y));  // a dot
    for (std::size_t k = 1; k < pts.size(); ++k) cairo_line_to(cr, ClampPx(pts[k].x), ClampPx(pts[k].y));
    cairo_stroke(cr);
    piece.clear();
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      flush();
      continue;
    }
    const PointPx p{X(x[i]), Y(y[i])};
    if (!monotone && !piece.empty()) {
      const PointPx& last = piece.back();
      if (std::abs(p.x - last.x) < 0.5 && std::abs(p.y - last.y) < 0.5 && i + 1 < n) continue;
    }
    piece.push_back(p);
  }
  flush();
  Unclip();
}

void Axes::Points(const std::vector<double>& x, const std::vector<double>& y, const Colour& colour,
                  double radius_px) {
  const std::size_t n = std::min(x.size(), y.size());
  const int w = static_cast<int>(std::ceil(plot_.w)) + 2, h = static_cast<int>(std::ceil(plot_.h)) + 2;
  std::vector<bool> drawn(static_cast<std::size_t>(w) * h, false);
  cairo_t* cr = canvas_.cr();
  Clip();
  SetColour(cr, colour);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const double px = X(x[i]), py = Y(y[i]);
    const int ix = static_cast<int>(std::floor(px - plot_.x)), iy = static_cast<int>(std::floor(py - plot_.y));
    if (ix < -1 || iy < -1 || ix > w - 2 || iy > h - 2) continue;
    const std::size_t key = static_cast<std::size_t>(iy + 1) * w + (ix + 1);
    if (drawn[key]) continue;
    drawn[key] = true;
    cairo_new_sub_path(cr);
    cairo_arc(cr, px, py, radius_px, 0, 2 * kPi);
  }
  cairo_fill(cr);
  Unclip();
}

void Axes::Polygon(const std::vector<double>& x, const std::vector<double>& y, const Colour& fill,
                   const LineStyle& outline) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return;
  cairo_t* cr = canvas_.cr();
  Clip();
  cairo_move_to(cr, ClampPx(X(x[0])), ClampPx(Y(y[0])));
  for (std::size_t i = 1; i < n; ++i) cairo_line_to(cr, ClampPx(X(x[i])), ClampPx(Y(y[i])));
  cairo_close_path(cr);
  SetColour(cr, fill);
  cairo_fill_preserve(cr);
  SetColour(cr, outline.colour);
  cairo_set_line_width(cr, outline.width_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke(cr);
  Unclip();
}

void Axes::SpanX(double x0, double x1, const Colour& colour, double y_frac0, double y_frac1) {
  const double a = std::clamp(X(x0), plot_.x, plot_.right()), b = std::clamp(X(x1), plot_.x, plot_.right());
  // At least one pixel wide, so single-epoch events stay visible on long runs.
  const double left = std::min(a, b), width = std::max(1.0, std::abs(b - a));
  const double top = plot_.bottom() - y_frac1 * plot_.h, height = (y_frac1 - y_frac0) * plot_.h;
  canvas_.FillRect({left, top, width, height}, colour);
}

namespace {

void DrawLegendSymbol(Canvas& canvas, const LegendEntry& e, double x, double y_mid, double len) {
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  SetColour(cr, e.colour);
  switch (e.kind) {
    case LegendEntry::Kind::kLine:
      cairo_set_line_width(cr, 2.5);
      if (e.dashed) {
        const double dash[2] = {6.0, 4.0};
        cairo_set_dash(cr, dash, 2, 0.0);
      }
      cairo_move_to(cr, x, y_mid);
      cairo_line_to(cr, x + len, y_mid);
      cairo_stroke(cr);
      break;
    case LegendEntry::Kind::kPatch:
      cairo_rectangle(cr, x, y_mid - 0.35 * canvas.font_px(), len, 0.7 * canvas.font_px());
      cairo_fill(cr);
      break;
    case LegendEntry::Kind::kMarker:
      cairo_arc(cr, x + len / 2, y_mid, 0.3 * canvas.font_px(), 0, 2 * kPi);
      cairo_fill(cr);
      break;
  }
  cairo_restore(cr);
}

}  // namespace

void DrawLegend(Canvas& canvas, const Rect& area, const std::vector<LegendEntry>& entries, Corner corner) {
  if (entries.empty()) return;
  const double f = canvas.font_px(), row = 1.45 * f, sym = 1.8 * f, pad = 0.6 * f;
  double text_w = 0.0;
  for (const auto& e : entries) text_w = std::max(text_w, canvas.TextWidth(e.label, 0.9));
  const double w = pad + sym + 0.5 * f + text_w + pad, h = 2 * pad + row * entries.size() - (row - f);
  const bool right = corner == Corner::kTopRight || corner == Corner::kBottomRight;
  const bool bottom = corner == Corner::kBottomLeft || corner == Corner::kBottomRight;
  const double x = right ? area.right() - w - 0.6 * f : area.x + 0.6 * f;
  const double y = bottom ? area.bottom() - h - 0.6 * f : area.y + 0.6 * f;
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_rectangle(cr, std::round(x) + 0.5, std::round(y) + 0.5, std::round(w), std::round(h));
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  cairo_restore(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double y_mid = y + pad + 0.5 * f + i * row;
    DrawLegendSymbol(canvas, entries[i], x + pad, y_mid, sym);
    canvas.Text(entries[i].label, x + pad + sym + 0.5 * f, y_mid, HAlign::kLeft, VAlign::kMiddle, 0.9);
  }
}

double DrawLegendRow(Canvas& canvas, double x, double y, const std::vector<LegendEntry>& entries) {
  const double f = canvas.font_px(), sym = 1.8 * f;
  double cx = x;
  for (const auto& e : entries) {
    DrawLegendSymbol(canvas, e, cx, y + 0.5 * f, sym);
    cx += sym + 0.4 * f;
    cx += canvas.Text(e.label, cx, y + 0.5 * f, HAlign::kLeft, VAlign::kMiddle, 0.9) + 1.4 * f;
  }
  return 1.2 * f;
}

}  // namespace adt::render

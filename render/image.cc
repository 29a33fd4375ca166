#include "render/image.h"

#include <cairo.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

#include "core/csv.h"
#include "core/error.h"

namespace adt::render {
namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;

// cairo's ARGB32 is premultiplied, native-endian 32-bit words.
SurfacePtr ToSurface(const Image& image) {
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width, image.height));
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const Rgba8& p = image.at(x, y);
      const std::uint32_t a = p.a;
      const std::uint32_t r = (p.r * a + 127) / 255, g = (p.g * a + 127) / 255, b = (p.b * a + 127) / 255;
      row[x] = (a << 24) | (r << 16) | (g << 8) | b;
    }
  }
  cairo_surface_mark_dirty(surface.get());
  return surface;
}

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

Image::Image(int width_px, int height_px, Rgba8 fill)
    : width(width_px), height(height_px), pixels(static_cast<std::size_t>(width_px) * height_px, fill) {}

int ColourDistance(const Rgba8& a, const Rgba8& b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
}

ImageDiff CompareImages(const Image& a, const Image& b, int channel_tolerance) {
  ImageDiff diff;
  diff.same_size = a.width == b.width && a.height == b.height;
  if (!diff.same_size || a.empty()) return diff;
  std::size_t differing = 0;
  int max_d = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const int d = ColourDistance(a.pixels[i], b.pixels[i]);
    max_d = std::max(max_d, d);
    if (d > channel_tolerance) ++differing;
  }
  diff.fraction_differing = static_cast<double>(differing) / static_cast<double>(a.pixels.size());
  diff.max_channel_difference = max_d;
  return diff;
}

std::string EncodePng(const Image& image) {
  if (image.empty()) throw RunError("cannot encode an empty image as PNG");
  SurfacePtr surface = ToSurface(image);
  std::string bytes;
  if (cairo_surface_write_to_png_stream(surface.get(), &AppendToString, &bytes) != CAIRO_STATUS_SUCCESS) {
    throw RunError("PNG encoding failed");
  }
  return bytes;
}

void WritePngAtomic(const Image& image, const std::string& path) {
  const std::string bytes = EncodePng(image);
  WriteFileAtomic(path, bytes);
}

Image ImageFromArgb32(const unsigned char* data, int stride, int width_px, int height_px) {
  Image image(width_px, height_px);
  for (int y = 0; y < height_px; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width_px; ++x) {
      const std::uint32_t v = row[x];
      const std::uint32_t a = v >> 24;
      auto un = [a](std::uint32_t c) {
        return static_cast<std::uint8_t>(a == 0 ? 0 : std::min<std::uint32_t>(255, (c * 255 + a / 2) / a));
      };
      image.at(x, y) = Rgba8{un((v >> 16) & 0xff), un((v >> 8) & 0xff), un(v & 0xff), static_cast<std::uint8_t>(a)};
    }
  }
  return image;
}

Image ReadPng(const std::string& path) {
  SurfacePtr surface(cairo_image_surface_create_from_png(path.c_str()));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw InputError(path + ": cannot read PNG (" +
                     cairo_status_to_string(cairo_surface_status(surface.get())) + ")");
  }
  // Normalise to ARGB32 whatever format the file decoded to (RGB24 for opaque files).
  const int w = cairo_image_surface_get_width(surface.get());
  const int h = cairo_image_surface_get_height(surface.get());
  SurfacePtr argb(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h));
  cairo_t* cr = cairo_create(argb.get());
  cairo_set_source_surface(cr, surface.get(), 0, 0);
  cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_surface_flush(argb.get());
  return ImageFromArgb32(cairo_image_surface_get_data(argb.get()), cairo_image_surface_get_stride(argb.get()), w, h);
}

}  // namespace adt::render

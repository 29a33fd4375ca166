// An RGBA8 image in memory, rows top-to-bottom, straight (non-premultiplied) alpha: the common
// currency between the GL scene, the cairo figures, the PNG writer and the tests, which inspect
// pixels directly.
//
// Usage:
//   Image img(640, 480);
//   img.at(x, y) = Rgba8{255, 0, 0, 255};
//   WritePngAtomic(img, "plots/errors.png");   // writes plots/errors.png.tmp, then renames
//   Image back = ReadPng("plots/errors.png");
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace adt::render {

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

struct Image {
  Image() = default;
  Image(int width_px, int height_px, Rgba8 fill = {255, 255, 255, 255});

  int width = 0;
  int height = 0;
  std::vector<Rgba8> pixels;  // width * height, row y = 0 is the top row

  Rgba8& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  const Rgba8& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
  bool empty() const { return width == 0 || height == 0; }
};

// Largest per-channel absolute difference between two colours.
int ColourDistance(const Rgba8& a, const Rgba8& b);

// How two images of the same size differ: the share of pixels whose channels differ by more
// than `channel_tolerance`, and the largest channel difference anywhere.
struct ImageDiff {
  bool same_size = false;
  double fraction_differing = 1.0;
  int max_channel_difference = 255;
};
ImageDiff CompareImages(const Image& a, const Image& b, int channel_tolerance);

// Writes a PNG (through cairo) to `path` + ".tmp" and renames it into place, so an interrupted run
// never leaves a complete-looking file. Throws RunError naming the path on failure.
void WritePngAtomic(const Image& image, const std::string& path);
// Encodes to PNG bytes in memory.
std::string EncodePng(const Image& image);
// Reads a PNG; throws InputError naming the path if it cannot be read.
Image ReadPng(const std::string& path);
// An Image from a cairo ARGB32 buffer (premultiplied alpha, native-endian 32-bit pixels, rows of
// `stride` bytes), un-premultiplied to straight alpha. Shared by Canvas::ToImage and ReadPng.
Image ImageFromArgb32(const unsigned char* data, int stride, int width_px, int height_px);

}  // namespace adt::render

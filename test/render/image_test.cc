#include "render/image.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"

namespace adt::render {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("adt_render_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Png, RoundTripIsExactForOpaqueImagesAndLeavesNoTmp) {
  Image img(7, 5);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      img.at(x, y) = Rgba8{static_cast<std::uint8_t>(30 * x), static_cast<std::uint8_t>(50 * y), 200, 255};
    }
  }
  const auto dir = TempDir("png");
  const std::string path = (dir / "a.png").string();
  WritePngAtomic(img, path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const Image back = ReadPng(path);
  const ImageDiff d = CompareImages(img, back, 0);
  EXPECT_TRUE(d.same_size);
  EXPECT_EQ(d.max_channel_difference, 0);
  std::filesystem::remove_all(dir);
}

TEST(Png, UnwritableAndUnreadablePathsThrow) {
  EXPECT_THROW(WritePngAtomic(Image(2, 2), "/nonexistent_dir_adt/x.png"), RunError);
  EXPECT_THROW(ReadPng("/nonexistent_dir_adt/x.png"), InputError);
}

TEST(CompareImages, CountsPixelsBeyondTolerance) {
  Image a(10, 10), b(10, 10);
  b.at(3, 3) = Rgba8{250, 255, 255, 255};  // 5 off
  b.at(4, 4) = Rgba8{0, 255, 255, 255};    // 255 off
  ImageDiff d = CompareImages(a, b, 10);
  EXPECT_DOUBLE_EQ(d.fraction_differing, 0.01);
  EXPECT_EQ(d.max_channel_difference, 255);
  EXPECT_FALSE(CompareImages(a, Image(10, 9), 0).same_size);
}

}  // namespace
}  // namespace adt::render

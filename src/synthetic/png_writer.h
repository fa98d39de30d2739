#pragma once
// Internal: minimal PNG encoder (8-bit RGB, zlib-compressed) and a tiny
// bitmap font for labelling the preview contact sheet.

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
struct RgbImage
{
  RgbImage (int w, int h, std::uint8_t r = 0, std::uint8_t g = 0, std::uint8_t b = 0);
  int width;
  int height;
  std::vector<std::uint8_t> data; // row-major RGB

  void
  set (int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b);
  /// Draws \a text (letters a-z, digits, space) with a 5x7 font scaled by \a scale.
  void
  drawText (int x, int y, const std::string& text, int scale, std::uint8_t r, std::uint8_t g, std::uint8_t b);
};

/// PNG file contents of \a image; empty on a compression failure.
std::string
encodePng (const RgbImage& image);

} // namespace internal
} // namespace shape_motif
} // namespace pcl

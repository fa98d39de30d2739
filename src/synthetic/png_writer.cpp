#include "synthetic/png_writer.h"

#include <zlib.h>

#include <cctype>
#include <cstring>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
namespace
{
// 5x7 glyphs, one string of 7 rows x 5 columns per character.
const char* const kLetters[26] = {
    "01110100011000111111100011000110001", "11110100011000111110100011000111110", "01110100011000010000100001000101110",
    "11110100011000110001100011000111110", "11111100001000011110100001000011111", "11111100001000011110100001000010000",
    "01110100011000010111100011000101111", "10001100011000111111100011000110001", "01110001000010000100001000010001110",
    "00111000100001000010000101001001100", "10001100101010011000101001001010001", "10000100001000010000100001000011111",
    "10001110111010110101100011000110001", "10001100011100110101100111000110001", "01110100011000110001100011000101110",
    "11110100011000111110100001000010000", "01110100011000110001101011001001101", "11110100011000111110101001001010001",
    "01111100001000001110000010000111110", "11111001000010000100001000010000100", "10001100011000110001100011000101110",
    "10001100011000110001100010101000100", "10001100011000110101101011010101010", "10001100010101000100010101000110001",
    "10001100011000101010001000010000100", "11111000010001000100010001000011111"};
const char* const kDigits[10] = {"01110100011001110101110011000101110", "00100011000010000100001000010001110",
                                 "01110100010000100010001000100011111", "11111000100010000010000011000101110",
                                 "00010001100101010010111110001000010", "11111100001111000001000011000101110",
                                 "00110010001000011110100011000101110", "11111000010001000100010000100001000",
                                 "01110100011000101110100011000101110", "01110100011000101111000010001001100"};

void
putU32 (std::string& s, std::uint32_t v)
{
  s.push_back (static_cast<char> ((v >> 24) & 0xff));
  s.push_back (static_cast<char> ((v >> 16) & 0xff));
  s.push_back (static_cast<char> ((v >> 8) & 0xff));
  s.push_back (static_cast<char> (v & 0xff));
}

void
putChunk (std::string& out, const char* type, const std::string& payload)
{
  putU32 (out, static_cast<std::uint32_t> (payload.size ()));
  std::string body (type, 4);
  body += payload;
  out += body;
  putU32 (out, static_cast<std::uint32_t> (
                   ::crc32 (0L, reinterpret_cast<const Bytef*> (body.data ()), static_cast<uInt> (body.size ()))));
}
} // namespace

RgbImage::RgbImage (int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b)
    : width (w), height (h), data (static_cast<std::size_t> (w) * h * 3)
{
  for (std::size_t i = 0; i < data.size (); i += 3)
  {
    data[i] = r;
    data[i + 1] = g;
    data[i + 2] = b;
  }
}

void
RgbImage::set (int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b)
{
  if (x < 0 || y < 0 || x >= width || y >= height)
    return;
  const std::size_t i = (static_cast<std::size_t> (y) * width + x) * 3;
  data[i] = r;
  data[i + 1] = g;
  data[i + 2] = b;
}

void
RgbImage::drawText (int x, int y, const std::string& text, int scale, std::uint8_t r, std::uint8_t g, std::uint8_t b)
{
  for (const char ch : text)
  {
    const char* glyph = nullptr;
    const int c = std::tolower (static_cast<unsigned char> (ch));
    if (c >= 'a' && c <= 'z')
      glyph = kLetters[c - 'a'];
    else if (c >= '0' && c <= '9')
      glyph = kDigits[c - '0'];
    if (glyph)
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col)
          if (glyph[row * 5 + col] == '1')
            for (int dy = 0; dy < scale; ++dy)
              for (int dx = 0; dx < scale; ++dx)
                set (x + col * scale + dx, y + row * scale + dy, r, g, b);
    x += 6 * scale;
  }
}

std::string
encodePng (const RgbImage& image)
{
  // Raw scanlines, each prefixed with filter type 0 (none).
  const std::size_t stride = static_cast<std::size_t> (image.width) * 3;
  std::string raw;
  raw.reserve ((stride + 1) * image.height);
  for (int y = 0; y < image.height; ++y)
  {
    raw.push_back ('\0');
    raw.append (reinterpret_cast<const char*> (image.data.data ()) + y * stride, stride);
  }
  uLongf packed_size = ::compressBound (static_cast<uLong> (raw.size ()));
  std::string packed (packed_size, '\0');
  if (::compress2 (reinterpret_cast<Bytef*> (&packed[0]), &packed_size, reinterpret_cast<const Bytef*> (raw.data ()),
                   static_cast<uLong> (raw.size ()), 6) != Z_OK)
    return {};
  packed.resize (packed_size);

  std::string out ("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  putU32 (ihdr, static_cast<std::uint32_t> (image.width));
  putU32 (ihdr, static_cast<std::uint32_t> (image.height));
  ihdr.push_back (8); // bit depth
  ihdr.push_back (2); // colour type: RGB
  ihdr.push_back (0); // deflate
  ihdr.push_back (0); // adaptive filtering
  ihdr.push_back (0); // no interlace
  putChunk (out, "IHDR", ihdr);
  putChunk (out, "IDAT", packed);
  putChunk (out, "IEND", std::string ());
  return out;
}

} // namespace internal
} // namespace shape_motif
} // namespace pcl

#include "mrqp/sim/caption.hpp"

#include <algorithm>
#include <climits>
#include <cstddef>

#include "font5x7.hpp"

namespace mrqp {

namespace {

using Rgba = std::array<std::uint8_t, 4>;

// Cell of one character in font pixels: the glyph plus a blank column and a blank row above and
// below, so adjacent characters and lines never touch.
constexpr int kCellWidth = font5x7::kGlyphWidth + 1;
constexpr int kCellHeight = font5x7::kGlyphHeight + 2;
constexpr int kGlyphTop = 1;

constexpr Rgba kCaptionBox{0, 0, 0, 150};
constexpr Rgba kCaptionText{255, 255, 255, 255};

/// True for a UTF-8 continuation byte (10xxxxxx).
bool isContinuation(unsigned char byte) {
  return (byte & 0xC0) == 0x80;
}

/// Length of the UTF-8 sequence a lead byte announces (1 for ASCII and stray bytes).
std::size_t announcedLength(unsigned char lead) {
  if (lead >= 0xF0 && lead <= 0xF7) return 4;
  if (lead >= 0xE0) return lead <= 0xEF ? 3 : 1;
  if (lead >= 0xC0) return 2;
  return 1;
}

/// Bytes of the character starting at text[i]: a whole UTF-8 sequence when well formed, else 1,
/// so a malformed sequence still advances and is drawn as placeholders rather than skipped.
std::size_t characterLength(std::string_view text, std::size_t i) {
  const std::size_t announced = announcedLength(static_cast<unsigned char>(text[i]));
  std::size_t length = 1;
  while (length < announced && i + length < text.size() &&
         isContinuation(static_cast<unsigned char>(text[i + length])))
    ++length;
  return length;
}

/// The glyph of a character whose first byte is `byte`.
const font5x7::Glyph& glyphOf(unsigned char byte) {
  if (byte < font5x7::kFirstChar || byte > font5x7::kLastChar) return font5x7::kPlaceholder;
  return font5x7::kGlyphs[byte - font5x7::kFirstChar];
}

/// Calls fn(glyph) for each character of `text`, in order.
template <class Fn>
void forEachGlyph(std::string_view text, Fn&& fn) {
  for (std::size_t i = 0; i < text.size(); i += characterLength(text, i))
    fn(glyphOf(static_cast<unsigned char>(text[i])));
}

/// Number of characters (cells) of `text`.
long long characterCount(std::string_view text) {
  long long count = 0;
  forEachGlyph(text, [&](const font5x7::Glyph&) { ++count; });
  return count;
}

/// True when the pixel buffer holds the whole image, so writes inside width×height are safe.
bool drawable(const Image& image) {
  return image.width > 0 && image.height > 0 &&
         image.rgba.size() >= static_cast<std::size_t>(image.width) * image.height * 4;
}

/// Blends `rgba` over one pixel ("over" compositing, rounded to nearest).
void blendPixel(std::uint8_t* pixel, const Rgba& rgba) {
  const int alpha = rgba[3];
  for (int c = 0; c < 3; ++c)
    pixel[c] = static_cast<std::uint8_t>((rgba[c] * alpha + pixel[c] * (255 - alpha) + 127) / 255);
  pixel[3] = static_cast<std::uint8_t>(alpha + (pixel[3] * (255 - alpha) + 127) / 255);
}

/// Blends `rgba` over a clipped rectangle. 64-bit coordinates so that positions and sizes near
/// INT_MAX (far outside the image) clip instead of overflowing.
void blendRect(Image& image, long long x, long long y, long long w, long long h, const Rgba& rgba) {
  if (!drawable(image) || rgba[3] == 0) return;
  const long long x0 = std::max(x, 0LL), x1 = std::min(x + w, static_cast<long long>(image.width));
  const long long y0 = std::max(y, 0LL), y1 = std::min(y + h, static_cast<long long>(image.height));
  for (long long row = y0; row < y1; ++row)
    for (long long col = x0; col < x1; ++col)
      blendPixel(&image.rgba[static_cast<std::size_t>((row * image.width + col) * 4)], rgba);
}

/// Draws one glyph whose cell's top-left corner is (x, y).
void drawGlyph(Image& image, long long x, long long y, const font5x7::Glyph& glyph,
               const Rgba& rgba, int scale) {
  for (int row = 0; row < font5x7::kGlyphHeight; ++row)
    for (int col = 0; col < font5x7::kGlyphWidth; ++col)
      if (glyph.rows[row] & (1 << (font5x7::kGlyphWidth - 1 - col)))
        blendRect(image, x + static_cast<long long>(col) * scale,
                  y + static_cast<long long>(kGlyphTop + row) * scale, scale, scale, rgba);
}

/// drawText with 64-bit coordinates, so drawCaption's line positions cannot overflow either.
void drawTextAt(Image& image, long long x, long long y, std::string_view text, const Rgba& rgba,
                int scale) {
  if (scale < 1) return;
  forEachGlyph(text, [&](const font5x7::Glyph& glyph) {
    drawGlyph(image, x, y, glyph, rgba, scale);
    x += static_cast<long long>(kCellWidth) * scale;
  });
}

}  // namespace

int textWidth(std::string_view text, int scale) {
  if (scale < 1) return 0;
  const long long width = characterCount(text) * kCellWidth * scale;
  return static_cast<int>(std::min(width, static_cast<long long>(INT_MAX)));
}

int textHeight(int scale) {
  if (scale < 1) return 0;
  return static_cast<int>(
      std::min(static_cast<long long>(kCellHeight) * scale, static_cast<long long>(INT_MAX)));
}

void drawText(Image& image, int x, int y, std::string_view text, const Rgba& rgba, int scale) {
  drawTextAt(image, x, y, text, rgba, scale);
}

void fillRect(Image& image, int x, int y, int w, int h, const Rgba& rgba) {
  blendRect(image, x, y, w, h, rgba);
}

void drawCaption(Image& image, const std::vector<std::string>& lines, int scale) {
  if (lines.empty() || scale < 1) return;
  long long widest = 0;
  for (const std::string& line : lines) widest = std::max(widest, characterCount(line));
  // The cell's blank row above and below already pads vertically; the blank column is only on
  // the right, so the text starts one font pixel further in to look centred.
  const long long pad = scale;
  const long long lineHeight = static_cast<long long>(kCellHeight) * scale;
  const long long boxWidth = widest * kCellWidth * scale + 2 * pad + scale;
  const long long boxHeight = static_cast<long long>(lines.size()) * lineHeight + 2 * pad;
  blendRect(image, 0, 0, boxWidth, boxHeight, kCaptionBox);
  for (std::size_t i = 0; i < lines.size(); ++i)
    drawTextAt(image, pad + scale, pad + static_cast<long long>(i) * lineHeight, lines[i],
               kCaptionText, scale);
}

}  // namespace mrqp

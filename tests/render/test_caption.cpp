// Captions on rendered images: text metrics, glyph drawing, clipping at (and far beyond) the
// image borders, alpha blending, the completeness of the font, the placeholder for non-ASCII
// text, and the caption box.
#include <gtest/gtest.h>

#include <array>
#include <climits>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mrqp/sim/caption.hpp"

namespace mrqp {
namespace {

using Rgba = std::array<std::uint8_t, 4>;

constexpr Rgba kBackground{40, 90, 160, 255};
constexpr Rgba kBlack{0, 0, 0, 255};

Image makeImage(int width, int height, const Rgba& fill = kBackground) {
  Image image{width, height, {}};
  for (int i = 0; i < width * height; ++i)
    image.rgba.insert(image.rgba.end(), fill.begin(), fill.end());
  return image;
}

Rgba pixel(const Image& image, int x, int y) {
  const std::size_t at = 4 * (static_cast<std::size_t>(y) * image.width + x);
  return {image.rgba[at], image.rgba[at + 1], image.rgba[at + 2], image.rgba[at + 3]};
}

// Which pixels of a single cell differ from the background after drawing `text` at the origin.
std::vector<bool> ink(std::string_view text, int scale = 1) {
  Image image = makeImage(textWidth(text, scale), textHeight(scale));
  drawText(image, 0, 0, text, kBlack, scale);
  std::vector<bool> mask;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) mask.push_back(pixel(image, x, y) != kBackground);
  return mask;
}

bool blank(const std::vector<bool>& mask) {
  for (bool b : mask)
    if (b) return false;
  return true;
}

TEST(Caption, TextIsSixByNineFontPixelsPerCharacter) {
  EXPECT_EQ(textWidth("", 2), 0);
  EXPECT_EQ(textWidth("a", 1), 6);
  EXPECT_EQ(textWidth("abc", 2), 36);
  EXPECT_EQ(textWidth("t = 1.25 s", 3), 10 * 18);
  EXPECT_EQ(textHeight(1), 9);
  EXPECT_EQ(textHeight(2), 18);
  EXPECT_EQ(textWidth("abc", 0), 0);
  EXPECT_EQ(textHeight(0), 0);
}

TEST(Caption, MultibyteUtf8CountsAsOneCharacter) {
  EXPECT_EQ(textWidth("\xce\x94t", 2), 2 * 12);    // Δt
  EXPECT_EQ(textWidth("\xe2\x82\xac", 1), 6);      // €
  EXPECT_EQ(textWidth("\xf0\x9f\x98\x80", 1), 6);  // 😀
  EXPECT_EQ(textWidth("\x80\x80", 1), 12);         // stray continuation bytes: one each
  EXPECT_EQ(textWidth("\xce", 1), 6);              // truncated sequence
}

TEST(Caption, LetterInksItsCellAndSpaceLeavesTheImageUnchanged) {
  Image image = makeImage(20, 20);
  drawText(image, 3, 4, "I", kBlack, 1);
  int inkInside = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const bool inCell = x >= 3 && x < 3 + 6 && y >= 4 && y < 4 + 9;
      const bool changed = pixel(image, x, y) != kBackground;
      if (inCell && changed) ++inkInside;
      if (!inCell) {
        EXPECT_FALSE(changed) << x << "," << y;
      }
    }
  }
  EXPECT_GE(inkInside, 5);  // at least the stem of the I

  const Image before = makeImage(20, 20);
  Image spaced = before;
  drawText(spaced, 3, 4, "   ", kBlack, 2);
  EXPECT_EQ(spaced.rgba, before.rgba);
}

// Drawing at (x, y) on a small image must equal the matching crop of the same drawing on a large
// image that contains the small one with a margin: clipping only removes pixels.
void expectClippedLikeCrop(int x, int y, std::string_view text, int scale) {
  constexpr int kW = 23, kH = 17, kMargin = 120;
  Image small = makeImage(kW, kH);
  Image large = makeImage(kW + 2 * kMargin, kH + 2 * kMargin);
  drawText(small, x, y, text, kBlack, scale);
  drawText(large, x + kMargin, y + kMargin, text, kBlack, scale);
  ASSERT_EQ(small.rgba.size(), std::size_t{kW * kH * 4});
  for (int py = 0; py < kH; ++py)
    for (int px = 0; px < kW; ++px)
      ASSERT_EQ(pixel(small, px, py), pixel(large, px + kMargin, py + kMargin))
          << text << " at " << x << "," << y << ": pixel " << px << "," << py;
}

TEST(Caption, TextPartlyOutsideIsClippedAtEveryBorder) {
  expectClippedLikeCrop(-7, 3, "Hello", 2);          // past the left edge
  expectClippedLikeCrop(4, -11, "W#", 2);            // past the top edge
  expectClippedLikeCrop(15, 2, "M@B", 2);            // past the right edge
  expectClippedLikeCrop(1, 12, "QgW", 2);            // past the bottom edge
  expectClippedLikeCrop(-20, -20, "##########", 4);  // past two edges at once
}

TEST(Caption, FarAwayOrDegenerateDrawingChangesNothingAndNeverCrashes) {
  const Image before = makeImage(16, 12);
  const std::vector<std::pair<int, int>> corners = {
      {INT_MAX, INT_MAX}, {INT_MIN, INT_MIN}, {INT_MAX, 0}, {0, INT_MAX},
      {INT_MIN, 0},       {0, INT_MIN},       {16, 0},      {0, 12},
      {-1000, 5}};
  for (const auto& [x, y] : corners) {
    Image image = before;
    drawText(image, x, y, "far away #@!", kBlack, 3);
    fillRect(image, x, y, 5, 5, kBlack);
    EXPECT_EQ(image.rgba, before.rgba) << x << "," << y;
  }
  Image image = before;
  drawText(image, 0, 0, "#", kBlack, INT_MAX);  // the cell's blank top row alone is taller
  drawText(image, 0, 0, "#", kBlack, -3);       // no sensible scale: nothing drawn
  fillRect(image, 3, 3, -5, 4, kBlack);         // negative size: empty
  fillRect(image, INT_MAX, INT_MAX, INT_MAX, INT_MAX, kBlack);
  EXPECT_EQ(image.rgba, before.rgba);
  EXPECT_EQ(image.rgba.size(), before.rgba.size());

  Image empty;
  drawText(empty, 0, 0, "text", kBlack);
  fillRect(empty, -1, -1, 10, 10, kBlack);
  drawCaption(empty, {"phase", "t = 0 s"});
  EXPECT_TRUE(empty.rgba.empty());
}

TEST(Caption, RectangleCoveringMoreThanTheImageFillsItAll) {
  Image image = makeImage(9, 7);
  fillRect(image, INT_MIN, INT_MIN, INT_MAX, INT_MAX, kBlack);  // ends left of the image
  EXPECT_EQ(pixel(image, 0, 0), kBackground);
  fillRect(image, -5, -5, INT_MAX, INT_MAX, kBlack);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 9; ++x) EXPECT_EQ(pixel(image, x, y), kBlack);
}

TEST(Caption, AlphaBlendsTheColourOverTheImage) {
  const Rgba below{100, 200, 0, 255};
  const Rgba over{200, 0, 100, 128};
  Image image = makeImage(3, 3, below);
  fillRect(image, 1, 1, 1, 1, over);
  const Rgba mixed = pixel(image, 1, 1);
  const double a = 128.0 / 255.0;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mixed[c], a * over[c] + (1 - a) * below[c], 1.0) << c;
  EXPECT_EQ(mixed[3], 255);
  EXPECT_EQ(pixel(image, 0, 0), below);

  // Text blends the same way on its inked pixels; alpha 0 draws nothing.
  Image opaque = makeImage(12, 18, below), translucent = opaque, invisible = opaque;
  drawText(opaque, 0, 0, "A", {200, 0, 100, 255}, 2);
  drawText(translucent, 0, 0, "A", over, 2);
  drawText(invisible, 0, 0, "A", {200, 0, 100, 0}, 2);
  EXPECT_EQ(invisible.rgba, makeImage(12, 18, below).rgba);
  int inked = 0;
  for (int y = 0; y < 18; ++y)
    for (int x = 0; x < 12; ++x)
      if (pixel(opaque, x, y) != below) {
        ++inked;
        EXPECT_EQ(pixel(translucent, x, y), mixed) << x << "," << y;
      }
  EXPECT_GT(inked, 0);
}

TEST(Caption, EveryPrintableGlyphIsDrawnAndUnlikeEveryOther) {
  std::set<std::vector<bool>> patterns;
  for (int c = 32; c <= 126; ++c) {
    const std::vector<bool> mask = ink(std::string(1, static_cast<char>(c)));
    if (c != ' ') {
      EXPECT_FALSE(blank(mask)) << "blank glyph for '" << char(c) << "'";
    }
    EXPECT_TRUE(patterns.insert(mask).second) << "'" << char(c) << "' looks like another glyph";
  }
  EXPECT_EQ(patterns.size(), 95u);
}

TEST(Caption, GlyphsStayInsideTheirCellSoNeighboursNeverTouch) {
  for (int c = 33; c <= 126; ++c) {
    const std::vector<bool> mask = ink(std::string(1, static_cast<char>(c)));
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 6; ++x)
        if (x == 5 || y == 0 || y == 8) {
          EXPECT_FALSE(mask[y * 6 + x])
              << "'" << char(c) << "' inks its cell border at " << x << "," << y;
        }
  }
}

TEST(Caption, ScaleDrawsEachFontPixelAsASquare) {
  for (const char* text : {"A", "g", "%", "\xce\x94"}) {
    const std::vector<bool> one = ink(text, 1), three = ink(text, 3);
    for (int y = 0; y < 27; ++y)
      for (int x = 0; x < 18; ++x) ASSERT_EQ(three[y * 18 + x], one[(y / 3) * 6 + x / 3]) << text;
  }
}

TEST(Caption, CharactersOutsidePrintableAsciiDrawAVisiblePlaceholder) {
  const std::vector<bool> placeholder = ink("\x01");
  EXPECT_FALSE(blank(placeholder));
  for (int c = 32; c <= 126; ++c) EXPECT_NE(placeholder, ink(std::string(1, char(c)))) << char(c);
  EXPECT_EQ(ink("\xce\x94"), placeholder);          // Δ: one placeholder, not two
  EXPECT_EQ(ink("\xf0\x9f\x98\x80"), placeholder);  // a four-byte code point
  EXPECT_EQ(ink("\x7f"), placeholder);              // DEL
  EXPECT_EQ(ink("\n"), placeholder);
  EXPECT_EQ(ink("\xce\x94t"), ink("\x01t"));  // the t after Δ lands in the second cell
}

TEST(Caption, CaptionDarkensTheTopLeftCornerOnly) {
  const Rgba grey{128, 128, 128, 255};
  const std::vector<std::string> lines = {"phase: single_support_left", "t = 3.141 s"};
  Image image = makeImage(400, 120, grey);
  drawCaption(image, lines);
  for (int c = 0; c < 3; ++c) EXPECT_LT(pixel(image, 0, 0)[c], 100) << c;
  EXPECT_EQ(pixel(image, 399, 119), grey);

  // The box covers the text plus a few pixels of padding, no more.
  const int width = textWidth(lines[0], 2), height = 2 * textHeight(2);
  EXPECT_NE(pixel(image, width - 1, height - 1), grey);
  EXPECT_EQ(pixel(image, width + 16, 0), grey);
  EXPECT_EQ(pixel(image, 0, height + 16), grey);

  // The lines are white on the box: some pixels are brighter than the grey background.
  int bright = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) bright += pixel(image, x, y)[0] > 200 ? 1 : 0;
  EXPECT_GT(bright, 100);

  Image untouched = makeImage(40, 30, grey);
  drawCaption(untouched, {});
  EXPECT_EQ(untouched.rgba, makeImage(40, 30, grey).rgba);
}

TEST(Caption, CaptionLinesStackOneUnderAnother) {
  Image single = makeImage(200, 80), stacked = single;
  drawCaption(single, {"t = 1 s"});
  drawCaption(stacked, {"t = 1 s", "t = 1 s"});
  // Where the single line has white text, the stack has the same first line and repeats it one
  // text height lower.
  const int lineHeight = textHeight(2);
  int textRows = 0;
  for (int y = 0; y < single.height; ++y) {
    bool text = false;
    for (int x = 0; x < single.width; ++x) text = text || pixel(single, x, y)[0] > 200;
    if (!text) continue;
    ++textRows;
    for (int x = 0; x < single.width; ++x) {
      ASSERT_EQ(pixel(stacked, x, y), pixel(single, x, y)) << x << "," << y;
      ASSERT_EQ(pixel(stacked, x, y + lineHeight), pixel(single, x, y)) << x << "," << y;
    }
  }
  EXPECT_GT(textRows, 0);
}

}  // namespace
}  // namespace mrqp

#pragma once
/// @file
/// Text captions drawn onto rendered images (the FSM phase and the time in a corner of video
/// frames), with a built-in fixed-width 5×7 bitmap font so no font library is needed.
///
/// Every glyph occupies a cell of 6×9 font pixels (the 5×7 glyph, one blank column on the right,
/// one blank row above and below), and each font pixel is drawn as a scale×scale square. Drawing
/// is clipped to the image: coordinates may be negative or far outside, and nothing outside the
/// image is ever written. A scale below 1 draws nothing and measures 0.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mrqp/sim/renderer.hpp"

namespace mrqp {

/// Width in pixels of `text` drawn at `scale` by drawText (cells × 6 × scale; a UTF-8 multibyte
/// sequence is one cell). Saturates at the largest int.
int textWidth(std::string_view text, int scale);

/// Height in pixels of one line of text drawn at `scale` by drawText (9 × scale).
int textHeight(int scale);

/// Draws `text` with its top-left corner at (x, y), alpha-blended with rgba[3] over the image.
/// Printable ASCII (32..126) uses the font; any other byte, and each UTF-8 code point beyond
/// ASCII, is drawn as a hatched placeholder box so unsupported characters stay visible; newlines
/// are not interpreted (draw one line per call, or use drawCaption).
void drawText(Image& image, int x, int y, std::string_view text,
              const std::array<std::uint8_t, 4>& rgba, int scale = 2);

/// Fills the rectangle of `w`×`h` pixels at (x, y) with `rgba`, alpha-blended and clipped.
void fillRect(Image& image, int x, int y, int w, int h, const std::array<std::uint8_t, 4>& rgba);

/// Draws `lines` in white one under another on a semi-transparent dark box in the top-left
/// corner, the box sized to the text plus a little padding. Draws nothing for no lines.
void drawCaption(Image& image, const std::vector<std::string>& lines, int scale = 2);

}  // namespace mrqp

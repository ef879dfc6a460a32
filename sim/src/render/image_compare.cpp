#include <algorithm>
#include <cstdlib>

#include "mrqp/sim/renderer.hpp"

namespace mrqp {

ImageDiff compareImages(const Image& expected, const Image& actual, int channelThreshold) {
  ImageDiff result;
  const bool sameSize =
      expected.width == actual.width && expected.height == actual.height &&
      expected.rgba.size() == actual.rgba.size() &&
      expected.rgba.size() == static_cast<std::size_t>(expected.width) * expected.height * 4;
  result.diff.width = std::max(actual.width, 0);
  result.diff.height = std::max(actual.height, 0);
  result.diff.rgba.assign(static_cast<std::size_t>(result.diff.width) * result.diff.height * 4, 0);
  if (!sameSize) {
    result.fractionDiffering = 1.0;
    result.maxChannelDifference = 255;
    for (std::size_t i = 0; i < result.diff.rgba.size(); i += 4) {
      result.diff.rgba[i] = 255;
      result.diff.rgba[i + 3] = 255;
    }
    return result;
  }
  const std::size_t pixels = expected.rgba.size() / 4;
  std::size_t differing = 0;
  for (std::size_t p = 0; p < pixels; ++p) {
    const std::uint8_t* e = &expected.rgba[4 * p];
    const std::uint8_t* a = &actual.rgba[4 * p];
    int worst = 0;
    for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(e[c]) - int(a[c])));
    result.maxChannelDifference = std::max(result.maxChannelDifference, worst);
    std::uint8_t* d = &result.diff.rgba[4 * p];
    if (worst > channelThreshold) {
      ++differing;
      d[0] = 255;
      d[1] = 0;
      d[2] = 0;
    } else {
      // Dimmed toward white so that the red differences stand out.
      const int grey = (int(e[0]) * 3 + int(e[1]) * 6 + int(e[2])) / 10;
      const auto dim = static_cast<std::uint8_t>(160 + grey * 95 / 255);
      d[0] = d[1] = d[2] = dim;
    }
    d[3] = 255;
  }
  result.fractionDiffering = pixels == 0 ? 0.0 : static_cast<double>(differing) / pixels;
  return result;
}

}  // namespace mrqp

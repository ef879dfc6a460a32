// Scene segments (a skeleton's bones, the video's ghost of the human): a rod between its two
// ends, in its colour, and nothing where it is not.

#include <gtest/gtest.h>

#include <cstdlib>

#include "mrqp/sim/renderer.hpp"

namespace mrqp {
namespace {

// Pixels within 40 levels of (r, g, b) in rows [y0, y1).
int count(const Image& img, int r, int g, int b, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = &img.rgba[static_cast<std::size_t>(y * img.width + x) * 4];
      n += std::abs(p[0] - r) < 40 && std::abs(p[1] - g) < 40 && std::abs(p[2] - b) < 40;
    }
  return n;
}

TEST(SceneSegments, DrawARodBetweenTheirEndsInTheirColour) {
  Renderer renderer(RendererOptions{.samples = 1, .shadows = false});
  Scene scene;
  scene.grid = false;
  // A horizontal bone across the view, 1 m up, seen from 3 m in front.
  scene.segments.push_back({Eigen::Vector3d(0, -0.5, 1), Eigen::Vector3d(0, 0.5, 1), 0.03,
                            Eigen::Vector4d(0.9, 0.1, 0.1, 1.0)});
  Camera cam;
  cam.eye = Eigen::Vector3d(3, 0, 1);
  cam.target = Eigen::Vector3d(0, 0, 1);
  cam.width = 160;
  cam.height = 120;
  const Image img = renderer.render(scene, cam);
  // Lit red along the middle rows, across a good part of the width; nothing red far above.
  const int middle = count(img, 200, 40, 40, 50, 70);
  // 1 m at 3 m is about 55 px across here, 6 cm about 3 px.
  EXPECT_GT(middle, 100) << "the rod is missing or short";
  EXPECT_EQ(count(img, 200, 40, 40, 0, 30), 0);
  // Without the segment the middle is background.
  scene.segments.clear();
  EXPECT_EQ(count(renderer.render(scene, cam), 200, 40, 40, 50, 70), 0);
}

}  // namespace
}  // namespace mrqp

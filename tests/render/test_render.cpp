// Renderer tests: golden images of the project humanoid, determinism, PNG I/O, the image
// comparison itself, and JVRC-1's DAE meshes when ../shared is present.
//
// MRQP_REGEN_GOLDENS=1 makes the golden tests overwrite tests/golden/*.png with what they
// render (scripts/regen-goldens does that); look at the new images before committing them.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "mrqp/error.hpp"
#include "mrqp/sim/renderer.hpp"
#include "render_scenes.hpp"
#include "test_models.hpp"

namespace mrqp {
namespace {

namespace fs = std::filesystem;
namespace mt = mrqp::testing;

// Golden size: small files, still enough pixels to see a moved arm.
constexpr int kWidth = 320;
constexpr int kHeight = 240;
// A pixel differs when one of its channels moves by more than this (0..255)...
constexpr int kChannelThreshold = 16;
// ...and an image matches its golden when at most this fraction of its pixels differ.
constexpr double kMaxFractionDiffering = 0.005;

fs::path outputDir() {
  const fs::path dir = fs::path(MRQP_BINARY_DIR) / "tests" / "render" / "output";
  fs::create_directories(dir);
  return dir;
}

bool regenerating() {
  const char* v = std::getenv("MRQP_REGEN_GOLDENS");
  return v != nullptr && std::string(v) == "1";
}

// One renderer for the whole test program: it keeps its context and mesh cache.
Renderer& renderer() {
  static Renderer r;
  return r;
}

std::size_t nonBackgroundPixels(const Image& image, const Eigen::Vector4d& background, int x0,
                                int y0, int x1, int y1) {
  std::size_t count = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const auto* p = &image.rgba[4 * (static_cast<std::size_t>(y) * image.width + x)];
      int worst = 0;
      for (int c = 0; c < 3; ++c) {
        worst = std::max(worst, std::abs(int(p[c]) - int(std::lround(background[c] * 255))));
      }
      if (worst > 24) ++count;
    }
  }
  return count;
}

// Renders and compares with tests/golden/<name>.png; on a mismatch writes the rendered image
// and the difference next to the build and says where.
void expectMatchesGolden(const std::string& name, const Scene& scene, const Camera& camera) {
  const Image image = renderer().render(scene, camera);
  const fs::path golden = fs::path(MRQP_GOLDEN_DIR) / (name + ".png");
  if (regenerating()) {
    writePng(golden, image);
    std::cout << "regenerated " << golden.string() << "\n";
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run scripts/regen-goldens";
  const Image expected = readPng(golden);
  const ImageDiff diff = compareImages(expected, image, kChannelThreshold);
  if (diff.fractionDiffering > kMaxFractionDiffering) {
    const fs::path actualFile = outputDir() / (name + ".actual.png");
    const fs::path diffFile = outputDir() / (name + ".diff.png");
    writePng(actualFile, image);
    writePng(diffFile, diff.diff);
    ADD_FAILURE() << fmt::format(
        "{}: {:.3f} % of the pixels differ by more than {} (at most {:.3f} % allowed; largest "
        "difference {}).\n  rendered: {}\n  diff:     {}\n  golden:   {}\n"
        "If the change is intended, run scripts/regen-goldens and look at the new images.",
        name, 100 * diff.fractionDiffering, kChannelThreshold, 100 * kMaxFractionDiffering,
        diff.maxChannelDifference, actualFile.string(), diffFile.string(), golden.string());
  }
}

TEST(RenderGolden, HumanoidRestFrontLeft) {
  expectMatchesGolden("humanoid_rest_front_left", mt::humanoidScene(),
                      mt::frontLeftCamera(kWidth, kHeight));
}

TEST(RenderGolden, HumanoidRestSide) {
  expectMatchesGolden("humanoid_rest_side", mt::humanoidScene(), mt::sideCamera(kWidth, kHeight));
}

TEST(RenderGolden, BoxHold) {
  expectMatchesGolden("box_hold_front_left", mt::boxHoldScene(),
                      mt::frontLeftCamera(kWidth, kHeight));
}

TEST(RenderGolden, MovedArmFailsTheComparison) {
  if (regenerating()) GTEST_SKIP() << "goldens are being regenerated";
  const Image expected = readPng(fs::path(MRQP_GOLDEN_DIR) / "humanoid_rest_front_left.png");
  const Image moved = renderer().render(mt::humanoidScene({{"R_SHOULDER_P", -1.2}}),
                                        mt::frontLeftCamera(kWidth, kHeight));
  const ImageDiff diff = compareImages(expected, moved, kChannelThreshold);
  EXPECT_GT(diff.fractionDiffering, kMaxFractionDiffering)
      << "raising the right arm went unnoticed by the golden comparison";
  EXPECT_GT(diff.maxChannelDifference, 64);
  // And the untouched scene still matches: the difference comes from the arm alone.
  const Image rest = renderer().render(mt::humanoidScene(), mt::frontLeftCamera(kWidth, kHeight));
  EXPECT_LE(compareImages(expected, rest, kChannelThreshold).fractionDiffering,
            kMaxFractionDiffering);
}

TEST(Render, SameSceneGivesIdenticalBytes) {
  Scene scene = mt::boxHoldScene();
  scene.com = Eigen::Vector3d(0.05, 0.0, 0.78);
  scene.supportPolygon = {{-0.09, -0.14, 0}, {0.13, -0.14, 0}, {0.13, 0.14, 0}, {-0.09, 0.14, 0}};
  scene.arrows.push_back({{0.3, -0.3, 0}, {0, 0, 0.4}, {1, 0.3, 0.1, 1}});
  const Camera camera = mt::frontLeftCamera(kWidth, kHeight);
  const Image a = renderer().render(scene, camera);
  // A different scene in between must leave no trace (state, cache, targets).
  renderer().render(mt::humanoidScene(), mt::sideCamera(200, 150));
  const Image b = renderer().render(scene, camera);
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_TRUE(a.rgba == b.rgba) << "two renders of the same scene differ";
  // A second renderer (a second context) gives the same bytes too.
  Renderer other;
  EXPECT_TRUE(other.render(scene, camera).rgba == a.rgba);
}

TEST(Render, ImageIsTopRowFirstWithTheBackground) {
  Scene empty;
  empty.grid = false;
  empty.background = Eigen::Vector4d(0.2, 0.4, 0.6, 1.0);
  Camera camera;
  camera.width = 64;
  camera.height = 48;
  const Image image = renderer().render(empty, camera);
  ASSERT_EQ(image.rgba.size(), 64u * 48u * 4u);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    ASSERT_EQ(image.rgba[i], 51);
    ASSERT_EQ(image.rgba[i + 1], 102);
    ASSERT_EQ(image.rgba[i + 2], 153);
    ASSERT_EQ(image.rgba[i + 3], 255);
  }
  // With the ground, looking level: the ground fills the bottom rows, the top rows stay sky.
  Scene ground;
  ground.background = Eigen::Vector4d(0.1, 0.1, 0.1, 1.0);  // far from the floor's grey
  camera.eye = Eigen::Vector3d(3, 0, 1);
  camera.target = Eigen::Vector3d(0, 0, 1);
  const Image withGround = renderer().render(ground, camera);
  EXPECT_EQ(nonBackgroundPixels(withGround, ground.background, 0, 0, 64, 10), 0u);
  EXPECT_GT(nonBackgroundPixels(withGround, ground.background, 0, 38, 64, 48), 64u * 10u * 9 / 10);
}

TEST(Render, TintAndOverlaysChangeTheImage) {
  const Camera camera = mt::frontLeftCamera(kWidth, kHeight);
  const Scene plain = mt::humanoidScene();
  Scene tinted = plain;
  tinted.entities[0].tint = Eigen::Vector4d(0.1, 0.8, 0.2, 1.0);
  const Image a = renderer().render(plain, camera);
  const Image b = renderer().render(tinted, camera);
  EXPECT_GT(compareImages(a, b, kChannelThreshold).fractionDiffering, 0.05);
  Scene overlays = plain;
  overlays.com = Eigen::Vector3d(0.02, 0, 0.78);
  overlays.supportPolygon = {{-0.1, -0.15, 0}, {0.13, -0.15, 0}, {0.13, 0.15, 0}, {-0.1, 0.15, 0}};
  overlays.arrows.push_back({{0.4, -0.4, 0.0}, {0.0, 0.0, 0.5}, {1.0, 0.3, 0.1, 1.0}});
  const ImageDiff d = compareImages(a, renderer().render(overlays, camera), kChannelThreshold);
  EXPECT_GT(d.fractionDiffering, 0.001);
}

TEST(Render, BoundsAndFramingCoverTheRobot) {
  const Scene scene = mt::humanoidScene();
  const Eigen::AlignedBox3d box = renderer().bounds(scene);
  ASSERT_FALSE(box.isEmpty());
  // Soles on the ground, head top about 1.46 m up in half_sitting.
  EXPECT_NEAR(box.min().z(), 0.0, 0.01);
  EXPECT_GT(box.max().z(), 1.35);
  EXPECT_LT(box.max().z(), 1.55);
  // placeOnGround undoes a lift of the base.
  Eigen::VectorXd lifted = scene.entities[0].q;
  lifted[2] += 0.3;
  const Eigen::VectorXd grounded = renderer().placeOnGround(mt::humanoidModel(), lifted);
  EXPECT_NEAR(grounded[2], scene.entities[0].q[2] + (0.0 - box.min().z()), 1e-9);
  // A framed camera sees robot pixels in the middle and background in the corners.
  Scene noGrid = scene;
  noGrid.grid = false;
  const Camera camera = frameCamera(box, 30, 10, 160, 120);
  const Image image = renderer().render(noGrid, camera);
  EXPECT_GT(nonBackgroundPixels(image, noGrid.background, 60, 40, 100, 80), 200u);
  EXPECT_EQ(nonBackgroundPixels(image, noGrid.background, 0, 0, 8, 8), 0u);
  // Robot pixels reach close to the top and bottom (tight vertical framing), not past them.
  EXPECT_GT(nonBackgroundPixels(image, noGrid.background, 0, 0, 160, 16), 0u);
  EXPECT_EQ(nonBackgroundPixels(image, noGrid.background, 0, 0, 160, 1), 0u);
}

TEST(Render, MeshErrorsNameTheFileAndTheLink) {
  ModelBuilder builder("broken");
  builder.setRoot("base", Inertia::box(1.0, Eigen::Vector3d::Constant(0.1)), false);
  Geometry mesh;
  mesh.shape = Geometry::Shape::Mesh;
  mesh.link = "base";
  mesh.meshUri = "package://nowhere/missing.dae";
  mesh.meshFile = "/nonexistent/missing.dae";
  builder.addVisual(mesh);
  Scene scene;
  const auto model = std::make_shared<const Model>(builder.build());
  scene.entities.push_back({model, model->neutralConfiguration(), std::nullopt});
  EXPECT_THAT([&] { renderer().render(scene, Camera{}); },
              ::testing::ThrowsMessage<DataError>(::testing::AllOf(
                  ::testing::HasSubstr("/nonexistent/missing.dae"),
                  ::testing::HasSubstr("link 'base'"), ::testing::HasSubstr("'broken'"))));
  // A file that exists but is no mesh.
  const fs::path garbage = outputDir() / "garbage.stl";
  std::ofstream(garbage) << "this is not a mesh";
  ModelBuilder b2("garbled");
  b2.setRoot("plate", Inertia::box(1.0, Eigen::Vector3d::Constant(0.1)), false);
  mesh.link = "plate";
  mesh.meshFile = garbage.string();
  b2.addVisual(mesh);
  const auto model2 = std::make_shared<const Model>(b2.build());
  Scene scene2;
  scene2.entities.push_back({model2, model2->neutralConfiguration(), std::nullopt});
  EXPECT_THAT([&] { renderer().render(scene2, Camera{}); },
              ::testing::ThrowsMessage<DataError>(::testing::AllOf(
                  ::testing::HasSubstr(garbage.string()), ::testing::HasSubstr("link 'plate'"))));
}

TEST(Png, RoundTripKeepsEveryByte) {
  Image image;
  image.width = 37;
  image.height = 23;
  image.rgba.resize(37 * 23 * 4);
  for (std::size_t i = 0; i < image.rgba.size(); ++i) {
    image.rgba[i] = static_cast<std::uint8_t>((i * 7919u) % 251u);
  }
  const fs::path file = outputDir() / "round_trip.png";
  writePng(file, image);
  const Image back = readPng(file);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_TRUE(back.rgba == image.rgba);
  const ImageDiff diff = compareImages(image, back, 0);
  EXPECT_EQ(diff.fractionDiffering, 0.0);
  EXPECT_EQ(diff.maxChannelDifference, 0);
}

TEST(Png, MissingOrCorruptFilesThrowNamingThem) {
  const fs::path missing = outputDir() / "does_not_exist.png";
  EXPECT_THAT([&] { readPng(missing); },
              ::testing::ThrowsMessage<DataError>(::testing::HasSubstr(missing.string())));
  const fs::path corrupt = outputDir() / "corrupt.png";
  std::ofstream(corrupt, std::ios::binary) << "\x89PNG\r\n\x1a\n this is not the rest of a PNG";
  EXPECT_THAT([&] { readPng(corrupt); },
              ::testing::ThrowsMessage<DataError>(::testing::HasSubstr(corrupt.string())));
  const fs::path unwritable = fs::path("/proc/mrqp_no_such_dir/out.png");
  Image tiny;
  tiny.width = tiny.height = 1;
  tiny.rgba = {1, 2, 3, 4};
  EXPECT_THAT([&] { writePng(unwritable, tiny); },
              ::testing::ThrowsMessage<DataError>(::testing::HasSubstr(unwritable.string())));
}

TEST(CompareImages, CountsPixelsAboveTheThreshold) {
  Image a;
  a.width = 10;
  a.height = 10;
  a.rgba.assign(400, 100);
  Image b = a;
  b.rgba[0] = 120;          // pixel 0: +20 in red
  b.rgba[4 * 5 + 2] = 110;  // pixel 5: +10 in blue, under the threshold
  const ImageDiff d = compareImages(a, b, 16);
  EXPECT_DOUBLE_EQ(d.fractionDiffering, 0.01);
  EXPECT_EQ(d.maxChannelDifference, 20);
  ASSERT_EQ(d.diff.width, 10);
  EXPECT_EQ(d.diff.rgba[0], 255);  // red marks the differing pixel
  EXPECT_EQ(d.diff.rgba[1], 0);
  EXPECT_EQ(d.diff.rgba[4 * 5], d.diff.rgba[4 * 5 + 1]);  // grey elsewhere
  Image small = a;
  small.width = 5;
  small.rgba.resize(200);
  const ImageDiff sizes = compareImages(a, small, 16);
  EXPECT_EQ(sizes.fractionDiffering, 1.0);
}

TEST(RenderJvrc1, DrawsItsDaeMeshes) {
  if (!mt::jvrc1Urdf()) GTEST_SKIP() << mt::sharedDataSkipReason();
  Renderer& r = renderer();
  const std::size_t cachedBefore = r.cachedMeshCount();
  const std::optional<Scene> scene = mt::jvrc1Scene(r);
  ASSERT_TRUE(scene);
  const Eigen::AlignedBox3d box = r.bounds(*scene);
  // JVRC-1 is about 1.6 m tall; with its meshes the box reaches its head.
  EXPECT_NEAR(box.min().z(), 0.0, 1e-6);
  EXPECT_GT(box.max().z(), 1.4);
  EXPECT_LT(box.max().z(), 1.9);
  EXPECT_GT(r.cachedMeshCount(), cachedBefore);
  Scene noGrid = *scene;
  noGrid.grid = false;
  const Camera camera = frameCamera(box, 35, 12, kWidth, kHeight);
  const Image image = r.render(noGrid, camera);
  // The robot is in the middle of the framed image, the corners are background.
  EXPECT_GT(nonBackgroundPixels(image, noGrid.background, 130, 60, 190, 180), 1500u);
  EXPECT_EQ(nonBackgroundPixels(image, noGrid.background, 0, 0, 10, 10), 0u);
  // The meshes are cached by file: a second render loads nothing and gives the same bytes.
  const std::size_t cached = r.cachedMeshCount();
  EXPECT_TRUE(r.render(noGrid, camera).rgba == image.rgba);
  EXPECT_EQ(r.cachedMeshCount(), cached);
  const fs::path file = outputDir() / "jvrc1_front_left.png";
  writePng(file, r.render(*scene, camera));
  std::cout << "wrote " << file.string() << "\n";
}

}  // namespace
}  // namespace mrqp

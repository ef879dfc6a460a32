// Writes 640×480 previews of the golden scenes and of JVRC-1 for a person to look at:
//   render_preview [folder]   (default: <source>/out/render, which git ignores)
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <exception>

#include "render_scenes.hpp"
#include "test_models.hpp"

int main(int argc, char** argv) {
  namespace mt = mrqp::testing;
  try {
    const std::filesystem::path folder =
        argc > 1 ? std::filesystem::path(argv[1])
                 : std::filesystem::path(MRQP_SOURCE_DIR) / "out" / "render";
    mrqp::Renderer renderer;
    const auto write = [&](const std::string& name, const mrqp::Scene& scene,
                           const mrqp::Camera& camera) {
      const auto start = std::chrono::steady_clock::now();
      const mrqp::Image image = renderer.render(scene, camera);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      const auto file = folder / (name + ".png");
      mrqp::writePng(file, image);
      fmt::print("{} ({:.1f} ms)\n", file.string(), ms);
    };
    write("humanoid_front_left", mt::humanoidScene(), mt::frontLeftCamera(640, 480));
    write("humanoid_side", mt::humanoidScene(), mt::sideCamera(640, 480));
    write("box_hold", mt::boxHoldScene(), mt::frontLeftCamera(640, 480));
    // Contact forces of the hands on the box, the CoM and the feet's support polygon.
    mrqp::Scene overlays = mt::boxHoldScene();
    const Eigen::Vector3d boxCentre = overlays.entities[1].q.head<3>();
    overlays.com = Eigen::Vector3d(0.06, 0.0, 0.80);
    overlays.supportPolygon = {
        {-0.095, -0.14, 0}, {0.125, -0.14, 0}, {0.125, 0.14, 0}, {-0.095, 0.14, 0}};
    overlays.arrows.push_back(
        {boxCentre + Eigen::Vector3d(0, -0.3, 0), {0, 0.16, 0.05}, {1.0, 0.3, 0.1, 1.0}});
    overlays.arrows.push_back(
        {boxCentre + Eigen::Vector3d(0, 0.3, 0), {0, -0.16, 0.05}, {1.0, 0.3, 0.1, 1.0}});
    write("box_hold_overlays", overlays, mt::frontLeftCamera(640, 480));
    if (const auto jvrc = mt::jvrc1Scene(renderer)) {
      write("jvrc1_front_left", *jvrc, mrqp::frameCamera(renderer.bounds(*jvrc), 35, 12, 640, 480));
      write("jvrc1_side", *jvrc, mrqp::frameCamera(renderer.bounds(*jvrc), 90, 8, 640, 480));
    } else {
      fmt::print("JVRC-1 skipped: {}\n", mt::sharedDataSkipReason());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_preview: %s\n", e.what());
    return 1;
  }
  return 0;
}

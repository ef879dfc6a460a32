// Frame time of the OSMesa renderer at 640×480 on the project humanoid in half_sitting with
// the ground grid, by option set: default (4× MSAA, shadows), no shadows, neither.
// Wall time includes waiting for llvmpipe's threads; CPU time is this thread's alone.

#include <benchmark/benchmark.h>

#include <memory>

#include "mrqp/sim/renderer.hpp"
#include "test_models.hpp"

namespace {

using namespace mrqp;

void renderHumanoid(benchmark::State& state) {
  RendererOptions options;
  options.samples = static_cast<int>(state.range(0));
  options.shadows = state.range(1) != 0;
  Renderer renderer(options);
  const auto model = std::make_shared<const Model>(testing::loadHumanoid());
  Scene scene;
  scene.entities.push_back(
      {model, renderer.placeOnGround(model, model->postureConfiguration("half_sitting")),
       std::nullopt});
  scene.com = Eigen::Vector3d(0.02, 0.0, 0.78);
  scene.supportPolygon = {{-0.09, -0.14, 0}, {0.13, -0.14, 0}, {0.13, 0.14, 0}, {-0.09, 0.14, 0}};
  const Camera camera = frameCamera(renderer.bounds(scene), 35, 15, 640, 480);
  renderer.render(scene, camera);  // shader variants are compiled on first use
  for (auto _ : state) {
    Image image = renderer.render(scene, camera);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.SetLabel(options.samples > 1 ? (options.shadows ? "msaa4+shadows" : "msaa4")
                                     : (options.shadows ? "shadows" : "plain"));
}
BENCHMARK(renderHumanoid)
    ->Args({4, 1})
    ->Args({4, 0})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

// What a video costs a run: the box lift (configs/box_lift.yaml, Bullet) over its first
// seconds without and with video.enabled (640x480, 25 fps, the defaults), wall time. The
// issue's bar: the video run within 25 % of the plain one. Snapshots and the report are off
// in both. Run with --benchmark_enable_random_interleaving=true so that the rounds of the two
// alternate and the machine's drift hits both alike.

#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>
#include <string>

#include "bench_support.hpp"
#include "mrqp/run/run.hpp"

namespace {

using namespace mrqp;

void runBoxLift(benchmark::State& state) {
  const bool video = state.range(0) != 0;
  const double seconds = bench::smoke() ? 0.3 : 8.0;
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("mrqp_bench_video_" + std::to_string(::getpid()));
  std::filesystem::create_directories(out);
  for (auto _ : state) {
    state.PauseTiming();
    auto scenario =
        loadScenario(std::filesystem::path(MRQP_SOURCE_DIR) / "configs" / "box_lift.yaml",
                     {video ? "video.enabled=true" : "video.enabled=false"});
    RunOptions o;
    o.out = out;
    o.snapshots = false;
    o.stopAt = seconds;
    state.ResumeTiming();
    const RunSummary s = runScenario(*scenario, o);
    benchmark::DoNotOptimize(s.simulatedTime);
    // The video run must have written its video (a benchmark that silently skipped it would
    // measure nothing).
    if (video && s.video.empty()) state.SkipWithError("no video was written");
  }
  state.counters["sim_s"] = seconds;
  state.SetLabel(video ? "video 640x480 25 fps" : "no video");
  std::filesystem::remove_all(out);
}
BENCHMARK(runBoxLift)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Repetitions(mrqp::bench::smoke() ? 1 : 5)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

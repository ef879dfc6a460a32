// What telemetry costs per control tick: captureTelemetry plus one sink's publish (memq://,
// UDP multicast on loopback when a multicast route exists, the .lcmlog writer), timed
// against the standing humanoid's controller tick. Counters: tick_us (the controller tick),
// publish_us (capture + publish), percent_of_tick (the target is below 5 %).

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>

#include "bench_support.hpp"
#include "mrqp/lcm/lcm_sinks.hpp"
#include "scenes.hpp"

namespace {

using namespace mrqp;
using Clock = std::chrono::steady_clock;

constexpr double kDt = 0.005;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Runs the controller every iteration; only capture + publish is the iteration's time.
template <class Drain>
void publishPerTick(benchmark::State& state, TelemetrySink& sink, Drain drain) {
  auto s = testing::standingScene(kDt);
  sink.begin(describeRun(s->world, s->robot, kDt, "standing"));
  TelemetryFrame f;
  f.fsmState = "tracking";
  long k = 0;
  double tick = 0, publish = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    s->qp->tick();
    const auto t1 = Clock::now();
    captureTelemetry(*s->qp, s->robot, k, f);
    f.jointTargets = s->world.entity(s->robot).q().tail(s->world.entity(s->robot).nv() - 6);
    sink.publish(f);
    const auto t2 = Clock::now();
    state.SetIterationTime(seconds(t1, t2));
    tick += seconds(t0, t1);
    publish += seconds(t1, t2);
    drain();
    s->qp->integrate(kDt);
    ++k;
  }
  sink.end();
  const double n = static_cast<double>(std::max<long>(k, 1));
  state.counters["tick_us"] = 1e6 * tick / n;
  state.counters["publish_us"] = 1e6 * publish / n;
  state.counters["percent_of_tick"] = 100.0 * publish / std::max(tick, 1e-12);
}

void BM_TelemetryMemq(benchmark::State& state) {
  LcmLiveSink sink("memq://");
  // memq:// keeps messages until they are handled: drain them outside the timed part.
  publishPerTick(state, sink, [&] {
    while (sink.connection().handleTimeout(0) > 0) {
    }
  });
}
BENCHMARK(BM_TelemetryMemq)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(bench::minTime(2.0));

void BM_TelemetryUdpm(benchmark::State& state) {
  const std::string url =
      "udpm://239.255.76.77:" + std::to_string(32000 + getpid() % 1000) + "?ttl=0";
  if (!lcm::LCM(url).good()) {
    state.SkipWithError("no multicast route (sudo ip route add 224.0.0.0/4 dev lo)");
    for (auto _ : state) {
    }
    return;
  }
  LcmLiveSink sink(url);
  publishPerTick(state, sink, [] {});
}
BENCHMARK(BM_TelemetryUdpm)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(bench::minTime(2.0));

void BM_TelemetryLogFile(benchmark::State& state) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("mrqp-bench-" + std::to_string(getpid()) + ".lcmlog");
  {
    LcmLogSink sink(file);
    publishPerTick(state, sink, [] {});
  }
  std::filesystem::remove(file);
}
BENCHMARK(BM_TelemetryLogFile)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(bench::minTime(2.0));

// Capture alone, for reference.
void BM_CaptureOnly(benchmark::State& state) {
  auto s = testing::standingScene(kDt);
  TelemetryFrame f;
  s->qp->tick();
  long k = 0;
  for (auto _ : state) {
    captureTelemetry(*s->qp, s->robot, k++, f);
    benchmark::DoNotOptimize(f.com);
  }
}
BENCHMARK(BM_CaptureOnly)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

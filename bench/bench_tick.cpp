// The whole control tick of the multi-robot QP on the humanoid holding a box with four
// surface contacts (38 + 6 accelerations, 64 generator weights): dynamics, assembly, solve.
// Reports median and 99th percentile of each phase, as a control loop experiences them.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.hpp"
#include "mrqp/error.hpp"
#include "scenes.hpp"

namespace {

using namespace mrqp;

std::unique_ptr<testing::Scene> boxHoldScene(const std::string& solver) {
  auto s = testing::boxHoldScene(0.005, solver);
  s->addTask(
      "type: transform\nname: sway\nentity: robot\nframe: RightHand\ncomponents: position\nweight: "
      "10\n");
  return s;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

void BM_Tick(benchmark::State& state, const std::string& solver) {
  auto s = boxHoldScene(solver);
  s->qp->tick();
  Task* sway = s->qp->findTask("sway");
  std::vector<double> dyn, asmb, solve, total;
  long tick = 0;
  for (auto _ : state) {
    // A slowly moving hand target keeps the problem changing like a control loop.
    const double t = 0.005 * static_cast<double>(tick++);
    sway->setTargetPose(
        SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.25, -0.15 + 0.02 * std::sin(t), 0.85)),
        Vector6d::Zero(), Vector6d::Zero());
    const auto t0 = std::chrono::steady_clock::now();
    const TickReport& r = s->qp->tick();
    const auto t1 = std::chrono::steady_clock::now();
    if (r.status != QpStatus::Optimal) state.SkipWithError(r.failure.c_str());
    s->qp->integrate(0.005);
    dyn.push_back(r.dynamicsSeconds * 1e6);
    asmb.push_back(r.assemblySeconds * 1e6);
    solve.push_back(r.solveSeconds * 1e6);
    total.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  state.counters["dynamics_med_us"] = percentile(dyn, 0.5);
  state.counters["assembly_med_us"] = percentile(asmb, 0.5);
  state.counters["assembly_p99_us"] = percentile(asmb, 0.99);
  state.counters["solve_med_us"] = percentile(solve, 0.5);
  state.counters["solve_p99_us"] = percentile(solve, 0.99);
  state.counters["tick_med_us"] = percentile(total, 0.5);
  state.counters["tick_p99_us"] = percentile(total, 0.99);
  state.counters["variables"] = s->qp->layout().size();
  state.SetLabel(solver);
}

BENCHMARK_CAPTURE(BM_Tick, dense, std::string("dense-active-set"))
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(bench::iterations(3000));
BENCHMARK_CAPTURE(BM_Tick, sparse, std::string("sparse"))
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(bench::iterations(3000));

// The scene `make` builds, or null with the benchmark skipped saying why (a model that does
// not load).
template <class Make>
std::unique_ptr<testing::Scene> sceneOrSkip(benchmark::State& state, Make make) {
  try {
    return make();
  } catch (const Error& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

// The scene of a {robots, boxes} benchmark argument pair (or null, skipped).
std::unique_ptr<testing::Scene> multiRobotScene(benchmark::State& state,
                                                const std::string& solver) {
  return sceneOrSkip(state, [&] {
    return testing::multiRobotScene(static_cast<int>(state.range(0)),
                                    static_cast<int>(state.range(1)), true, solver);
  });
}

// Solve times and failures of a multi-robot benchmark's ticks, reported as its counters.
struct SolveLog {
  std::vector<double> us;
  int failures = 0;
  void add(const TickReport& r) {
    failures += r.status != QpStatus::Optimal;
    us.push_back(r.solveSeconds * 1e6);
  }
  void report(benchmark::State& state, const MultiRobotQp& qp, const std::string& solver) const {
    state.counters["solve_med_us"] = percentile(us, 0.5);
    state.counters["solve_p90_us"] = percentile(us, 0.9);
    state.counters["solve_p99_us"] = percentile(us, 0.99);
    state.counters["variables"] = qp.layout().size();
    state.counters["failures"] = failures;
    state.SetLabel(solver);
  }
};

// The controller's own multi-entity QPs, in a control loop: humanoids side by side, some
// holding a box, the others leaning both hands on a table (testing::multiRobotScene), each
// with a slowly moving hand target. The solve time is what the sparse solver is for: between
// contact events the pattern is the same, every tick warm-started from the last.
void BM_MultiRobotSolve(benchmark::State& state, const std::string& solver) {
  const int robots = static_cast<int>(state.range(0));
  const int boxes = static_cast<int>(state.range(1));
  auto s = multiRobotScene(state, solver);
  if (!s) return;
  testing::SwayingHands sway(*s, robots);
  SolveLog log;
  long tick = 0;
  for (auto _ : state) {
    sway.apply(0.005 * static_cast<double>(tick++));
    log.add(s->qp->tick());
    s->qp->integrate(0.005);
  }
  log.report(state, *s->qp, solver);
  state.counters["entities"] = robots + boxes;
}

// {robots, boxes}: 2 entities (n = 204), 3 (n = 210, 306), 4 (n = 216, 312, 408).
void multiArgs(benchmark::internal::Benchmark* b) {
  for (auto [r, bx] : {std::pair{2, 0}, std::pair{2, 1}, std::pair{3, 0}, std::pair{2, 2},
                       std::pair{3, 1}, std::pair{4, 0}})
    b->Args({r, bx});
  b->ArgNames({"robots", "boxes"})
      ->Unit(benchmark::kMicrosecond)
      ->Iterations(bench::iterations(1000));
}

// The same QPs at a contact event every tick: the last robot's right foot leaves the ground
// and comes back on alternate ticks, so every solve meets a new layout and, for the sparse
// solver, a new pattern to analyze. The worst case; a controller meets it at events.
void BM_MultiRobotContactChange(benchmark::State& state, const std::string& solver) {
  const int robots = static_cast<int>(state.range(0));
  auto s = multiRobotScene(state, solver);
  if (!s) return;
  const std::string robot = "robot" + std::to_string(robots - 1);
  const ContactSpec foot{robot, "RightFoot", "ground", "Ground", 0.8, 0.0, robot + ".RightFoot"};
  s->qp->tick();
  SolveLog log;
  bool off = false;
  for (auto _ : state) {
    if (off)
      s->world.addContact(foot);
    else
      s->world.removeContact(foot.name);
    off = !off;
    log.add(s->qp->tick());
    s->qp->integrate(0.005);
  }
  log.report(state, *s->qp, solver);
}

void changeArgs(benchmark::internal::Benchmark* b) {
  multiArgs(b);
  b->Iterations(bench::iterations(200));
}

// Issue 20's co-carry: two humanoids facing each other carry one 6 kg box by its ends
// (testing::coCarryScene: 2 x 38 + 6 accelerations, four hand contacts on one box), their
// hands swaying; the whole tick (dynamics, assembly, solve), warm-started.
void BM_CoCarryTick(benchmark::State& state, const std::string& solver) {
  auto s = sceneOrSkip(state, [&] { return testing::coCarryScene(solver); });
  if (!s) return;
  testing::SwayingHands sway(*s, 2);
  SolveLog log;
  std::vector<double> tickUs;
  tickUs.reserve(static_cast<std::size_t>(state.max_iterations));
  long tick = 0;
  for (auto _ : state) {
    sway.apply(0.005 * static_cast<double>(tick++));
    const auto t0 = std::chrono::steady_clock::now();
    log.add(s->qp->tick());
    tickUs.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    s->qp->integrate(0.005);
  }
  log.report(state, *s->qp, solver);
  state.counters["tick_med_us"] = bench::percentile(tickUs, 0.5);
}

BENCHMARK_CAPTURE(BM_CoCarryTick, dense, std::string("dense-active-set"))
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(bench::iterations(1000));
BENCHMARK_CAPTURE(BM_CoCarryTick, sparse, std::string("sparse"))
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(bench::iterations(1000));

BENCHMARK_CAPTURE(BM_MultiRobotSolve, dense, std::string("dense-active-set"))->Apply(multiArgs);
BENCHMARK_CAPTURE(BM_MultiRobotSolve, sparse, std::string("sparse"))->Apply(multiArgs);
BENCHMARK_CAPTURE(BM_MultiRobotContactChange, dense, std::string("dense-active-set"))
    ->Apply(changeArgs);
BENCHMARK_CAPTURE(BM_MultiRobotContactChange, sparse, std::string("sparse"))->Apply(changeArgs);

}  // namespace

BENCHMARK_MAIN();

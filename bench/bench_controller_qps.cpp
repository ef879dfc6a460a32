// The project's QP solvers side by side on the controller's own QPs: 50-tick sequences of the
// QPs a running controller assembles (testing::multiRobotScene: one humanoid holding a 3 kg
// box, two humanoids with a box and hands on a table; the hand targets sway as in
// bench_tick's BM_MultiRobotSolve), each solver cold (reset before every solve) and warm
// (the sequence in order). The sequences are recorded once, outside the timing; each
// problem is copied into the solver's input before its solve, as a controller assembles in
// place. Counters: p50/p90 per solve (us), the fraction of solves that were Optimal.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "bench_support.hpp"
#include "dense_active_set.hpp"
#include "scenes.hpp"
#include "sparse_qp.hpp"

namespace {

using namespace mrqp;
using Clock = std::chrono::steady_clock;

// The QPs of `ticks` control ticks of `robots` humanoids, the first `boxes` holding a box.
const std::vector<QpProblem>& sequence(int robots, int boxes) {
  static std::map<std::pair<int, int>, std::vector<QpProblem>> cache;
  auto& seq = cache[{robots, boxes}];
  if (!seq.empty()) return seq;
  auto s = testing::multiRobotScene(robots, boxes, true);
  testing::SwayingHands sway(*s, robots);
  for (int tick = 0; tick < 50; ++tick) {
    sway.apply(0.005 * tick);
    s->qp->tick();
    seq.push_back(s->qp->assembler().problem());
    s->qp->integrate(0.005);
  }
  return seq;
}

using bench::percentile;

template <class Solver>
void run(benchmark::State& state, Solver& solver, bool warm) {
  const auto& seq = sequence(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  QpProblem current = seq[0];
  QpSolution sol;
  solver.solve(current, sol);  // sizes the workspace
  std::vector<double> times;
  std::size_t k = 1, optimal = 0;
  for (auto _ : state) {
    if (k == seq.size()) {  // the wrap-around is a jump: solved, not timed
      k = 0;
      current = seq[k++];
      solver.solve(current, sol);
    }
    current = seq[k++];
    if (!warm) solver.reset();
    const auto t0 = Clock::now();
    solver.solve(current, sol);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    state.SetIterationTime(s);
    times.push_back(1e6 * s);
    optimal += sol.status == QpStatus::Optimal;
  }
  state.counters["p50_us"] = percentile(times, 0.5);
  state.counters["p90_us"] = percentile(times, 0.9);
  state.counters["optimal"] = static_cast<double>(optimal) / std::max<double>(1, times.size());
  state.counters["n"] = static_cast<double>(seq[0].numVariables());
}

void BM_DenseCold(benchmark::State& state) {
  DenseActiveSetSolver solver;
  run(state, solver, false);
}
void BM_DenseWarm(benchmark::State& state) {
  DenseActiveSetSolver solver;
  run(state, solver, true);
}
void BM_SparseCold(benchmark::State& state) {
  SparseQpSolver solver;
  run(state, solver, false);
}
void BM_SparseWarm(benchmark::State& state) {
  SparseQpSolver solver;
  run(state, solver, true);
}

// {robots, boxes}: one humanoid holding a box (n = 82), two with a box (n = 210).
void shapes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"robots", "boxes"})->Args({1, 1})->Args({2, 1});
  b->Unit(benchmark::kMicrosecond)->UseManualTime()->Iterations(bench::iterations(500));
}

BENCHMARK(BM_DenseCold)->Apply(shapes);
BENCHMARK(BM_DenseWarm)->Apply(shapes);
BENCHMARK(BM_SparseCold)->Apply(shapes);
BENCHMARK(BM_SparseWarm)->Apply(shapes);

}  // namespace

BENCHMARK_MAIN();

// Benchmarks of the dense active-set QP solver on control-loop-like QP sequences and on
// block-sparse multi-entity QPs (for comparison with the sparse solver).
//
// Every solve is timed on its own; the counters report the median (p50), p90 and max per
// solve in microseconds, which is what a control loop budget cares about. The benchmark's
// own time column is the mean.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "bench_support.hpp"
#include "dense_active_set.hpp"
#include "random_qp.hpp"

namespace {

using mrqp::DenseActiveSetSolver;
using mrqp::QpProblem;
using mrqp::QpSolution;
using Clock = std::chrono::steady_clock;

constexpr int kSequenceSteps = 400;

// WBC-like sequences, generated once per shape.
const std::vector<QpProblem>& sequence(int n, int me, int mi, int active) {
  static std::map<std::tuple<int, int, int, int>, std::vector<QpProblem>> cache;
  auto key = std::make_tuple(n, me, mi, active);
  auto it = cache.find(key);
  if (it == cache.end()) {
    std::mt19937 rng(static_cast<unsigned>(1000 + n));
    it = cache.emplace(key, mrqp::testing::wbcSequence(rng, n, me, mi, active, kSequenceSteps))
             .first;
  }
  return it->second;
}

// A block-sparse QP and slightly perturbed copies (a slowly changing cost), per shape.
const std::vector<QpProblem>& blockSequence(int entities, int perEntity) {
  static std::map<std::pair<int, int>, std::vector<QpProblem>> cache;
  auto key = std::make_pair(entities, perEntity);
  auto it = cache.find(key);
  if (it == cache.end()) {
    std::mt19937 rng(static_cast<unsigned>(77 + entities));
    QpProblem base = mrqp::testing::blockSparseQp(rng, entities, perEntity);
    std::vector<QpProblem> seq;
    std::normal_distribution<double> noise(0.0, 2e-4);
    Eigen::VectorXd drift = Eigen::VectorXd::Zero(base.g.size());
    for (int k = 0; k < 50; ++k) {
      for (Eigen::Index i = 0; i < drift.size(); ++i) drift[i] += noise(rng);
      QpProblem qp = base;
      qp.g += drift * (1.0 + base.g.lpNorm<Eigen::Infinity>());
      seq.push_back(std::move(qp));
    }
    it = cache.emplace(key, std::move(seq)).first;
  }
  return it->second;
}

using mrqp::bench::percentile;

// Solves the problems of `seq` in order, cycling; the wrap-around solve (a large jump) and
// the very first solve (sizes the workspace) are not timed. Each problem is first copied into
// one QpProblem, as a controller assembles its QP in place before solving, so the solver
// finds the data in cache as it would in a control loop; only solve() is timed.
void runSequence(benchmark::State& state, const std::vector<QpProblem>& seq, bool warm) {
  DenseActiveSetSolver::Options options;
  options.warmStart = warm;
  DenseActiveSetSolver solver(options);
  QpSolution sol;
  QpProblem current = seq[0];
  solver.solve(current, sol);
  std::vector<double> times;
  times.reserve(1 << 16);
  std::size_t k = 1;
  long accepted = 0, iterations = 0, active = 0, failures = 0;
  for (auto _ : state) {
    if (k == seq.size()) {
      k = 0;
      current = seq[k++];
      solver.solve(current, sol);
    }
    current = seq[k];
    const auto t0 = Clock::now();
    solver.solve(current, sol);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(sol.x.data());
    const double seconds = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(seconds);
    times.push_back(1e6 * seconds);
    accepted += solver.lastStats().warmAccepted ? 1 : 0;
    iterations += sol.iterations;
    active += solver.lastStats().activeSetSize;
    failures += sol.status == mrqp::QpStatus::Optimal ? 0 : 1;
    ++k;
  }
  const auto count = static_cast<double>(std::max<std::size_t>(1, times.size()));
  state.counters["p50_us"] = percentile(times, 0.5);
  state.counters["p90_us"] = percentile(times, 0.9);
  state.counters["max_us"] = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
  state.counters["accepted"] = static_cast<double>(accepted) / count;
  state.counters["iters"] = static_cast<double>(iterations) / count;
  state.counters["active"] = static_cast<double>(active) / count;
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["n"] = static_cast<double>(seq[0].numVariables());
}

// Args: n, me, mi, active.
void BM_WbcCold(benchmark::State& state) {
  runSequence(state,
              sequence(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                       static_cast<int>(state.range(2)), static_cast<int>(state.range(3))),
              false);
}
void BM_WbcWarm(benchmark::State& state) {
  runSequence(state,
              sequence(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                       static_cast<int>(state.range(2)), static_cast<int>(state.range(3))),
              true);
}
// Args: entities, variables per entity.
void BM_BlockSparseCold(benchmark::State& state) {
  runSequence(state,
              blockSequence(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))),
              false);
}
void BM_BlockSparseWarm(benchmark::State& state) {
  runSequence(state,
              blockSequence(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))),
              true);
}

void wbcShapes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "me", "mi", "active"});
  b->Args({70, 6, 100, 25});
  b->Args({70, 12, 100, 25});
  b->Args({130, 16, 186, 46});
  b->Unit(benchmark::kMicrosecond)->UseManualTime();
}
void blockShapes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"entities", "per"});
  b->Args({2, 75});
  b->Args({3, 90});
  b->Args({4, 100});
  b->Unit(benchmark::kMicrosecond)->UseManualTime();
}

}  // namespace

BENCHMARK(BM_WbcCold)->Apply(wbcShapes);
BENCHMARK(BM_WbcWarm)->Apply(wbcShapes);
BENCHMARK(BM_BlockSparseCold)->Apply(blockShapes);
BENCHMARK(BM_BlockSparseWarm)->Apply(blockShapes);

BENCHMARK_MAIN();

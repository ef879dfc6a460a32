// The sparse QP solver on block-sparse problems (2–4 entities, n = 150–400) and on
// warm-started WBC sequences (n = 70, 130), beside the dense active-set solver when built.
//
// BlockSparse cycles through 4 random instances of each shape; their coupling rows differ.
// The sparse solver analyzes the union of patterns that differ a little (as contacts that
// come and go do), so after the warm-up its solves reuse one analysis of that union.
// BlockSparsePatternChange gives a running solver a pattern it has not seen at every solve
// (the entities lose a variable after another, as at contact events): each pays a whole
// analysis in the existing workspace. BlockSparseNewPattern gives every solve a fresh solver
// (constructed outside the timing): each pays a whole analysis and the workspace sizing.
// BlockSparseSamePattern cycles through 4 cost vectors of one instance, so the pattern stays cached
// as in a control loop. All reset the warm start before every solve (cold solves). WbcSequence
// solves a slowly varying sequence in order with warm starts. Medians over 5 repetitions are
// reported.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <tuple>
#include <type_traits>
#include <vector>

#include "kkt_system.hpp"
#include "random_qp.hpp"
#include "sparse_data.hpp"
#include "sparse_qp.hpp"
#ifdef MRQP_BENCH_WITH_DENSE
#include "dense_active_set.hpp"
#endif

namespace {

using namespace mrqp;

constexpr int kInstances = 4;

// Random instances of one shape. With `shrink`, the entities lose one variable after another
// (n, n − e, n − 2e, n − 3e for e entities), as contacts that come and go change the variable
// layout: no two share a pattern, so every solve of a running solver analyzes a new one in its
// existing workspace.
const std::vector<QpProblem>& blockProblems(int entities, int n, bool shrink = false) {
  static std::map<std::tuple<int, int, bool>, std::vector<QpProblem>> cache;
  auto& v = cache[{entities, n, shrink}];
  if (v.empty()) {
    std::mt19937 rng(static_cast<unsigned>(1000 * entities + n));
    for (int i = 0; i < kInstances; ++i)
      v.push_back(testing::blockSparseQp(rng, entities, n / entities - (shrink ? i : 0)));
  }
  return v;
}

// One instance per shape with 4 perturbed cost vectors: every solve is cold but the
// sparsity pattern is the same, as for a controller whose structure does not change.
const std::vector<QpProblem>& blockProblemsSamePattern(int entities, int n) {
  static std::map<std::pair<int, int>, std::vector<QpProblem>> cache;
  auto& v = cache[{entities, n}];
  if (v.empty()) {
    std::mt19937 rng(static_cast<unsigned>(1000 * entities + n));
    QpProblem base = testing::blockSparseQp(rng, entities, n / entities);
    std::normal_distribution<double> noise(0.0, 1.0);
    const double scale = 1e-2 * base.g.lpNorm<Eigen::Infinity>();
    for (int i = 0; i < kInstances; ++i) {
      QpProblem qp = base;
      for (Eigen::Index j = 0; j < qp.g.size(); ++j) qp.g[j] += scale * noise(rng);
      v.push_back(std::move(qp));
    }
  }
  return v;
}

const std::vector<QpProblem>& wbcProblems(int n) {
  static std::map<int, std::vector<QpProblem>> cache;
  auto& v = cache[n];
  if (v.empty()) {
    std::mt19937 rng(static_cast<unsigned>(n));
    if (n <= 70)
      v = testing::wbcSequence(rng, 70, 8, 100, 25, 200);
    else
      v = testing::wbcSequence(rng, 130, 16, 180, 45, 200);
  }
  return v;
}

// Per-solve work of the sparse solver, reported beside its times.
struct Work {
  double factorizations = 0, polishAttempts = 0, solves = 0;
  long count = 0;
  template <class Solver>
  void add(const Solver& solver) {
    if constexpr (std::is_same_v<Solver, SparseQpSolver>) {
      factorizations += solver.stats().factorizations;
      polishAttempts += solver.stats().polishAttempts;
      solves += static_cast<double>(solver.stats().solves);
      ++count;
    }
  }
  void report(benchmark::State& state) const {
    if (count == 0) return;
    state.counters["factorizations"] = factorizations / static_cast<double>(count);
    state.counters["polish_attempts"] = polishAttempts / static_cast<double>(count);
    state.counters["solves"] = solves / static_cast<double>(count);
  }
};

enum class Set { Alternating, SamePattern, Resized };

template <class Solver, Set set>
void solveBlock(benchmark::State& state) {
  const int entities = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const auto& problems = set == Set::SamePattern ? blockProblemsSamePattern(entities, n)
                         : set == Set::Resized   ? blockProblems(entities, n, true)
                                                 : blockProblems(entities, n);
  Solver solver;
  QpSolution sol;
  for (const QpProblem& qp : problems) solver.solve(qp, sol);  // sizes the workspace
  std::size_t k = 0;
  int failures = 0;
  Work work;
  for (auto _ : state) {
    solver.reset();
    solver.solve(problems[k++ % problems.size()], sol);
    failures += sol.status != QpStatus::Optimal;
    work.add(solver);
    benchmark::DoNotOptimize(sol.x.data());
  }
  state.counters["failures"] = failures;
  work.report(state);
}

template <class Solver>
void solveBlockFresh(benchmark::State& state) {
  const auto& problems =
      blockProblems(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  QpSolution sol;
  std::size_t k = 0;
  int failures = 0;
  Work work;
  for (auto _ : state) {
    state.PauseTiming();
    auto solver = std::make_unique<Solver>();
    state.ResumeTiming();
    solver->solve(problems[k++ % problems.size()], sol);
    failures += sol.status != QpStatus::Optimal;
    work.add(*solver);
    benchmark::DoNotOptimize(sol.x.data());
    state.PauseTiming();
    solver.reset();
    state.ResumeTiming();
  }
  state.counters["failures"] = failures;
  work.report(state);
}

// The sparse solver's symbolic analysis of its ADMM system alone (AMD ordering, elimination
// tree, supernodes, storage layout, numeric workspace sizing), cycling over the instances:
// the part of a new pattern's cost that a cached one does not pay.
void analyzeBlock(benchmark::State& state) {
  const auto& problems =
      blockProblems(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<sparse_detail::SparseQpData> data(problems.size());
  for (std::size_t i = 0; i < problems.size(); ++i) data[i].load(problems[i]);
  sparse_detail::KktSystem kkt;
  std::vector<int> rows;
  std::size_t k = 0;
  for (auto _ : state) {
    const sparse_detail::SparseQpData& d = data[k++ % data.size()];
    rows.resize(d.m);
    std::iota(rows.begin(), rows.end(), 0);
    if (!kkt.build(d, rows)) state.SkipWithError("analysis failed");
  }
}

template <class Solver>
void solveWbc(benchmark::State& state) {
  const auto& seq = wbcProblems(static_cast<int>(state.range(0)));
  Solver solver;
  QpSolution sol;
  std::size_t k = 0;
  int failures = 0;
  for (auto _ : state) {
    solver.solve(seq[k++ % seq.size()], sol);
    failures += sol.status != QpStatus::Optimal;
    benchmark::DoNotOptimize(sol.x.data());
  }
  state.counters["failures"] = failures;
}

void blockArgs(benchmark::internal::Benchmark* b) {
  for (int entities : {2, 3, 4}) {
    for (int n : {150, 200, 300, 400}) b->Args({entities, n});
  }
  b->ArgNames({"entities", "n"})
      ->Unit(benchmark::kMillisecond)
      ->Repetitions(5)
      ->ReportAggregatesOnly(true);
}

void wbcArgs(benchmark::internal::Benchmark* b) {
  b->Arg(70)
      ->Arg(130)
      ->ArgName("n")
      ->Unit(benchmark::kMicrosecond)
      ->Repetitions(5)
      ->ReportAggregatesOnly(true);
}

}  // namespace

BENCHMARK(solveBlock<SparseQpSolver, Set::Alternating>)
    ->Name("BlockSparse/sparse")
    ->Apply(blockArgs);
BENCHMARK(solveBlock<SparseQpSolver, Set::SamePattern>)
    ->Name("BlockSparseSamePattern/sparse")
    ->Apply(blockArgs);
BENCHMARK(solveBlock<SparseQpSolver, Set::Resized>)
    ->Name("BlockSparsePatternChange/sparse")
    ->Apply(blockArgs);
BENCHMARK(solveBlockFresh<SparseQpSolver>)->Name("BlockSparseNewPattern/sparse")->Apply(blockArgs);
BENCHMARK(analyzeBlock)->Name("BlockSparseAnalysis/sparse")->Apply(blockArgs);
BENCHMARK(solveWbc<SparseQpSolver>)->Name("WbcSequence/sparse")->Apply(wbcArgs);
#ifdef MRQP_BENCH_WITH_DENSE
BENCHMARK(solveBlock<DenseActiveSetSolver, Set::Alternating>)
    ->Name("BlockSparse/dense-active-set")
    ->Apply(blockArgs);
BENCHMARK(solveBlock<DenseActiveSetSolver, Set::SamePattern>)
    ->Name("BlockSparseSamePattern/dense-active-set")
    ->Apply(blockArgs);
BENCHMARK(solveBlock<DenseActiveSetSolver, Set::Resized>)
    ->Name("BlockSparsePatternChange/dense-active-set")
    ->Apply(blockArgs);
BENCHMARK(solveBlockFresh<DenseActiveSetSolver>)
    ->Name("BlockSparseNewPattern/dense-active-set")
    ->Apply(blockArgs);
BENCHMARK(solveWbc<DenseActiveSetSolver>)->Name("WbcSequence/dense-active-set")->Apply(wbcArgs);
#endif

BENCHMARK_MAIN();

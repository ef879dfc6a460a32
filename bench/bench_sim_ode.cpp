// ODE backend: physics steps per second at 1 ms for the project's humanoid standing in
// half-sitting under its position servos, alone and with a free 3 kg box resting beside it,
// and for the box alone (the cost floor of one contact set).

#include <benchmark/benchmark.h>

#include <memory>

#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/objects.hpp"
#include "mrqp/sim/simulator.hpp"
#include "test_models.hpp"

namespace {

using namespace mrqp;
using Eigen::VectorXd;

void addHumanoid(Simulator& sim) {
  auto model = std::make_shared<const Model>(testing::loadHumanoid());
  const Model& m = *model;
  VectorXd q0 = m.postureConfiguration("half_sitting");
  Data data(m);
  forwardKinematics(m, data, q0);
  updateFramePlacements(m, data);
  q0[2] -= data.framePlacement(m.surface(m.surfaceId("LeftFoot")).frame).translation().z();
  SimEntityOptions o;
  o.control = JointControl::Position;
  const int e = sim.addEntity("robot", model, q0, VectorXd::Zero(m.nv()), o);
  const int nj = m.nv() - 6;
  sim.setJointTargets(e, q0.tail(nj), VectorXd::Zero(nj));
}

void addBox(Simulator& sim, double x) {
  BoxParams p;
  p.mass = 3.0;
  auto box = std::make_shared<const Model>(makeBox("box", p));
  VectorXd q0(7);
  q0 << x, 0, p.size.z() / 2, 0, 0, 0, 1;
  sim.addEntity("box", box, q0, VectorXd::Zero(6), {});
}

void run(benchmark::State& state, bool humanoid, bool box) {
  auto sim = makeOdeSimulator({});
  if (humanoid) addHumanoid(*sim);
  if (box) addBox(*sim, humanoid ? 0.6 : 0.0);
  for (int i = 0; i < 100; ++i) sim->step();  // settle the contacts first
  for (auto _ : state) sim->step();
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["contacts"] = static_cast<double>(sim->contacts().size());
}

void BM_OdeHumanoidStanding(benchmark::State& state) {
  run(state, true, false);
}
void BM_OdeHumanoidStandingWithBox(benchmark::State& state) {
  run(state, true, true);
}
void BM_OdeFreeBox(benchmark::State& state) {
  run(state, false, true);
}

BENCHMARK(BM_OdeHumanoidStanding)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OdeHumanoidStandingWithBox)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OdeFreeBox)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

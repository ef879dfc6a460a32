// Physics steps per second of the Bullet backend at 1 ms: the project's humanoid standing
// position-controlled at half_sitting, alone and with a free 3 kg box on the ground. The
// real-time factor is reported alone and with a controller costing 0.3 ms every 5 ms of
// simulated time (the whole-body QP's budget) in the loop.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <string>

#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/objects.hpp"
#include "mrqp/sim/simulator.hpp"
#include "test_models.hpp"

namespace {

using namespace mrqp;

/// Controller cost per control period charged in the "with controller" real-time factor.
constexpr double kControllerSeconds = 0.3e-3;
constexpr double kControlPeriod = 5e-3;

std::unique_ptr<Simulator> standingScene(bool withBox) {
  auto model = std::make_shared<const Model>(testing::loadHumanoid());
  Eigen::VectorXd q0 = model->postureConfiguration("half_sitting");
  Data data(*model);
  forwardKinematics(*model, data, q0);
  updateFramePlacements(*model, data);
  const double soleZ =
      0.5 *
      (data.framePlacement(model->surface(model->surfaceId("LeftFoot")).frame).translation().z() +
       data.framePlacement(model->surface(model->surfaceId("RightFoot")).frame).translation().z());
  q0[2] -= soleZ;
  auto sim = makeBulletSimulator({});
  SimEntityOptions o;
  o.control = JointControl::Position;
  const int robot = sim->addEntity("robot", model, q0, Eigen::VectorXd::Zero(model->nv()), o);
  const Eigen::VectorXd target = q0.tail(model->nv() - 6);
  sim->setJointTargets(robot, target, Eigen::VectorXd::Zero(target.size()));
  if (withBox) {
    BoxParams params;
    params.mass = 3.0;
    auto box = std::make_shared<const Model>(makeBox("box", params));
    Eigen::VectorXd qb = box->neutralConfiguration();
    qb.head<3>() << 0.5, 0.0, params.size.z() / 2;
    sim->addEntity("box", box, qb, Eigen::VectorXd::Zero(6), {});
  }
  // Past the first contact transients: the benchmark measures steady standing.
  for (int i = 0; i < 200; ++i) sim->step();
  return sim;
}

void stepScene(benchmark::State& state, bool withBox) {
  auto sim = standingScene(withBox);
  const auto wallStart = std::chrono::steady_clock::now();
  const std::clock_t cpuStart = std::clock();
  for (auto _ : state) sim->step();
  const double cpu = static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  const double steps =
      static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  const double dt = sim->timeStep();
  // Simulated seconds per second, physics alone and with the controller's share. The CPU
  // figures are what an unloaded machine would give; the wall figures include any load.
  auto report = [&](const std::string& prefix, double seconds) {
    const double perStep = seconds / steps;
    state.counters[prefix + "steps_per_s"] = 1.0 / perStep;
    state.counters[prefix + "rtf"] = dt / perStep;
    state.counters[prefix + "rtf_ctrl"] =
        1.0 / (perStep / dt + kControllerSeconds / kControlPeriod);
  };
  report("wall_", wall);
  report("cpu_", cpu);
  state.counters["contacts"] = static_cast<double>(sim->contacts().size());
}

void BM_BulletHumanoidStanding(benchmark::State& state) {
  stepScene(state, false);
}
void BM_BulletHumanoidAndBox(benchmark::State& state) {
  stepScene(state, true);
}

BENCHMARK(BM_BulletHumanoidStanding)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BulletHumanoidAndBox)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

#pragma once
/// @file
/// The torsional-friction check both backends' tests run: a ball spun on the ground.

#include <functional>
#include <memory>

#include "mrqp/model/model.hpp"
#include "mrqp/sim/simulator.hpp"
#include "test_models.hpp"

namespace mrqp::testing {

/// Friction between the spun ball and the ground.
constexpr double kSpinFriction = 0.5;

/// A simulator factory (makeBulletSimulator, makeOdeSimulator).
using SimulatorFactory = std::function<std::unique_ptr<Simulator>(const SimOptions&)>;

/// What a ball (1 kg, radius 5 cm) spun at 10 rad/s about the vertical on the ground (pair
/// friction 0.5) shows: its spin rate after 0.1 s without a contact patch, and its measured
/// deceleration (rad/s², the slope between 0.02 and 0.08 s, past the first contact's
/// transient) with a patch of radius `radius`.
struct SpinResult {
  double rateWithoutPatch = 0;
  double deceleration = 0;
};

inline SpinResult spinBallOnTheGround(const SimulatorFactory& make, double radius) {
  const double m = 1.0, r = 0.05, w0 = 10.0;
  auto model = std::make_shared<const Model>(ball(m, r));
  auto spinRate = [&](double patch, int steps) {
    SimOptions o;
    o.contactPatchRadius = patch;
    auto sim = make(o);
    Eigen::VectorXd q0 = model->neutralConfiguration(), v0 = Eigen::VectorXd::Zero(6);
    q0[2] = r;
    v0[5] = w0;
    const int e = sim->addEntity("ball", model, q0, v0, {});
    sim->setPairFriction(e, -1, kSpinFriction);
    for (int i = 0; i < steps; ++i) sim->step();
    Eigen::VectorXd q, v;
    sim->state(e, q, v);
    return v[5];
  };
  return {spinRate(0.0, 100), (spinRate(radius, 20) - spinRate(radius, 80)) / 0.06};
}

/// The deceleration a patch of radius `radius` should give that ball: (2/3) mu a m g over
/// its inertia (2/5) m r².
inline double expectedSpinDeceleration(double radius) {
  return 2.0 / 3.0 * kSpinFriction * radius * 9.81 / (0.4 * 0.05 * 0.05);
}

}  // namespace mrqp::testing

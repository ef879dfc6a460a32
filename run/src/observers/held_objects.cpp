// Held objects (those `holding` goals name): one that falls 25 cm below where it started, or
// ends half a metre from the robot, is dropped and stops the run.

#include <fmt/format.h>

#include <limits>

#include "mrqp/model/algorithms.hpp"
#include "mrqp/sim/simulator.hpp"
#include "observers.hpp"

namespace mrqp::observers {

double distanceToRobot(const Model& robot, Data& rd, const Eigen::VectorXd& qr,
                       const Eigen::Vector3d& p) {
  forwardKinematics(robot, rd, qr);
  double best = std::numeric_limits<double>::infinity();
  for (const Surface& s : robot.surfaces())
    best = std::min(best, (updateFramePlacement(robot, rd, s.frame).translation() - p).norm());
  return best;
}

namespace {

class HeldObjects final : public RunObserver {
 public:
  void begin(Run& run) override {
    for (int h : run.scenario().heldObjects()) {
      run.sim().state(run.simIndex(h), q_, v_);
      start_.push_back(q_.head<3>());
    }
  }

  void afterStep(Run& run) override {
    const std::vector<int>& held = run.scenario().heldObjects();
    for (std::size_t h = 0; h < held.size() && !run.stopped(); ++h) {
      run.sim().state(run.simIndex(held[h]), q_, v_);
      const double d = distanceToRobot(run.robotModel(), run.simData(), run.simQ(), q_.head<3>());
      if (q_[2] < start_[h].z() - 0.25 || d > 0.5)
        run.stop(
            fmt::format("dropped {} at t = {:.2f} s (height {:.3f} m, {:.2f} m from the robot)",
                        run.world().entity(held[h]).name(), run.endTime(), q_[2], d));
    }
  }

 private:
  std::vector<Eigen::Vector3d> start_;
  Eigen::VectorXd q_, v_;
};

}  // namespace

std::unique_ptr<RunObserver> makeHeldObjects() {
  return std::make_unique<HeldObjects>();
}

}  // namespace mrqp::observers

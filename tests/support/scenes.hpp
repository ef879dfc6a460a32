#pragma once
/// @file
/// Worlds for formulation tests and benchmarks: the humanoid standing on the ground with the
/// default tasks and constraints, plus objects.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "mrqp/control/controller.hpp"
#include "mrqp/control/world.hpp"
#include "mrqp/plugin/registry.hpp"

namespace mrqp::testing {

/// A world, the plugins, and a controller over them.
struct Scene {
  World world;
  PluginRegistry registry;
  std::unique_ptr<MultiRobotQp> qp;
  int robot = -1;
  int ground = -1;
  ControlContext context() {
    return ControlContext{&world, qp ? qp->options() : ControllerOptions{}};
  }
  /// Adds a task / constraint from YAML text (through the registry, as a run would).
  Task& addTask(const std::string& yaml);
  Constraint& addConstraint(const std::string& yaml);
};

/// Height to give the base so that the humanoid's soles touch z = 0 at configuration q.
double baseHeightOnGround(const Model& robot, const Eigen::VectorXd& q);

/// The humanoid at half-sitting, both feet in contact with the ground (friction 0.8),
/// constraints dynamics, torque_limits, contact, friction_cone, joint_limits, and tasks
/// com (current, weight 1000) and posture (half_sitting, weight 1).
std::unique_ptr<Scene> standingScene(double dt, const std::string& solver = "dense-active-set");

/// Puts a 3 kg box (0.22 x 0.30 x 0.22 m) between the hands of the humanoid `robot`, which
/// stands `y` m to the side of the origin, and latches both hands on its sides where they
/// are (contacts named `<contactPrefix>LeftHand` and `...RightHand`, or the default names
/// when the prefix is empty). Returns the box's entity index.
int addHeldBox(Scene& s, const std::string& robot, const std::string& box, double y = 0.0,
               const std::string& contactPrefix = "");

/// standingScene holding a box (addHeldBox), its CoM task over the robot and the box:
/// 38 + 6 accelerations, 64 generator weights.
std::unique_ptr<Scene> boxHoldScene(double dt, const std::string& solver = "dense-active-set");

/// Several humanoids side by side (1.5 m apart along y), standing on the ground: `robots`
/// entities robot0, robot1, ...; the first `boxes` of them hold a 3 kg box (box0, ...) in
/// both hands; with `handsOnTable` the others lean both hands on a table in front of them.
/// The constraints of standingScene, a CoM task (the robot and its box) and a posture task
/// per robot, a slowly movable hand target `sway<k>` per robot; multi-robot mode. A real
/// multi-entity QP of this controller: 38 accelerations per robot and 6 per box, 16
/// generator weights per foot and per hand contact.
std::unique_ptr<Scene> multiRobotScene(int robots, int boxes, bool handsOnTable,
                                       const std::string& solver = "dense-active-set");

/// Two humanoids facing each other 1.26 m apart along x (robot0 at the origin facing +x,
/// robot1 facing -x), both feet on the ground, carrying one 6 kg box (0.9 x 0.30 x 0.22 m)
/// between them by its ends, two hands each: one multi-robot QP over both robots, the box
/// and the ground (issue 20's co-carry). Tasks: a CoM task per robot over itself, posture,
/// and a hand target `sway<k>` per robot (SwayingHands moves them).
std::unique_ptr<Scene> coCarryScene(const std::string& solver = "dense-active-set");

/// The hand targets `sway<k>` of a multiRobotScene moved as a control loop would see them:
/// each hand swaying 2 cm sideways and 1 cm up and down about where it started (what
/// bench_tick's BM_MultiRobotSolve, bench_controller_qps and the sparse cross-check share).
class SwayingHands {
 public:
  /// Ticks the scene's controller once per robot to read where each hand starts.
  SwayingHands(Scene& scene, int robots);
  /// Sets every target for time `t` (s).
  void apply(double t);

 private:
  std::vector<Task*> sway_;
  std::vector<Eigen::Vector3d> start_;
};

}  // namespace mrqp::testing

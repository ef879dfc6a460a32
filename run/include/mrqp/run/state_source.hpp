#pragma once
/// @file
/// Where the controller's objects start each tick with `controller.object_state: sensed`:
/// the sensed world. In simulation the state is read from the simulator; a live setup
/// provides its own source (e.g. object poses from motion capture). With `planned` (the
/// default) no source is read and the objects follow the QP's own integration.

#include <Eigen/Core>
#include <vector>

namespace mrqp {

class Simulator;
class World;

/// The sensed state of the world's entities, in the controller's frame.
class StateSource {
 public:
  virtual ~StateSource() = default;
  /// The state of world entity `entity` (sizes nq, nv of its model; a floating base's twist
  /// in its body frame); false when this source does not sense that entity.
  virtual bool read(int entity, Eigen::VectorXd& q, Eigen::VectorXd& v) = 0;
};

/// Reads the simulator. A floating object's pose is carried over to the controller's frame
/// through the robot's base (as the state machine's re-estimation does): the controller's
/// robot is its own integration, a few mm from the simulated one, and what matters to a grasp
/// or an approach is where the object is relative to the robot. Fixed-base objects (a door on
/// its hinge) are read as they are. The robot itself is not sensed here (it is position
/// controlled on the controller's own state).
class SimStateSource final : public StateSource {
 public:
  /// `simIndex[e]` is the simulator's entity for world entity e (-1: not simulated); both
  /// references must outlive the source.
  SimStateSource(const World& world, const Simulator& sim, const std::vector<int>& simIndex,
                 int robot);
  bool read(int entity, Eigen::VectorXd& q, Eigen::VectorXd& v) override;

 private:
  const World& world_;
  const Simulator& sim_;
  const std::vector<int>& simIndex_;
  int robot_;
  Eigen::VectorXd qr_, vr_;
};

}  // namespace mrqp

#include <Eigen/Geometry>

#include "mrqp/control/world.hpp"
#include "mrqp/model/spatial.hpp"
#include "mrqp/run/state_source.hpp"
#include "mrqp/sim/simulator.hpp"

namespace mrqp {
namespace {

SE3 basePose(const Eigen::VectorXd& q) {
  return SE3(Eigen::Quaterniond(q[6], q[3], q[4], q[5]).toRotationMatrix(), q.head<3>());
}

}  // namespace

SimStateSource::SimStateSource(const World& world, const Simulator& sim,
                               const std::vector<int>& simIndex, int robot)
    : world_(world), sim_(sim), simIndex_(simIndex), robot_(robot) {}

bool SimStateSource::read(int entity, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  const int s = simIndex_[static_cast<std::size_t>(entity)];
  if (s < 0 || entity == robot_) return false;
  sim_.state(s, q, v);
  const Entity& r = world_.entity(robot_);
  if (!world_.entity(entity).model().hasFloatingBase() || !r.model().hasFloatingBase()) return true;
  sim_.state(simIndex_[static_cast<std::size_t>(robot_)], qr_, vr_);
  // The twist is in the object's own frame, so only the pose changes frames.
  const SE3 pose = basePose(r.q()) * basePose(qr_).inverse() * basePose(q);
  const Eigen::Quaterniond rot(pose.rotation());
  q.head<3>() = pose.translation();
  q.segment<4>(3) << rot.x(), rot.y(), rot.z(), rot.w();
  return true;
}

}  // namespace mrqp

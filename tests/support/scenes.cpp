#include "scenes.hpp"

#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/objects.hpp"
#include "mrqp/model/urdf.hpp"
#include "test_models.hpp"

namespace mrqp::testing {

Task& Scene::addTask(const std::string& yaml) {
  return qp->addTask(registry.createTask(ConfigNode::loadString(yaml, "<test task>"), context()));
}

Constraint& Scene::addConstraint(const std::string& yaml) {
  return qp->addConstraint(
      registry.createConstraint(ConfigNode::loadString(yaml, "<test constraint>"), context()));
}

double baseHeightOnGround(const Model& robot, const Eigen::VectorXd& q) {
  Data d(robot);
  Eigen::VectorXd q0 = q;
  q0.head<3>().setZero();
  forwardKinematics(robot, d, q0);
  double lowest = 0;
  for (const char* s : {"LeftFoot", "RightFoot"})
    lowest = std::min(
        lowest,
        updateFramePlacement(robot, d, robot.surface(robot.surfaceId(s)).frame).translation().z());
  return -lowest;
}

std::unique_ptr<Scene> standingScene(double dt, const std::string& solver) {
  auto s = std::make_unique<Scene>();
  s->registry.loadAll();
  auto robot = std::make_shared<const Model>(loadHumanoid());
  Entity r("robot", robot, EntityKind::Robot);
  Eigen::VectorXd q = robot->postureConfiguration("half_sitting");
  q[2] = baseHeightOnGround(*robot, q);
  r.setState(q, Eigen::VectorXd::Zero(robot->nv()));
  s->robot = s->world.addEntity(std::move(r));
  s->ground = s->world.addEntity(
      Entity("ground", std::make_shared<const Model>(makeGround()), EntityKind::Environment));
  for (const char* foot : {"LeftFoot", "RightFoot"})
    s->world.addContact({"robot", foot, "ground", "Ground", 0.8, 0.0, ""});
  ControllerOptions opt;
  opt.dt = dt;
  s->qp = std::make_unique<MultiRobotQp>(
      s->world,
      s->registry.createSolver(ConfigNode::loadString("type: " + solver + "\n", "<test solver>")),
      opt);
  for (const char* c : {"type: dynamics", "type: torque_limits", "type: contact",
                        "type: friction_cone", "type: joint_limits"})
    s->addConstraint(c);
  s->addTask("type: com\nentity: robot\nweight: 1000\nstiffness: 50\n");
  s->addTask("type: posture\nentity: robot\nposture: half_sitting\nweight: 1\nstiffness: 10\n");
  return s;
}

}  // namespace mrqp::testing

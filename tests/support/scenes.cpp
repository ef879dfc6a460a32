#include "scenes.hpp"

#include <fmt/format.h>

#include <vector>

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

std::unique_ptr<Scene> multiRobotScene(int robots, int boxes, bool handsOnTable,
                                       const std::string& solver) {
  auto s = std::make_unique<Scene>();
  s->registry.loadAll();
  auto robot = std::make_shared<const Model>(loadHumanoid());
  Eigen::VectorXd q = robot->postureConfiguration("half_sitting");
  q[2] = baseHeightOnGround(*robot, q);
  s->ground = s->world.addEntity(
      Entity("ground", std::make_shared<const Model>(makeGround()), EntityKind::Environment));
  BoxParams bp;
  bp.size = Eigen::Vector3d(0.22, 0.30, 0.22);
  bp.mass = 3.0;
  auto box = std::make_shared<const Model>(makeBox("box", bp));
  std::vector<std::string> tasks;  // added once the controller exists
  for (int k = 0; k < robots; ++k) {
    const std::string name = fmt::format("robot{}", k);
    const double y = 1.5 * k;
    Entity r(name, robot, EntityKind::Robot);
    q[1] = y;
    r.setState(q, Eigen::VectorXd::Zero(robot->nv()));
    const int id = s->world.addEntity(std::move(r));
    if (k == 0) s->robot = id;
    for (const char* foot : {"LeftFoot", "RightFoot"})
      s->world.addContact({name, foot, "ground", "Ground", 0.8, 0.0, name + "." + foot});
    std::string comEntities = name;
    if (k < boxes) {
      const std::string b = fmt::format("box{}", k);
      Entity e(b, box, EntityKind::Object);
      Eigen::VectorXd qb = box->neutralConfiguration();
      qb.head<3>() << 0.28, y, 0.84;
      e.setState(qb, Eigen::VectorXd::Zero(6));
      s->world.addEntity(std::move(e));
      // The contacts latch where the hands are now: the QP holds them there.
      for (const char* side : {"Left", "Right"})
        s->world.addContact(
            {name, std::string(side) + "Hand", b, side, 0.8, 0.0, name + "." + side + "Hand"});
      comEntities += ", " + b;
    } else if (handsOnTable) {
      const std::string t = fmt::format("table{}", k);
      Model table =
          makeTable(t, {}).placedAt(SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.7, y, 0.0)));
      s->world.addEntity(
          Entity(t, std::make_shared<const Model>(std::move(table)), EntityKind::Environment));
      for (const char* hand : {"LeftHand", "RightHand"})
        s->world.addContact({name, hand, t, "Top", 0.8, 0.0, name + "." + hand});
    }
    tasks.push_back(fmt::format(
        "type: com\nname: com{}\nentities: [{}]\nweight: 1000\nstiffness: 50\n", k, comEntities));
    tasks.push_back(
        fmt::format("type: posture\nname: posture{}\nentity: {}\nposture: half_sitting\nweight: "
                    "1\nstiffness: 10\n",
                    k, name));
    tasks.push_back(
        fmt::format("type: transform\nname: sway{}\nentity: {}\nframe: RightHand\ncomponents: "
                    "position\nweight: 10\n",
                    k, name));
  }
  ControllerOptions opt;
  opt.dt = 0.005;
  s->qp = std::make_unique<MultiRobotQp>(
      s->world,
      s->registry.createSolver(ConfigNode::loadString("type: " + solver + "\n", "<test solver>")),
      opt);
  s->qp->setMode(ControllerMode::MultiRobot);
  for (const char* c : {"type: dynamics", "type: torque_limits", "type: contact",
                        "type: friction_cone", "type: joint_limits"})
    s->addConstraint(c);
  for (const std::string& t : tasks) s->addTask(t);
  return s;
}

}  // namespace mrqp::testing

#include "scenes.hpp"

#include <fmt/format.h>

#include <cmath>
#include <tuple>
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

namespace {

// A scene with its plugins loaded.
std::unique_ptr<Scene> emptyScene() {
  auto s = std::make_unique<Scene>();
  s->registry.loadAll();
  return s;
}

void addGround(Scene& s) {
  s.ground = s.world.addEntity(
      Entity("ground", std::make_shared<const Model>(makeGround()), EntityKind::Environment));
}

// Adds the humanoid `name` at half-sitting, its soles on z = 0, `y` m to the side.
int addHumanoid(Scene& s, const std::shared_ptr<const Model>& robot, const std::string& name,
                double y) {
  Entity r(name, robot, EntityKind::Robot);
  Eigen::VectorXd q = robot->postureConfiguration("half_sitting");
  q[1] = y;
  q[2] = baseHeightOnGround(*robot, q);
  r.setState(q, Eigen::VectorXd::Zero(robot->nv()));
  return s.world.addEntity(std::move(r));
}

// Both feet of `robot` on the ground (contacts named `<contactPrefix>LeftFoot`..., or the
// default names when the prefix is empty).
void addFeetOnGround(Scene& s, const std::string& robot, const std::string& contactPrefix) {
  for (const char* foot : {"LeftFoot", "RightFoot"})
    s.world.addContact({robot, foot, "ground", "Ground", 0.8, 0.0,
                        contactPrefix.empty() ? "" : contactPrefix + foot});
}

// The controller with `solver` and the constraints every scene has.
void addController(Scene& s, double dt, const std::string& solver) {
  ControllerOptions opt;
  opt.dt = dt;
  s.qp = std::make_unique<MultiRobotQp>(
      s.world,
      s.registry.createSolver(ConfigNode::loadString("type: " + solver + "\n", "<test solver>")),
      opt);
  for (const char* c : {"type: dynamics", "type: torque_limits", "type: contact",
                        "type: friction_cone", "type: joint_limits"})
    s.addConstraint(c);
}

}  // namespace

std::unique_ptr<Scene> standingScene(double dt, const std::string& solver) {
  auto s = emptyScene();
  // The robot is entity 0 and the ground 1, as tests index them.
  s->robot = addHumanoid(*s, std::make_shared<const Model>(loadHumanoid()), "robot", 0.0);
  addGround(*s);
  addFeetOnGround(*s, "robot", "");
  addController(*s, dt, solver);
  s->addTask("type: com\nentity: robot\nweight: 1000\nstiffness: 50\n");
  s->addTask("type: posture\nentity: robot\nposture: half_sitting\nweight: 1\nstiffness: 10\n");
  return s;
}

int addHeldBox(Scene& s, const std::string& robot, const std::string& box, double y,
               const std::string& contactPrefix) {
  BoxParams bp;
  bp.size = Eigen::Vector3d(0.22, 0.30, 0.22);
  bp.mass = 3.0;
  Entity e(box, std::make_shared<const Model>(makeBox(box, bp)), EntityKind::Object);
  Eigen::VectorXd qb = e.model().neutralConfiguration();
  qb.head<3>() << 0.28, y, 0.84;
  e.setState(qb, Eigen::VectorXd::Zero(6));
  const int id = s.world.addEntity(std::move(e));
  // The contacts latch where the hands are now: the QP holds them there.
  for (const char* side : {"Left", "Right"}) {
    const std::string hand = std::string(side) + "Hand";
    s.world.addContact(
        {robot, hand, box, side, 0.8, 0.0, contactPrefix.empty() ? "" : contactPrefix + hand});
  }
  return id;
}

std::unique_ptr<Scene> boxHoldScene(double dt, const std::string& solver) {
  auto s = standingScene(dt, solver);
  addHeldBox(*s, "robot", "box");
  s->qp->removeTask("com");
  s->addTask("type: com\nentities: [robot, box]\nweight: 1000\nstiffness: 50\n");
  return s;
}

std::unique_ptr<Scene> multiRobotScene(int robots, int boxes, bool handsOnTable,
                                       const std::string& solver) {
  auto s = emptyScene();
  addGround(*s);
  auto robot = std::make_shared<const Model>(loadHumanoid());
  std::vector<std::string> tasks;  // added once the controller exists
  for (int k = 0; k < robots; ++k) {
    const std::string name = fmt::format("robot{}", k);
    const double y = 1.5 * k;
    const int id = addHumanoid(*s, robot, name, y);
    if (k == 0) s->robot = id;
    addFeetOnGround(*s, name, name + ".");
    std::string comEntities = name;
    if (k < boxes) {
      const std::string b = fmt::format("box{}", k);
      addHeldBox(*s, name, b, y, name + ".");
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
  addController(*s, 0.005, solver);
  for (const std::string& t : tasks) s->addTask(t);
  return s;
}

std::unique_ptr<Scene> coCarryScene(const std::string& solver) {
  auto s = emptyScene();
  addGround(*s);
  auto robot = std::make_shared<const Model>(loadHumanoid());
  s->robot = addHumanoid(*s, robot, "robot0", 0.0);
  {
    // robot1 turned to face robot0: its hands close in on the box's far end.
    Entity r("robot1", robot, EntityKind::Robot);
    Eigen::VectorXd q = s->world.entity(s->robot).q();
    q[0] = 1.26;
    q.segment<4>(3) << 0, 0, 1, 0;  // yaw pi (x y z w)
    r.setState(q, Eigen::VectorXd::Zero(robot->nv()));
    s->world.addEntity(std::move(r));
  }
  for (const char* name : {"robot0", "robot1"}) addFeetOnGround(*s, name, std::string(name) + ".");
  BoxParams bp;
  bp.size = Eigen::Vector3d(0.9, 0.30, 0.22);
  bp.mass = 6.0;
  Entity box("box", std::make_shared<const Model>(makeBox("box", bp)), EntityKind::Object);
  Eigen::VectorXd qb = box.model().neutralConfiguration();
  qb.head<3>() << 0.63, 0.0, 0.84;
  box.setState(qb, Eigen::VectorXd::Zero(6));
  s->world.addEntity(std::move(box));
  // The contacts latch where the hands are now. Facing -x, robot1's left hand is on the
  // box's right (-y) face.
  for (const auto& [robot, hand, face] :
       {std::tuple{"robot0", "LeftHand", "Left"}, std::tuple{"robot0", "RightHand", "Right"},
        std::tuple{"robot1", "LeftHand", "Right"}, std::tuple{"robot1", "RightHand", "Left"}})
    s->world.addContact({robot, hand, "box", face, 0.8, 0.0, std::string(robot) + "." + hand});
  addController(*s, 0.005, solver);
  for (int k = 0; k < 2; ++k) {
    s->addTask(
        fmt::format("type: com\nname: com{0}\nentities: [robot{0}]\nweight: 1000\n"
                    "stiffness: 50\n",
                    k));
    s->addTask(
        fmt::format("type: posture\nname: posture{0}\nentity: robot{0}\nposture: "
                    "half_sitting\nweight: 1\nstiffness: 10\n",
                    k));
    s->addTask(
        fmt::format("type: transform\nname: sway{0}\nentity: robot{0}\nframe: "
                    "RightHand\ncomponents: position\nweight: 10\n",
                    k));
  }
  return s;
}

SwayingHands::SwayingHands(Scene& scene, int robots) {
  for (int k = 0; k < robots; ++k) sway_.push_back(scene.qp->findTask("sway" + std::to_string(k)));
  for (Task* t : sway_) {
    scene.qp->tick();
    start_.push_back(t->error().head<3>());  // the hand's offset from the origin target
  }
}

void SwayingHands::apply(double t) {
  for (std::size_t k = 0; k < sway_.size(); ++k)
    sway_[k]->setTargetPose(
        SE3(Eigen::Matrix3d::Identity(),
            start_[k] + Eigen::Vector3d(0, 0.02 * std::sin(t + static_cast<double>(k)),
                                        0.01 * std::cos(t))),
        Vector6d::Zero(), Vector6d::Zero());
}

}  // namespace mrqp::testing

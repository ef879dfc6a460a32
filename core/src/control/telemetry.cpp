#include "mrqp/control/telemetry.hpp"

#include "mrqp/control/controller.hpp"
#include "mrqp/control/support_polygon.hpp"
#include "mrqp/control/world.hpp"

namespace mrqp {
namespace {

// Whether `entity` is a free object touching the robot: it then belongs to the multi-robot
// CoM (the paper's robot plus carried box). Articulated objects are fixed to the world, so
// their mass does not load the robot's balance the same way and stays out.
bool carriedByRobot(const World& world, int robot, int entity) {
  if (world.entity(entity).kind() != EntityKind::Object) return false;
  for (const Contact& c : world.contacts())
    if ((c.entityA == robot && c.entityB == entity) || (c.entityA == entity && c.entityB == robot))
      return true;
  return false;
}

// The reference of the first 3-D CoM task: g_ref = g - error, with g the combined CoM of the
// entities the task's rows act on (it may be the multi-robot CoM).
bool comTaskReference(const MultiRobotQp& qp, Eigen::Vector3d& reference) {
  const World& world = qp.world();
  for (const auto& task : qp.tasks()) {
    if (task->typeName() != "com" || task->error().size() != 3) continue;
    const TaskRows& rows = task->rows();
    double mass = 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int b = 0; b < rows.numBlocks(); ++b) {
      const VariableBlock& block =
          qp.layout().blocks()[static_cast<std::size_t>(rows.layoutBlock(b))];
      if (block.kind != VariableBlock::Kind::Acceleration) continue;
      const Entity& e = world.entity(block.owner);
      mass += e.mass();
      c += e.mass() * e.data().com();
    }
    if (mass <= 0) continue;
    reference = c / mass - task->error();
    return true;
  }
  return false;
}

}  // namespace

TelemetryInfo describeRun(const World& world, int robot, double dt, std::string scenario) {
  TelemetryInfo info;
  info.scenario = std::move(scenario);
  info.dt = dt;
  info.robot = robot;
  info.entities.reserve(static_cast<std::size_t>(world.numEntities()));
  for (int i = 0; i < world.numEntities(); ++i) {
    const Entity& e = world.entity(i);
    TelemetryInfo::EntityInfo ei;
    ei.name = e.name();
    ei.kind = toString(e.kind());
    ei.nq = e.nq();
    ei.nv = e.nv();
    ei.dofNames.reserve(static_cast<std::size_t>(e.nv()));
    for (int v = 0; v < e.nv(); ++v) ei.dofNames.push_back(e.model().dofName(v));
    info.entities.push_back(std::move(ei));
  }
  return info;
}

void captureTelemetry(const MultiRobotQp& qp, int robot, long tick, TelemetryFrame& frame) {
  const World& world = qp.world();
  frame.tick = tick;
  frame.time = world.time();

  frame.entities.resize(static_cast<std::size_t>(world.numEntities()));
  for (int i = 0; i < world.numEntities(); ++i) {
    const Entity& e = world.entity(i);
    TelemetryFrame::EntityState& s = frame.entities[static_cast<std::size_t>(i)];
    s.q = e.q();
    s.v = e.v();
    s.qdd = e.qdd();
    s.tau = e.tau();
  }

  const int numContacts = static_cast<int>(world.contacts().size());
  frame.contacts.resize(static_cast<std::size_t>(numContacts));
  for (int c = 0; c < numContacts; ++c) {
    TelemetryFrame::ContactState& s = frame.contacts[static_cast<std::size_t>(c)];
    s.name = world.contact(c).name;
    s.wrench = qp.contactWrench(c);
    s.point = world.contactKinematics(c).frameA.translation();
  }

  const Entity& r = world.entity(robot);
  frame.com = r.data().com();
  double mass = r.mass();
  Eigen::Vector3d weighted = mass * frame.com;
  for (int i = 0; i < world.numEntities(); ++i) {
    if (i == robot || !carriedByRobot(world, robot, i)) continue;
    const Entity& e = world.entity(i);
    mass += e.mass();
    weighted += e.mass() * e.data().com();
  }
  frame.multiCom = mass > 0 ? Eigen::Vector3d(weighted / mass) : frame.com;
  if (!comTaskReference(qp, frame.comReference)) frame.comReference = frame.com;

  // The scratch and the hull keep their capacity from tick to tick (convexHull needs one
  // more slot than there are points).
  thread_local std::vector<Eigen::Vector2d> points;
  std::size_t numPoints = 0;
  for (const Contact& c : world.contacts()) numPoints += static_cast<std::size_t>(c.numPoints());
  if (points.capacity() < numPoints) points.reserve(numPoints);
  if (frame.supportPolygon.capacity() < numPoints + 1) frame.supportPolygon.reserve(numPoints + 1);
  supportPolygon(world, robot, points, frame.supportPolygon);

  frame.tasks.resize(qp.tasks().size());
  for (std::size_t t = 0; t < qp.tasks().size(); ++t) {
    const Task& task = *qp.tasks()[t];
    TelemetryFrame::TaskState& s = frame.tasks[t];
    s.name = task.name();
    s.error = task.error();
    s.errorSpeed = task.errorSpeed();
  }

  const TickReport& report = qp.lastReport();
  frame.solverStatus = report.status;
  frame.solverIterations = report.iterations;
  frame.solveSeconds = report.solveSeconds;
  frame.tickSeconds = report.dynamicsSeconds + report.assemblySeconds + report.solveSeconds;
}

}  // namespace mrqp

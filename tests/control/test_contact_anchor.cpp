// A contact's anchor: latched where A touches B, shifted on purpose (a grip's few mm into an
// object), and latched again when an entity's state is re-estimated or sensed. Latching again
// takes the new relative pose and keeps the shift.

#include <gtest/gtest.h>

#include <memory>

#include "mrqp/control/world.hpp"
#include "mrqp/model/objects.hpp"

namespace mrqp {
namespace {

struct BoxOnTable {
  World world;
  int box = -1;
};

std::unique_ptr<BoxOnTable> boxOnTable() {
  auto s = std::make_unique<BoxOnTable>();
  TableParams tp;
  tp.height = 0.7;
  tp.topSize = Eigen::Vector2d(0.6, 0.6);
  s->world.addEntity(Entity("table", std::make_shared<const Model>(makeTable("table", tp)),
                            EntityKind::Environment));
  BoxParams bp;
  bp.size = Eigen::Vector3d(0.2, 0.2, 0.2);
  Entity box("box", std::make_shared<const Model>(makeBox("box", bp)), EntityKind::Object);
  Eigen::VectorXd q = box.model().neutralConfiguration();
  q.head<3>() << 0, 0, 0.8;
  box.setState(q, Eigen::VectorXd::Zero(6));
  s->box = s->world.addEntity(std::move(box));
  s->world.addContact({"box", "Bottom", "table", "Top", 0.8, 0.0, ""});
  return s;
}

void moveBox(BoxOnTable& s, const Eigen::Vector3d& by) {
  Entity& b = s.world.entity(s.box);
  Eigen::VectorXd q = b.q();
  q.head<3>() += by;
  b.setState(q, b.v());
}

TEST(ContactAnchor, LatchingAgainTakesTheNewPoseAndKeepsTheShift) {
  auto s = boxOnTable();
  s->world.updateDynamics();
  EXPECT_LT(s->world.contactKinematics(0).drift.norm(), 1e-12);
  // The anchor 5 mm along the surface's z: the box is 5 mm from where the contact holds it.
  s->world.shiftContactAnchor(0, Eigen::Vector3d(0, 0, 0.005));
  s->world.updateDynamics();
  EXPECT_NEAR(s->world.contactKinematics(0).drift.norm(), 0.005, 1e-9);
  // Moved 2 cm along x: the drift now has both.
  moveBox(*s, Eigen::Vector3d(0.02, 0, 0));
  s->world.updateDynamics();
  EXPECT_NEAR(s->world.contactKinematics(0).drift.head<3>().norm(), std::hypot(0.02, 0.005), 1e-9);
  // Latched again where it now is: only the shift remains.
  s->world.relatchContact(0);
  s->world.updateDynamics();
  const Vector6d drift = s->world.contactKinematics(0).drift;
  EXPECT_NEAR(drift.head<3>().norm(), 0.005, 1e-9) << drift.transpose();
  EXPECT_LT(drift.tail<3>().norm(), 1e-12);
  // Shifted back: nothing remains, and latching again keeps it so.
  s->world.shiftContactAnchor(0, Eigen::Vector3d(0, 0, -0.005));
  s->world.relatchContact(0);
  s->world.updateDynamics();
  EXPECT_LT(s->world.contactKinematics(0).drift.norm(), 1e-12);
}

}  // namespace
}  // namespace mrqp

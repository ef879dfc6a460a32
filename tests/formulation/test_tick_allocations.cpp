// Between contact events the control tick allocates nothing: heap allocations are counted
// over 1000 ticks of the humanoid holding a box with four surface contacts.

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "mrqp/model/objects.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

TEST(TickAllocations, ThousandTicksWithABoxAndFourContactsAllocateNothing) {
  auto s = testing::standingScene(0.005);
  BoxParams bp;
  bp.size = Eigen::Vector3d(0.22, 0.30, 0.22);
  bp.mass = 3.0;
  Entity box("box", std::make_shared<const Model>(makeBox("box", bp)), EntityKind::Object);
  Eigen::VectorXd qb = box.model().neutralConfiguration();
  qb.head<3>() << 0.28, 0.0, 0.84;
  box.setState(qb, Eigen::VectorXd::Zero(6));
  s->world.addEntity(std::move(box));
  // Hands on the box sides where they are now: the contacts latch the current poses.
  for (const char* side : {"Left", "Right"})
    s->world.addContact({"robot", std::string(side) + "Hand", "box", side, 0.8, 0.0, ""});
  s->qp->setMode(ControllerMode::MultiRobot);
  s->qp->removeTask("com");
  s->addTask("type: com\nentities: [robot, box]\nweight: 1000\nstiffness: 50\n");
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal) << s->qp->lastReport().failure;
  EXPECT_EQ(s->qp->layout().size(), 38 + 6 + 64);
  s->qp->integrate(0.005);
  // A few warm-up ticks let lazily sized solver workspaces settle.
  for (int i = 0; i < 5; ++i) {
    s->qp->tick();
    s->qp->integrate(0.005);
  }
  int failed = 0;
  long allocations = 0;
  {
    testing::AllocationCounter counter;
    for (int i = 0; i < 1000; ++i) {
      if (s->qp->tick().status != QpStatus::Optimal) ++failed;
      s->qp->integrate(0.005);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace mrqp

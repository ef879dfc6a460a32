// Between contact events the control tick allocates nothing: heap allocations are counted
// over 1000 ticks of the humanoid holding a box with four surface contacts.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

#include "allocation_counter.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

// The counter sees what the tick could allocate with: operator new (a vector), malloc (an
// Eigen matrix), and nothing while paused. In the sanitizer build it counts through
// AddressSanitizer's hook, so a zero below is a measurement there too, not a counter that is off.
TEST(TickAllocations, TheCounterSeesNewAndMalloc) {
  testing::AllocationCounter counter;
  {
    std::vector<double> v(100, 1.0);
    Eigen::MatrixXd m = Eigen::MatrixXd::Constant(20, 20, v[3]);
    EXPECT_EQ(m.sum(), 400.0);
  }
  const long seen = counter.count();
  EXPECT_GE(seen, 2);
  counter.pause();
  {
    std::vector<int> w(50, 2);
    EXPECT_EQ(w[7], 2);
  }
  EXPECT_EQ(counter.count(), seen);
}

// Heap allocations of `ticks` control ticks (each integrated); `failed` counts the ticks
// whose QP did not solve.
long allocationsOfTicks(testing::Scene& s, int ticks, int& failed) {
  testing::AllocationCounter counter;
  for (int i = 0; i < ticks; ++i) {
    if (s.qp->tick().status != QpStatus::Optimal) ++failed;
    s.qp->integrate(0.005);
  }
  return counter.count();
}

TEST(TickAllocations, ThousandTicksWithABoxAndFourContactsAllocateNothing) {
  auto s = testing::boxHoldScene(0.005);
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal) << s->qp->lastReport().failure;
  EXPECT_EQ(s->qp->layout().size(), 38 + 6 + 64);
  s->qp->integrate(0.005);
  // A few warm-up ticks let lazily sized solver workspaces settle.
  for (int i = 0; i < 5; ++i) {
    s->qp->tick();
    s->qp->integrate(0.005);
  }
  int failed = 0;
  EXPECT_EQ(allocationsOfTicks(*s, 1000, failed), 0);
  EXPECT_EQ(failed, 0);
}

// The balance constraint's rows (the support polygon, the capture point, the CoM Jacobian's
// horizontal rows per edge) are refilled every tick without allocating either.
TEST(TickAllocations, TheBalanceConstraintAllocatesNothingEither) {
  auto s = testing::boxHoldScene(0.005);
  s->addConstraint("type: balance\nentities: [robot, box]\n");
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal) << s->qp->lastReport().failure;
    s->qp->integrate(0.005);
  }
  int failed = 0;
  EXPECT_EQ(allocationsOfTicks(*s, 1000, failed), 0);
  EXPECT_EQ(failed, 0);
}

}  // namespace
}  // namespace mrqp

// The sparse solver against the dense active-set solver on the controller's own multi-robot
// QPs (testing::multiRobotScene: 2-4 humanoids, boxes held, hands on a table; the shapes
// bench_tick's BM_MultiRobotSolve times), each tick's QP solved by both, the sparse solver
// warm-started along the sequence as in a control loop: where the sparse solver says optimal,
// its objective agrees with the dense one to 1e-7 relative and its KKT residuals on the
// problem as given are within its tolerance; where they are not, it says inaccurate. (Before
// the check and the polish's refinement were fixed it said optimal with objectives 3e-5 to
// 8e-4 above the optimum and x off by up to 13.)

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dense_active_set.hpp"
#include "scenes.hpp"
#include "sparse_qp.hpp"

namespace mrqp {
namespace {

struct Shape {
  int robots, boxes;
};

class SparseOnControllerQps : public ::testing::TestWithParam<Shape> {};

TEST_P(SparseOnControllerQps, OptimalMeansTheDenseSolversObjective) {
  const Shape shape = GetParam();
  auto s = testing::multiRobotScene(shape.robots, shape.boxes, true);
  testing::SwayingHands sway(*s, shape.robots);
  SparseQpSolver sparse;
  QpSolution sol;
  double worst = 0;
  int optimal = 0, inaccurate = 0, worstTick = -1;
  const int ticks = 60;
  for (int tick = 0; tick < ticks; ++tick) {
    sway.apply(0.005 * tick);
    const TickReport& r = s->qp->tick();
    ASSERT_EQ(r.status, QpStatus::Optimal) << r.failure;
    const QpProblem& qp = s->qp->assembler().problem();
    const double dense = s->qp->solution().objective;
    sparse.solve(qp, sol);
    s->qp->integrate(0.005);
    // Whatever the status, it is what the residuals on the problem as given say it is.
    const KktResiduals k = kktResiduals(qp, sol);
    if (sol.status == QpStatus::Inaccurate) {
      ++inaccurate;
      EXPECT_GT(k.max(), sparse.options().kktTolerance) << "tick " << tick;
      continue;
    }
    ASSERT_EQ(sol.status, QpStatus::Optimal) << "tick " << tick << ": " << toString(sol.status);
    ++optimal;
    EXPECT_LE(k.max(), sparse.options().kktTolerance) << "tick " << tick;
    const double gap = std::abs(sol.objective - dense) / std::max(1.0, std::abs(dense));
    if (gap > worst) {
      worst = gap;
      worstTick = tick;
    }
  }
  std::printf(
      "%d robots, %d boxes (n = %ld): %d of %d optimal, %d inaccurate; worst objective gap %.3g "
      "(tick %d)\n",
      shape.robots, shape.boxes, static_cast<long>(s->qp->layout().size()), optimal, ticks,
      inaccurate, worst, worstTick);
  EXPECT_LE(worst, 1e-7) << "tick " << worstTick;
  // Inaccurate is the exception: an unpolished interior-point or ADMM point.
  EXPECT_GE(optimal, ticks - 3);
}

INSTANTIATE_TEST_SUITE_P(Shapes, SparseOnControllerQps,
                         ::testing::Values(Shape{2, 0}, Shape{2, 1}, Shape{3, 0}, Shape{2, 2},
                                           Shape{3, 1}, Shape{4, 0}),
                         [](const auto& info) {
                           return std::to_string(info.param.robots) + "robots" +
                                  std::to_string(info.param.boxes) + "boxes";
                         });

}  // namespace
}  // namespace mrqp

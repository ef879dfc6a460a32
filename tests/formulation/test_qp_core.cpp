// The QP core around the formulation: dumps round-trip exactly and re-solve with either
// solver; an infeasible tick names its rows and leaves no garbage.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mrqp/error.hpp"
#include "mrqp/model/objects.hpp"
#include "mrqp/qp/qp_file.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

using ::testing::HasSubstr;

TEST(QpCore, AssembledQpRoundTripsThroughAFileAndResolvesWithBothSolvers) {
  auto s = testing::standingScene(0.005);
  s->addTask(
      "type: transform\nname: reach\nentity: robot\nframe: RightHand\ncomponents: position\n"
      "target: {xyz: [0.35, -0.2, 0.95]}\n");
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal) << s->qp->lastReport().failure;
    s->qp->integrate(0.005);
  }
  s->qp->tick();
  QpFile f;
  f.problem = s->qp->assembler().problem();
  f.description = s->qp->assembler().description();
  f.solution = s->qp->solution();
  f.comment = "standing humanoid reaching, tick 21";
  const auto path =
      std::filesystem::temp_directory_path() / ("mrqp_qp_" + std::to_string(::getpid()) + ".json");
  writeQpFile(path, f);
  const QpFile g = readQpFile(path);
  std::filesystem::remove(path);
  EXPECT_EQ(g.problem.H, f.problem.H);
  EXPECT_EQ(g.problem.g, f.problem.g);
  EXPECT_EQ(g.problem.A, f.problem.A);
  EXPECT_EQ(g.problem.b, f.problem.b);
  EXPECT_EQ(g.problem.C, f.problem.C);
  EXPECT_EQ(g.problem.l, f.problem.l);
  EXPECT_EQ(g.problem.u, f.problem.u);
  EXPECT_EQ(g.problem.xl, f.problem.xl);
  EXPECT_EQ(g.problem.xu, f.problem.xu);
  EXPECT_EQ(g.description.equalities, f.description.equalities);
  EXPECT_EQ(g.description.variables, f.description.variables);
  ASSERT_TRUE(g.solution);
  EXPECT_EQ(g.solution->x, f.solution->x);
  for (const char* type : {"dense-active-set", "sparse"}) {
    auto solver =
        s->registry.createSolver(ConfigNode::loadString(std::string("type: ") + type + "\n"));
    QpSolution sol;
    solver->solve(g.problem, sol);
    ASSERT_EQ(sol.status, QpStatus::Optimal) << type;
    EXPECT_LE(kktResiduals(g.problem, sol).max(), 1e-6) << type;
    // Force distributions are barely determined (only a small regularization picks one), so
    // the solvers agree on the optimal cost and on the accelerations.
    EXPECT_NEAR(sol.objective, f.solution->objective, 1e-6 * (1 + std::abs(f.solution->objective)))
        << type;
    const VariableBlock& acc = s->qp->layout().block(*s->qp->layout().accelerationBlock(s->robot));
    EXPECT_LE((sol.x - f.solution->x).segment(acc.offset, acc.size).lpNorm<Eigen::Infinity>(), 1e-4)
        << type;
  }
}

TEST(QpCore, MalformedQpFilesNameTheField) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("mrqp_badqp_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path)
      << R"({"format": "mrqp-qp", "version": 1, "n": 2, "me": 0, "mi": 0, "H": [[1, 0], [0]]})";
  try {
    readQpFile(path);
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": field 'H[1]': expected a row of 2 numbers");
  }
  std::ofstream(path) << "{ not json";
  EXPECT_THROW(readQpFile(path), DataError);
  std::filesystem::remove(path);
}

TEST(QpCore, InfeasibleTickNamesTheOffendingRowsAndLeavesNoGarbage) {
  auto s = testing::standingScene(0.005);
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
  // Each sole pressing the ground with 5 kN would need the CoM to accelerate upwards at
  // ~250 m/s²: no joint has the torque for it.
  s->qp->removeConstraint("friction_cone");
  s->addConstraint("type: friction_cone\nmin_normal_force: 5000\n");
  const TickReport& r = s->qp->tick();
  EXPECT_EQ(r.status, QpStatus::Infeasible);
  EXPECT_THAT(r.failure, HasSubstr("QP infeasible at t = 0.000 s"));
  EXPECT_THAT(r.failure, HasSubstr("offending rows: "));
  EXPECT_THAT(r.failure, HasSubstr("torque_limits[robot/"));
  EXPECT_THAT(r.failure, HasSubstr("normal force >= 5000 N"));
  // A family of rows (an entity's dynamics, a contact's generators) is one entry.
  EXPECT_THAT(r.failure, HasSubstr("dynamics[robot] root.vx (+2 alike)"));
  EXPECT_LT(r.failure.size(), 2000u);
  EXPECT_EQ(s->world.entity(s->robot).qdd().norm(), 0.0);
  std::cout << r.failure << "\n";
}

}  // namespace
}  // namespace mrqp

namespace mrqp {
namespace {

// Two objects resting on the ground by their Bottom: the second default name, taken, gains
// its entity ("crate:Bottom/ground"), so that a scenario can have both.
TEST(WorldContacts, ASecondDefaultNameThatIsTakenNamesItsEntity) {
  auto s = testing::standingScene(0.005);
  for (const char* name : {"box", "crate"}) {
    BoxParams p;
    Entity e(name, std::make_shared<const Model>(makeBox(name, p)), EntityKind::Object);
    s->world.addEntity(std::move(e));
    s->world.addContact({name, "Bottom", "ground", "Ground", 0.8, 0.0, ""});
  }
  EXPECT_TRUE(s->world.findContact("Bottom/ground"));
  EXPECT_TRUE(s->world.findContact("crate:Bottom/ground"));
  // A name given twice is still an error.
  EXPECT_THROW(s->world.addContact({"crate", "Top", "ground", "Ground", 0.8, 0.0, "Bottom/ground"}),
               Error);
}

}  // namespace
}  // namespace mrqp

// Contact surfaces proposed from collision geometry (mrqp model --propose-surfaces): on the
// project humanoid they are its hand-written surfaces (soles on the foot boxes' bottoms,
// palms on the pads); on TALOS, from ../shared (skipped when absent), the ones derived by hand
// for configs/talos/talos.surfaces.yaml from its collision meshes' bounds.

#include <gtest/gtest.h>

#include <filesystem>

#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/data.hpp"
#include "mrqp/model/urdf.hpp"
#include "mrqp/sim/surface_proposal.hpp"
#include "test_models.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

// Every proposed surface against the model's own of the same name, in the world at the
// default posture: centre, normal and forward axis, and size (the proposal takes 90 % of the
// face).
void expectProposalMatchesTheModels(const Model& m, double centreTol, double sizeTol) {
  const Eigen::VectorXd q = m.postureConfiguration("half_sitting");
  const std::vector<ProposedSurface> proposed = proposeSurfaces(m, q);
  ASSERT_EQ(proposed.size(), 4u);
  Data d(m);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  for (const ProposedSurface& p : proposed) {
    SCOPED_TRACE(p.name);
    const auto s = m.findSurface(p.name);
    ASSERT_TRUE(s);
    const SE3& shipped = d.framePlacement(m.surface(*s).frame);
    const SE3 mine = d.framePlacement(*m.findFrame(p.link)) * p.placement;
    EXPECT_LE((mine.translation() - shipped.translation()).norm(), centreTol);
    EXPECT_GT(mine.rotation().col(2).dot(shipped.rotation().col(2)), std::cos(0.02));
    EXPECT_GT(mine.rotation().col(0).dot(shipped.rotation().col(0)), std::cos(0.02));
    EXPECT_NEAR(p.size.x(), m.surface(*s).size.x(), sizeTol * m.surface(*s).size.x());
    EXPECT_NEAR(p.size.y(), m.surface(*s).size.y(), sizeTol * m.surface(*s).size.y());
  }
}

TEST(SurfaceProposal, GivesTheHumanoidsOwnSolesAndPalms) {
  expectProposalMatchesTheModels(testing::loadHumanoid(), 0.005, 0.12);
}

TEST(SurfaceProposal, GivesTalossSolesAndTheOuterFacesOfItsGrippers) {
  if (!testing::talosUrdf()) GTEST_SKIP() << testing::sharedDataSkipReason();
  const Model m = loadRobotModule(fs::path(MRQP_SOURCE_DIR) / "configs/talos/robot.yaml");
  expectProposalMatchesTheModels(m, 0.005, 0.08);
}

TEST(SurfaceProposal, AModelWithoutCollisionGeometryIsNamed) {
  const Model m = testing::pendulumChain(2);
  EXPECT_THROW(proposeSurfaces(m, m.neutralConfiguration()), Error);
}

}  // namespace
}  // namespace mrqp

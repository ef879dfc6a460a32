// URDF loading: merged fixed links keep mass and CoM, surfaces and geometry load, and bad
// input gives errors naming the file and the element.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <filesystem>
#include <fstream>

#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/urdf.hpp"
#include "test_models.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// Mass and CoM straight from urdfdom's tree, composing every joint (fixed ones included)
// link by link: an independent check of the loader's merging.
void urdfMassAndCom(const urdf::Link& link, const SE3& pose,
                    const std::map<std::string, double>& jointValues, double& mass,
                    Eigen::Vector3d& mc) {
  if (link.inertial) {
    const auto& p = link.inertial->origin.position;
    mass += link.inertial->mass;
    mc += link.inertial->mass * pose.actPoint(Eigen::Vector3d(p.x, p.y, p.z));
  }
  for (const auto& child : link.child_links) {
    const urdf::Joint& j = *child->parent_joint;
    const auto& o = j.parent_to_joint_origin_transform;
    SE3 origin(Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z)
                   .toRotationMatrix(),
               Eigen::Vector3d(o.position.x, o.position.y, o.position.z));
    SE3 motion;
    auto it = jointValues.find(j.name);
    const double qj = it == jointValues.end() ? 0.0 : it->second;
    const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS)
      motion = SE3(Eigen::AngleAxisd(qj, axis).toRotationMatrix(), Eigen::Vector3d::Zero());
    else if (j.type == urdf::Joint::PRISMATIC)
      motion = SE3(Eigen::Matrix3d::Identity(), axis * qj);
    urdfMassAndCom(*child, pose * origin * motion, jointValues, mass, mc);
  }
}

void checkMergedMassAndCom(const fs::path& urdfFile) {
  const Model model = loadUrdf(urdfFile);
  const auto urdfModel = urdf::parseURDFFile(urdfFile.string());
  ASSERT_TRUE(urdfModel);
  std::mt19937 rng(3);
  Data data(model);
  for (int s = 0; s < 20; ++s) {
    Eigen::VectorXd q = randomConfiguration(model, rng);
    std::map<std::string, double> values;
    for (const Body& b : model.bodies())
      if (b.nq == 1) values[b.jointName] = q[b.idxQ];
    SE3 base;
    if (model.hasFloatingBase()) {
      Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
      base = SE3(quat.toRotationMatrix(), q.head<3>());
    }
    double mass = 0;
    Eigen::Vector3d mc = Eigen::Vector3d::Zero();
    urdfMassAndCom(*urdfModel->getRoot(), base, values, mass, mc);
    EXPECT_NEAR(model.totalMass(), mass, 1e-12 * mass);
    EXPECT_LE((centerOfMass(model, data, q) - mc / mass).norm(), 1e-12);
  }
}

TEST(ModelLoading, HumanoidKeepsMassAndComThroughFixedJointMerging) {
  RobotModule mod;
  loadRobotModule(testing::humanoidModule(), &mod);
  checkMergedMassAndCom(mod.urdf);
}

TEST(ModelLoading, Jvrc1KeepsMassAndComThroughFixedJointMerging) {
  auto p = testing::jvrc1Urdf();
  if (!p) GTEST_SKIP() << testing::sharedDataSkipReason();
  checkMergedMassAndCom(*p);
}

TEST(ModelLoading, HumanoidIsAnHrp4ClassRobot) {
  const Model m = testing::loadHumanoid();
  EXPECT_TRUE(m.hasFloatingBase());
  EXPECT_EQ(m.nq(), m.nv() + 1);
  EXPECT_GE(m.nv() - 6, 32);
  EXPECT_NEAR(m.totalMass(), 39.0, 3.0);
  for (const char* s :
       {"LeftFoot", "RightFoot", "LeftHand", "RightHand", "LeftGripper", "RightGripper"})
    EXPECT_TRUE(m.findSurface(s)) << s;
  EXPECT_TRUE(m.postures().count("half_sitting"));
  // Every actuated joint has finite position, velocity and effort limits.
  for (int iv = m.firstActuatedDof(); iv < m.nv(); ++iv) {
    const Body& b = m.body(m.dofBody(iv));
    EXPECT_TRUE(std::isfinite(m.effortLimit()[iv])) << b.jointName;
    EXPECT_TRUE(std::isfinite(m.velocityLimit()[iv])) << b.jointName;
    EXPECT_TRUE(std::isfinite(m.lowerPositionLimit()[b.idxQ])) << b.jointName;
  }
  EXPECT_FALSE(m.visuals().empty());
  EXPECT_FALSE(m.collisions().empty());
}

TEST(ModelLoading, Jvrc1LoadsWithMeshesThroughPackageUris) {
  auto p = testing::jvrc1Urdf();
  if (!p) GTEST_SKIP() << testing::sharedDataSkipReason();
  const Model m = loadUrdf(*p);
  EXPECT_TRUE(m.hasFloatingBase());
  EXPECT_EQ(m.nv() - 6, 44);
  EXPECT_NEAR(m.totalMass(), 62.4, 0.5);
  int meshes = 0;
  for (const Geometry& g : m.visuals())
    if (g.shape == Geometry::Shape::Mesh) {
      ++meshes;
      EXPECT_TRUE(fs::exists(g.meshFile)) << g.meshUri;
    }
  EXPECT_GT(meshes, 20);
}

// --- bad input -----------------------------------------------------------------------------

class BadUrdf : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mrqp_bad_urdf_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // Loads and returns the ModelError message ("" if it loaded).
  std::string error(const fs::path& p) {
    try {
      loadUrdf(p);
    } catch (const ModelError& e) {
      return e.what();
    }
    return "";
  }

  static std::string robot(const std::string& body) {
    return "<?xml version=\"1.0\"?>\n<robot name=\"bad\">\n"
           "  <link name=\"base\">\n"
           "    <inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" "
           "iyz=\"0\" izz=\"0.1\"/></inertial>\n  </link>\n" +
           body + "</robot>\n";
  }
  static std::string link(const std::string& name, const std::string& mass = "1",
                          const std::string& inertia = "ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\"",
                          const std::string& extra = "") {
    return "  <link name=\"" + name + "\">\n    <inertial><mass value=\"" + mass + "\"/><inertia " +
           inertia + " ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>\n" + extra + "  </link>\n";
  }
  fs::path dir_;
};

TEST_F(BadUrdf, MissingFileNamesTheFile) {
  EXPECT_THAT(error(dir_ / "nope.urdf"), AllOf(HasSubstr("nope.urdf"), HasSubstr("no such file")));
}

TEST_F(BadUrdf, MalformedXmlNamesFileAndLine) {
  fs::path p =
      write("broken.urdf", "<robot name=\"x\">\n  <link name=\"a\">\n  </lnk>\n</robot>\n");
  EXPECT_THAT(error(p), AllOf(HasSubstr("broken.urdf:"), HasSubstr("XML syntax error")));
}

TEST_F(BadUrdf, JointWithoutLimitsNamesTheJointAndLine) {
  fs::path p = write(
      "nolimit.urdf",
      robot(link("arm") + "  <joint name=\"elbow\" type=\"revolute\">\n"
                          "    <parent link=\"base\"/><child link=\"arm\"/><axis xyz=\"0 1 0\"/>\n"
                          "  </joint>\n"));
  EXPECT_THAT(error(p),
              AllOf(HasSubstr("nolimit.urdf:9"), HasSubstr("joint 'elbow'"), HasSubstr("<limit>")));
}

TEST_F(BadUrdf, NonPositiveMassNamesTheLink) {
  fs::path p = write("mass.urdf", robot(link("arm", "-2") +
                                        "  <joint name=\"j\" type=\"fixed\"><parent link=\"base\"/>"
                                        "<child link=\"arm\"/></joint>\n"));
  EXPECT_THAT(error(p), AllOf(HasSubstr("mass.urdf:6"), HasSubstr("link 'arm'"),
                              HasSubstr("mass must be positive")));
}

// NaN and inf are not masses or moments of inertia: named with the text written, where it is.
TEST_F(BadUrdf, NonFiniteMassOrInertiaNamesTheTextAndLine) {
  const std::string joint =
      "  <joint name=\"j\" type=\"fixed\"><parent link=\"base\"/><child link=\"arm\"/></joint>\n";
  for (const std::string mass : {"nan", "inf", "-inf", "1e999"}) {
    fs::path p = write("mass_" + mass + ".urdf", robot(link("arm", mass) + joint));
    EXPECT_THAT(error(p), AllOf(HasSubstr(p.filename().string() + ":7"), HasSubstr("link 'arm'"),
                                HasSubstr("<mass value=\"" + mass + "\"> is not a finite number")))
        << mass;
  }
  fs::path p = write("inertia_nan.urdf",
                     robot(link("arm", "1", "ixx=\"0.1\" iyy=\"nan\" izz=\"0.1\"") + joint));
  EXPECT_THAT(error(p), AllOf(HasSubstr("inertia_nan.urdf:7"), HasSubstr("link 'arm'"),
                              HasSubstr("<inertia iyy=\"nan\"> is not a finite number")));
}

// A 60 000-link chain overflowed the stack of the recursive tree walk: refused by depth.
TEST_F(BadUrdf, ChainDeeperThanTheLimitNamesItsDeepestLink) {
  std::string body;
  const int n = 60000;
  for (int i = 1; i <= n; ++i) {
    body += fmt::format("  <link name=\"l{}\"/>\n", i);
    body += fmt::format(
        "  <joint name=\"j{}\" type=\"fixed\"><parent link=\"{}\"/><child link=\"l{}\"/>"
        "</joint>\n",
        i, i == 1 ? std::string("base") : fmt::format("l{}", i - 1), i);
  }
  const fs::path p = write("chain.urdf", robot(body));
  EXPECT_THAT(error(p), AllOf(HasSubstr("chain.urdf:"), HasSubstr("joints below the root"),
                              HasSubstr("up to 1024 deep")));
  // 1000 links is within the limit and loads.
  body.clear();
  for (int i = 1; i <= 1000; ++i)
    body += fmt::format(
        "{}  <joint name=\"j{}\" type=\"fixed\"><parent link=\"{}\"/><child link=\"l{}\"/>"
        "</joint>\n",
        link(fmt::format("l{}", i), "0.01", "ixx=\"1e-4\" iyy=\"1e-4\" izz=\"1e-4\""), i,
        i == 1 ? std::string("base") : fmt::format("l{}", i - 1), i);
  EXPECT_EQ(error(write("chain1000.urdf", robot(body))), "");
}

// TinyXML parses elements recursively: deep nesting is refused before it parses.
TEST_F(BadUrdf, DeeplyNestedXmlIsRefusedWithItsLine) {
  std::string text = "<robot name=\"deep\">\n";
  for (int i = 0; i < 200000; ++i) text += "<a>";
  const fs::path p = write("deep.urdf", text);
  EXPECT_THAT(error(p), AllOf(HasSubstr("deep.urdf:2"), HasSubstr("nested more than 64")));
}

TEST_F(BadUrdf, InertiaViolatingTriangleInequalityNamesTheLink) {
  fs::path p = write("tri.urdf", robot(link("arm", "1", "ixx=\"0.1\" iyy=\"0.1\" izz=\"0.5\"") +
                                       "  <joint name=\"j\" type=\"fixed\"><parent link=\"base\"/>"
                                       "<child link=\"arm\"/></joint>\n"));
  EXPECT_THAT(error(p), AllOf(HasSubstr("tri.urdf:6"), HasSubstr("link 'arm'"),
                              HasSubstr("triangle inequality")));
}

TEST_F(BadUrdf, MissingMeshNamesTheLinkAndTheUri) {
  fs::path p =
      write("mesh.urdf",
            robot(link("arm", "1", "ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\"",
                       "    <visual><geometry><mesh filename=\"package://ghost/meshes/arm.dae\"/>"
                       "</geometry></visual>\n") +
                  "  <joint name=\"j\" type=\"fixed\"><parent link=\"base\"/><child "
                  "link=\"arm\"/></joint>\n"));
  EXPECT_THAT(error(p), AllOf(HasSubstr("mesh.urdf:6"), HasSubstr("link 'arm'"),
                              HasSubstr("package://ghost/meshes/arm.dae"), HasSubstr("not found")));
}

TEST_F(BadUrdf, UnknownSurfaceLinkNamesTheYamlLineAndTheLink) {
  fs::path p = write("robot.urdf", robot(""));
  write("robot.surfaces.yaml",
        "surfaces:\n  - name: Sole\n    link: foot\n    type: planar\n    size: [0.2, 0.1]\n");
  EXPECT_THAT(error(p), AllOf(HasSubstr("robot.surfaces.yaml:3"), HasSubstr("unknown link 'foot'"),
                              HasSubstr("surfaces[0].link")));
}

TEST_F(BadUrdf, UnknownSurfaceKeyIsRejected) {
  fs::path p = write("robot.urdf", robot(""));
  write("robot.surfaces.yaml",
        "surfaces:\n  - name: Sole\n    link: base\n    type: planar\n    sise: [0.2, 0.1]\n");
  EXPECT_THAT(error(p), AllOf(HasSubstr("robot.surfaces.yaml:5"), HasSubstr("unknown key 'sise'")));
}

TEST(ModelLoading, PackageUrisResolveThroughTheSearchPath) {
  auto p = testing::jvrc1Urdf();
  if (!p) GTEST_SKIP() << testing::sharedDataSkipReason();
  // Copying only the URDF elsewhere breaks the ancestor fallback; the package path mends it.
  const fs::path tmp = fs::temp_directory_path() / ("mrqp_pkg_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  fs::copy_file(*p, tmp / "jvrc1.urdf", fs::copy_options::overwrite_existing);
  EXPECT_THROW(loadUrdf(tmp / "jvrc1.urdf"), ModelError);
  UrdfOptions opt;
  opt.packagePaths = {p->parent_path().parent_path().parent_path()};
  EXPECT_NO_THROW(loadUrdf(tmp / "jvrc1.urdf", opt));
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace mrqp

// URDF loading: merged fixed links keep mass and CoM, surfaces and geometry load, and bad
// input gives errors naming the file and the element.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <filesystem>
#include <fstream>
#include <numbers>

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

// TALOS as Pinocchio 4.1.0 loads it (free flyer): nq 39, nv 38, 90.272192 kg, and the CoM
// at the neutral configuration; massless sensor frames and example-robot-data's mesh URIs
// (package://example-robot-data/robots/talos_data/...) load from ../shared as they are.
TEST(ModelLoading, TalosMatchesPinocchiosMassAndCom) {
  auto p = testing::talosUrdf();
  if (!p) GTEST_SKIP() << testing::sharedDataSkipReason();
  const Model m = loadUrdf(*p);
  EXPECT_EQ(m.nq(), 39);
  EXPECT_EQ(m.nv(), 38);
  EXPECT_NEAR(m.totalMass(), 90.272192, 1e-6);
  Data d(m);
  const Eigen::Vector3d com = centerOfMass(m, d, m.neutralConfiguration());
  EXPECT_NEAR(com.x(), -0.02404194, 1e-6);
  EXPECT_NEAR(com.y(), 0.00122989, 1e-6);
  EXPECT_NEAR(com.z(), -0.15523772, 1e-6);
  for (const char* f : {"rgbd_depth_frame", "imu_link", "left_sole_link"})
    EXPECT_TRUE(m.findFrame(f)) << f;
  checkMergedMassAndCom(*p);
}

// Inverse dynamics of the real robots against the project's own identities: RNEA(q, v, a)
// = M(q) a + N(q, v) with M from CRBA, M symmetric positive definite, and at rest the base
// rows carry the whole weight.
TEST(ModelLoading, RealRobotsInverseDynamicsMatchCrbaAndWeight) {
  std::vector<fs::path> files;
  for (auto p : {testing::talosUrdf(), testing::jvrc1Urdf()})
    if (p) files.push_back(*p);
  if (files.empty()) GTEST_SKIP() << testing::sharedDataSkipReason();
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const Model m = loadUrdf(file);
    Data d(m);
    for (int s = 0; s < 10; ++s) {
      const Eigen::VectorXd q = randomConfiguration(m, rng);
      Eigen::VectorXd v(m.nv()), a(m.nv());
      for (int i = 0; i < m.nv(); ++i) v[i] = normal(rng), a[i] = normal(rng);
      const Eigen::VectorXd tau = rnea(m, d, q, v, a);
      const Eigen::VectorXd n = nonLinearEffects(m, d, q, v);
      const Eigen::MatrixXd M = crba(m, d, q);
      EXPECT_LE((tau - (M * a + n)).norm(), 1e-9 * (1 + tau.norm()));
      EXPECT_LE((M - M.transpose()).norm(), 1e-12 * M.norm());
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues()[0], 0);
      const Eigen::VectorXd g =
          rnea(m, d, q, Eigen::VectorXd::Zero(m.nv()), Eigen::VectorXd::Zero(m.nv()));
      // Base linear force in the base frame: the weight, whatever the posture.
      EXPECT_NEAR(g.head<3>().norm(), m.totalMass() * 9.81, 1e-9 * m.totalMass());
    }
  }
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

// A robot module may take its postures from an SRDF's group states (TALOS's half_sitting);
// the YAML's joints go over them.
TEST(ModelLoading, TalosModuleTakesHalfSittingFromItsSrdf) {
  if (!testing::talosUrdf()) GTEST_SKIP() << testing::sharedDataSkipReason();
  RobotModule mod;
  const Model m = loadRobotModule(fs::path(MRQP_SOURCE_DIR) / "configs/talos/robot.yaml", &mod);
  EXPECT_EQ(mod.defaultPosture, "half_sitting");
  const auto& hs = m.postures().at("half_sitting");
  // Its 30 joints (all but the grippers' two); the root's 7 numbers are left out.
  EXPECT_EQ(hs.size(), 30u);
  EXPECT_DOUBLE_EQ(hs.at("leg_left_4_joint"), 0.859395);
  EXPECT_DOUBLE_EQ(hs.at("arm_right_1_joint"), -0.25847);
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

TEST_F(BadUrdf, NegativeMassNamesTheLink) {
  fs::path p = write("mass.urdf", robot(link("arm", "-2") +
                                        "  <joint name=\"j\" type=\"fixed\"><parent link=\"base\"/>"
                                        "<child link=\"arm\"/></joint>\n"));
  EXPECT_THAT(error(p), AllOf(HasSubstr("mass.urdf:6"), HasSubstr("link 'arm'"),
                              HasSubstr("mass must not be negative, got -2")));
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

// 0.1 + 0.1 against 0.5: 60 % short, no CAD rounding: refused.
TEST_F(BadUrdf, InertiaFarOffTheTriangleInequalityNamesTheLink) {
  fs::path p = write("tri.urdf", robot(link("arm", "1", "ixx=\"0.1\" iyy=\"0.1\" izz=\"0.5\"") +
                                       "  <joint name=\"j\" type=\"fixed\"><parent link=\"base\"/>"
                                       "<child link=\"arm\"/></joint>\n"));
  EXPECT_THAT(error(p), AllOf(HasSubstr("tri.urdf:6"), HasSubstr("link 'arm'"),
                              HasSubstr("triangle inequality"), HasSubstr("60 % short"),
                              HasSubstr("beyond the 25 %")));
}

// The hand link of the issue: 2.30e-6 + 3.49e-6 < 7.27e-6 (20 % short, a CAD export) loads
// with a warning naming the file, its line and the link; strict loading refuses it.
TEST_F(BadUrdf, InertiaOffTheTriangleInequalityByCadRoundingLoadsWithAWarning) {
  const fs::path p = write(
      "cad.urdf", robot(link("hand", "0.2", "ixx=\"2.30e-6\" iyy=\"3.49e-6\" izz=\"7.27e-6\"") +
                        "  <joint name=\"j\" type=\"revolute\"><parent link=\"base\"/>"
                        "<child link=\"hand\"/><axis xyz=\"0 0 1\"/>"
                        "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"));
  const Model m = loadUrdf(p);
  ASSERT_EQ(m.loadWarnings().size(), 1u);
  EXPECT_THAT(m.loadWarnings()[0],
              AllOf(HasSubstr("cad.urdf:6"), HasSubstr("link 'hand'"),
                    HasSubstr("triangle inequality"), HasSubstr("20 % short")));
  // Loaded as given: the joint's inertia is the link's izz.
  Data d(m);
  EXPECT_NEAR(crba(m, d, m.neutralConfiguration())(6, 6), 7.27e-6, 1e-15);
  UrdfOptions strict;
  strict.strict = true;
  try {
    loadUrdf(p, strict);
    ADD_FAILURE() << "strict loading accepted the inertia";
  } catch (const ModelError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("link 'hand'"), HasSubstr("strict")));
  }
}

// Sensor and tool frames (<mass value="0"/>, zero inertia) load as frames; so does a point
// mass (the inertia is zero), and a tiny negative moment from rounding (-1.8e-22) is zero.
TEST_F(BadUrdf, MasslessFrameLinksAndPointMassesLoadWithoutWarnings) {
  const std::string fixed =
      "  <joint name=\"{0}_joint\" type=\"fixed\"><parent link=\"base\"/>"
      "<child link=\"{0}\"/><origin xyz=\"0.1 0 0\"/></joint>\n";
  const fs::path p =
      write("frames.urdf",
            robot(link("imu", "0", "ixx=\"0\" iyy=\"0\" izz=\"0\"") +
                  fmt::format(fmt::runtime(fixed), "imu") +
                  link("tool", "0.5", "ixx=\"0\" iyy=\"0\" izz=\"0\"") +
                  fmt::format(fmt::runtime(fixed), "tool") +
                  link("pad", "0.1", "ixx=\"-1.8e-22\" iyy=\"1e-5\" izz=\"1e-5\"") +
                  fmt::format(fmt::runtime(fixed), "pad") + "  <link name=\"ee_link\"/>\n" +
                  fmt::format(fmt::runtime(fixed), "ee_link")));
  const Model m = loadUrdf(p);
  EXPECT_TRUE(m.loadWarnings().empty());
  EXPECT_NEAR(m.totalMass(), 1.6, 1e-12);
  for (const char* f : {"imu", "tool", "pad", "ee_link"}) EXPECT_TRUE(m.findFrame(f)) << f;
  Data d(m);
  EXPECT_NEAR(centerOfMass(m, d, m.neutralConfiguration()).x(), 0.6 * 0.1 / 1.6, 1e-12);
}

// A movable joint must move some mass or inertia, else the mass matrix is singular.
TEST_F(BadUrdf, JointMovingOnlyMasslessLinksIsRefusedNamingTheJoint) {
  const std::string joint =
      "  <joint name=\"{}\" type=\"revolute\"><parent link=\"{}\"/><child link=\"{}\"/>"
      "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
      "</joint>\n";
  const fs::path empty = write(
      "massless.urdf", robot(link("finger", "0", "ixx=\"0\" iyy=\"0\" izz=\"0\"") +
                             fmt::format(fmt::runtime(joint), "finger_joint", "base", "finger") +
                             "  <link name=\"tip\"/>\n" +
                             fmt::format(fmt::runtime(joint), "tip_joint", "finger", "tip")));
  EXPECT_THAT(error(empty), AllOf(HasSubstr("massless.urdf:"), HasSubstr("joint 'finger_joint'"),
                                  HasSubstr("mass matrix is singular")));
  // A point mass on the joint's axis has no inertia about it either.
  const fs::path onAxis =
      write("on_axis.urdf", robot(link("spin", "1", "ixx=\"0\" iyy=\"0\" izz=\"0\"") +
                                  fmt::format(fmt::runtime(joint), "spin_joint", "base", "spin")));
  EXPECT_THAT(error(onAxis), HasSubstr("joint 'spin_joint'"));
}

// SRDF postures: joints the model lacks are left out; a non-number is named with its line; a
// state naming none of the model's joints is an error.
TEST_F(BadUrdf, SrdfPosturesNameTheirErrors) {
  write("arm.urdf",
        robot(link("arm") + "  <joint name=\"elbow\" type=\"revolute\"><parent link=\"base\"/>"
                            "<child link=\"arm\"/><axis xyz=\"0 1 0\"/><limit lower=\"-2\" "
                            "upper=\"2\" effort=\"1\" velocity=\"1\"/></joint>\n"));
  auto module = [&](const std::string& srdf) {
    write("arm.srdf", "<robot name=\"bad\">\n" + srdf + "</robot>\n");
    const fs::path p = write("arm.yaml", "name: arm\nurdf: arm.urdf\nsrdf: arm.srdf\n");
    return p;
  };
  const Model m = loadRobotModule(
      module("  <group_state name=\"bent\" group=\"all\"><joint name=\"elbow\" value=\"1.5\"/>"
             "<joint name=\"finger\" value=\"0.3\"/></group_state>\n"));
  EXPECT_DOUBLE_EQ(m.postures().at("bent").at("elbow"), 1.5);
  EXPECT_FALSE(m.postures().at("bent").count("finger"));
  try {
    loadRobotModule(
        module("  <group_state name=\"bent\">\n    <joint name=\"elbow\" value=\"x\"/>\n"
               "  </group_state>\n"));
    ADD_FAILURE() << "a non-number was accepted";
  } catch (const ModelError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("arm.srdf:3"), HasSubstr("'elbow'"), HasSubstr("\"x\"")));
  }
  try {
    loadRobotModule(module(
        "  <group_state name=\"other\"><joint name=\"wheel\" value=\"1\"/></group_state>\n"));
    ADD_FAILURE() << "a state of another robot was accepted";
  } catch (const ModelError& e) {
    EXPECT_THAT(e.what(),
                AllOf(HasSubstr("arm.srdf:2"), HasSubstr("group_state 'other' names none")));
  }
}

// "Unlimited" written as +-1e16 rad (a drone's rotors): random configurations stay within a
// turn, where finite differences (mrqp model --self-check) mean something.
TEST_F(BadUrdf, HugeJointRangesAreSampledOverOneTurn) {
  const fs::path p = write(
      "rotor.urdf",
      robot(
          link("rotor") +
          "  <joint name=\"spin\" type=\"revolute\"><parent link=\"base\"/><child link=\"rotor\"/>"
          "<axis xyz=\"0 0 1\"/><limit lower=\"-1e16\" upper=\"1e16\" effort=\"0\" velocity=\"0\"/>"
          "</joint>\n" +
          link("flap") +
          "  <joint name=\"flap\" type=\"revolute\"><parent link=\"base\"/><child link=\"flap\"/>"
          "<axis xyz=\"0 1 0\"/><limit lower=\"4\" upper=\"1e16\" effort=\"1\" velocity=\"1\"/>"
          "</joint>\n"));
  const Model m = loadUrdf(p);
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    EXPECT_LE(std::abs(q[m.body(*m.findBodyOfLink("rotor")).idxQ]), std::numbers::pi);
    const double flap = q[m.body(*m.findBodyOfLink("flap")).idxQ];
    EXPECT_GE(flap, 4);
    EXPECT_LE(flap, 4 + 2 * std::numbers::pi);
  }
}

// A package copied without its outer folders (example-robot-data's robots/talos_data kept
// as talos_data) is found by the rest of the mesh's path, said once in the warnings.
TEST_F(BadUrdf, MeshOfAMovedPackageIsFoundByTheRestOfItsPath) {
  fs::create_directories(dir_ / "talos_data/meshes");
  std::ofstream(dir_ / "talos_data/meshes/arm.stl") << "solid arm\nendsolid arm\n";
  const std::string mesh =
      "    <visual><geometry><mesh filename=\"package://example-robot-data/robots/talos_data/"
      "meshes/arm.stl\"/></geometry></visual>\n";
  fs::create_directories(dir_ / "talos_data/robots");
  const fs::path p = write("talos_data/robots/moved.urdf",
                           robot(link("arm", "1", "ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\"", mesh) +
                                 link("arm2", "1", "ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\"", mesh) +
                                 "  <joint name=\"j\" type=\"fixed\"><parent link=\"base\"/>"
                                 "<child link=\"arm\"/></joint>\n"
                                 "  <joint name=\"j2\" type=\"fixed\"><parent link=\"arm\"/>"
                                 "<child link=\"arm2\"/></joint>\n"));
  const Model m = loadUrdf(p);
  ASSERT_EQ(m.visuals().size(), 2u);
  EXPECT_TRUE(fs::equivalent(m.visuals()[0].meshFile, dir_ / "talos_data/meshes/arm.stl"));
  ASSERT_EQ(m.loadWarnings().size(), 1u);
  EXPECT_THAT(m.loadWarnings()[0], AllOf(HasSubstr("package 'example-robot-data' not found"),
                                         HasSubstr("talos_data/meshes/arm.stl")));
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

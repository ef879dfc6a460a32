#include "test_models.hpp"

#include <fmt/format.h>

#include <numbers>

#include "mrqp/model/urdf.hpp"

namespace mrqp::testing {
namespace {

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

Inertia randomInertia(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.2, 1.0), c(-0.1, 0.1);
  const double m = u(rng) * 3;
  const Eigen::Vector3d size(u(rng) * 0.3, u(rng) * 0.3, u(rng) * 0.3);
  Inertia box = Inertia::box(m, size);
  const Eigen::Matrix3d R = randomRotation(rng);
  return Inertia(m, Eigen::Vector3d(c(rng), c(rng), c(rng)),
                 R * box.inertiaAboutCom() * R.transpose());
}

}  // namespace

Model randomTree(std::mt19937& rng, int numJoints, bool floating) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::uniform_int_distribution<int> kindDist(0, 6);
  ModelBuilder b(fmt::format("random_tree_{}", numJoints));
  b.setRoot("link0", randomInertia(rng), floating);
  std::vector<std::string> links{"link0"};
  for (int i = 1; i <= numJoints; ++i) {
    std::uniform_int_distribution<std::size_t> parentDist(0, links.size() - 1);
    const std::string parent = links[parentDist(rng)];
    JointSpec j;
    j.name = fmt::format("joint{}", i);
    const int kind = kindDist(rng);
    j.kind = kind == 5   ? JointKind::Prismatic
             : kind == 6 ? JointKind::Continuous
                         : JointKind::Revolute;
    j.axis = kind == 0   ? Eigen::Vector3d::UnitX()
             : kind == 1 ? Eigen::Vector3d::UnitY()
             : kind == 2 ? Eigen::Vector3d::UnitZ()
                         : Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    j.origin = SE3(randomRotation(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)));
    j.lower = j.kind == JointKind::Prismatic ? -0.2 : -2.0;
    j.upper = j.kind == JointKind::Prismatic ? 0.2 : 2.0;
    j.velocity = 5;
    j.effort = 100;
    const std::string link = fmt::format("link{}", i);
    b.addLink(link, parent, j, randomInertia(rng));
    links.push_back(link);
    if (i % 3 == 0) {
      // A fixed child with its own mass, merged into the body it hangs from.
      JointSpec f;
      f.name = fmt::format("fixed{}", i);
      f.kind = JointKind::Fixed;
      f.origin = SE3(randomRotation(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)));
      const std::string fl = fmt::format("fixed_link{}", i);
      b.addLink(fl, link, f, randomInertia(rng));
      links.push_back(fl);
    }
  }
  Surface s;
  s.name = "TipSurface";
  s.link = links.back();
  s.size = Eigen::Vector2d(0.1, 0.05);
  b.addSurface(s, SE3(randomRotation(rng), Eigen::Vector3d(0.05, 0, 0)));
  return b.build();
}

Model pendulumChain(int n, double length, double mass) {
  ModelBuilder b(fmt::format("pendulum_{}", n));
  b.setRoot("base", Inertia::zero(), false);
  std::string parent = "base";
  for (int i = 0; i < n; ++i) {
    JointSpec j;
    j.name = fmt::format("hinge{}", i);
    j.kind = JointKind::Continuous;
    j.axis = Eigen::Vector3d::UnitY();
    j.origin = SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, i == 0 ? 0.0 : -length));
    const Inertia rod = Inertia::cylinder(mass, 0.02, length);
    const std::string link = fmt::format("rod{}", i);
    b.addLink(link, parent, j,
              Inertia(mass, Eigen::Vector3d(0, 0, -length / 2), rod.inertiaAboutCom()));
    parent = link;
  }
  return b.build();
}

Model ball(double mass, double radius) {
  ModelBuilder b("ball");
  b.setRoot("ball", Inertia::sphere(mass, radius), true);
  Geometry g;
  g.shape = Geometry::Shape::Sphere;
  g.link = "ball";
  g.radius = radius;
  b.addCollision(g);
  b.addVisual(g);
  return b.build();
}

std::filesystem::path humanoidModule() {
  return std::filesystem::path(MRQP_SOURCE_DIR) / "models/mrqp_humanoid/robot.yaml";
}

Model loadHumanoid() {
  return loadRobotModule(humanoidModule());
}

std::optional<std::filesystem::path> jvrc1Urdf() {
  std::filesystem::path p =
      std::filesystem::path(MRQP_SHARED_DIR) / "data/robots/jvrc1/jvrc_description/urdf/jvrc1.urdf";
  if (std::filesystem::exists(p)) return p;
  return std::nullopt;
}

std::optional<std::filesystem::path> talosUrdf() {
  std::filesystem::path p = std::filesystem::path(MRQP_SHARED_DIR) /
                            "data/robots/talos/talos_data/robots/talos_reduced.urdf";
  if (std::filesystem::exists(p)) return p;
  return std::nullopt;
}

std::string sharedDataSkipReason() {
  return fmt::format(
      "{} is absent: the real models and data in ../shared/data are only for "
      "tests on a development machine, not part of a user's clone",
      std::filesystem::path(MRQP_SHARED_DIR).lexically_normal().string());
}

}  // namespace mrqp::testing

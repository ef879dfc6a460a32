// Loads its own plugin and an installed one through the installed registry and solves with
// both; loads the installed humanoid by name and uses it with the installed core. Built for
// baseline x86-64 against an mrqp built for its own -march (x86-64-v3 by default): Eigen
// objects cross the boundary both ways (QpSolution::x resized by the plugins, Geometry with
// its Vector4d colour read here, Data made here and filled by the core).
#include <cmath>
#include <iostream>
#include <mrqp/config/search_path.hpp>
#include <mrqp/model/algorithms.hpp>
#include <mrqp/model/data.hpp>
#include <mrqp/model/urdf.hpp>
#include <mrqp/plugin/build_facts.hpp>
#include <mrqp/plugin/registry.hpp>

#if defined(__AVX__)
#error \
    "built with AVX: the consumer must be built for baseline x86-64 (mrqp::core must not impose -march)"
#endif

namespace {

int solveWithPlugins(const char* pluginDir) {
  mrqp::PluginRegistry registry;
  registry.addSearchPath(pluginDir);
  registry.loadAll();
  mrqp::QpProblem qp;
  qp.resize(2, 0, 0);
  qp.H.setIdentity();
  qp.g << 1, -2;
  for (const char* type : {"hello", "dense-active-set", "sparse"}) {
    auto solver = registry.createSolver(
        mrqp::ConfigNode::loadString(std::string("type: ") + type + "\n", "consumer"));
    mrqp::QpSolution s;
    solver->solve(qp, s);
    if (s.status != mrqp::QpStatus::Optimal || std::abs(s.x[0] + 1) > 1e-9 ||
        std::abs(s.x[1] - 2) > 1e-9) {
      std::cerr << type << ": wrong solution\n";
      return 1;
    }
    std::cout << type << ": ok\n";
  }
  return 0;
}

int useInstalledModel() {
  const auto file = mrqp::findModelFile("mrqp_humanoid/robot.yaml");
  const mrqp::Model model = mrqp::loadRobotModule(file);
  if (model.visuals().empty()) {
    std::cerr << file << ": no visuals\n";
    return 1;
  }
  // A Geometry laid out differently here than in the core would read as garbage.
  for (const mrqp::Geometry& g : model.visuals())
    if (!(g.rgba.minCoeff() >= 0 && g.rgba.maxCoeff() <= 1) || !model.findBodyOfLink(g.link)) {
      std::cerr << "visual of link '" << g.link << "': rgba " << g.rgba.transpose()
                << ": not a colour of a link of the model\n";
      return 1;
    }
  mrqp::Data data(model);
  const Eigen::VectorXd q = model.neutralConfiguration();
  const Eigen::Vector3d com = mrqp::centerOfMass(model, data, q);
  const double potential = mrqp::potentialEnergy(model, data, q);
  const double expected = -model.totalMass() * model.gravity().dot(com);
  if (!(model.totalMass() > 1) || std::abs(potential - expected) > 1e-9 * std::abs(expected)) {
    std::cerr << "potential energy " << potential << " J, expected " << expected << " J\n";
    return 1;
  }
  std::cout << "model " << model.name() << " from " << file.string() << ": " << model.totalMass()
            << " kg, " << model.visuals().size() << " visuals: ok\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  // What the loader checks for plugins, checked for this program too.
  const std::string mismatch = mrqp::buildFactsMismatch(MRQP_BUILD_FACTS, mrqp::coreBuildFacts());
  if (!mismatch.empty()) {
    std::cerr << "consumer: built with " << mismatch << "\n";
    return 1;
  }
  std::cout << "build facts (EIGEN_MAX_ALIGN_BYTES=" << EIGEN_MAX_ALIGN_BYTES
            << ", alignof(Matrix4d)=" << alignof(Eigen::Matrix4d) << ") as mrqp_core's: ok\n";
  try {
    if (int rc = solveWithPlugins(argv[1])) return rc;
    return useInstalledModel();
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
}

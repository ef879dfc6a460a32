// Loads its own plugin and an installed one through the installed registry; solves with both.
#include <cmath>
#include <iostream>
#include <mrqp/plugin/registry.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  mrqp::PluginRegistry registry;
  registry.addSearchPath(argv[1]);
  registry.loadAll();
  mrqp::QpProblem qp;
  qp.resize(2, 0, 0);
  qp.H.setIdentity();
  qp.g << 1, -2;
  for (const char* type : {"hello", "dense-active-set"}) {
    auto solver = registry.createSolver(
        mrqp::ConfigNode::loadString(std::string("type: ") + type + "\n", "consumer"));
    mrqp::QpSolution s;
    solver->solve(qp, s);
    if (s.status != mrqp::QpStatus::Optimal || std::abs(s.x[0] + 1) > 1e-12 ||
        std::abs(s.x[1] - 2) > 1e-12) {
      std::cerr << type << ": wrong solution\n";
      return 1;
    }
    std::cout << type << ": ok\n";
  }
  return 0;
}

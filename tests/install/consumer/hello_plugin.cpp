// A solver plugin built outside the mrqp tree: returns the unconstrained minimizer.
#include <Eigen/Cholesky>
#include <mrqp/plugin/plugin.hpp>
#include <mrqp/qp/qp_solver.hpp>

namespace {
class HelloSolver final : public mrqp::QpSolver {
 public:
  void solve(const mrqp::QpProblem& qp, mrqp::QpSolution& s) override {
    s.x = -qp.H.llt().solve(qp.g);
    s.status = mrqp::QpStatus::Optimal;
  }
  void reset() override {}
  std::string typeName() const override { return "hello"; }
};
}  // namespace

#ifndef HELLO_NAME
#define HELLO_NAME "consumer_hello"
#endif

MRQP_PLUGIN(HELLO_NAME) {
  registrar.addSolver({"hello", "Out-of-tree test solver", {}},
                      [](const mrqp::ConfigNode&) { return std::make_unique<HelloSolver>(); });
}

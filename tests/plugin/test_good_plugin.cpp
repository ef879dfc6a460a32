// A minimal solver plugin for the registry tests: unconstrained QPs only.
#include <Eigen/Cholesky>

#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/qp_solver.hpp"

namespace {

class EchoSolver final : public mrqp::QpSolver {
 public:
  explicit EchoSolver(double scale) : scale_(scale) {}
  void solve(const mrqp::QpProblem& qp, mrqp::QpSolution& s) override {
    s.x = -scale_ * qp.H.ldlt().solve(qp.g);
    s.status = mrqp::QpStatus::Optimal;
  }
  void reset() override {}
  std::string typeName() const override { return "test-echo"; }

 private:
  double scale_;
};

}  // namespace

MRQP_PLUGIN("test_good") {
  registrar.addSolver(
      {"test-echo", "Unconstrained solver for tests", {{"scale", "number", "1", "factor on x"}}},
      [](const mrqp::ConfigNode& c) {
        return std::make_unique<EchoSolver>(c.get<double>("scale", 1.0));
      });
}

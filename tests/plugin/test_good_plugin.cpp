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

struct EchoConfig {
  double scale = 1;
};

const mrqp::Binding<EchoConfig>& binding() {
  static const mrqp::Binding<EchoConfig> b =
      std::move(mrqp::Binding<EchoConfig>("test-echo", "Unconstrained solver for tests")
                    .field("scale", &EchoConfig::scale, {.doc = "factor on x"}));
  return b;
}

}  // namespace

MRQP_PLUGIN("test_good") {
  registrar.addSolver({"test-echo", "Unconstrained solver for tests", binding().schema()},
                      [](const mrqp::ConfigNode& c) {
                        return std::make_unique<EchoSolver>(binding().load(c).scale);
                      });
}

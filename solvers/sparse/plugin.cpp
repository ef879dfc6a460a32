#include <memory>
#include <sstream>
#include <string>

#include "mrqp/plugin/plugin.hpp"
#include "sparse_qp.hpp"

MRQP_PLUGIN("sparse") {
  using mrqp::ParamInfo;
  const mrqp::SparseQpSolver::Options d;
  auto num = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  registrar.addSolver(
      mrqp::TypeInfo{
          "sparse",
          "ADMM (OSQP-style) on a sparse LDLᵀ with polishing, for large block-sparse QPs",
          {
              ParamInfo{"max_iterations", "number", std::to_string(d.maxIterations),
                        "ADMM iteration limit"},
              ParamInfo{"eps_abs", "number", num(d.epsAbs), "absolute residual tolerance"},
              ParamInfo{"eps_rel", "number", num(d.epsRel), "relative residual tolerance"},
              ParamInfo{"rho", "number", num(d.rho),
                        "ADMM penalty of cold starts (a converged run's, when more than 10x away, "
                        "replaces it)"},
              ParamInfo{"sigma", "number", num(d.sigma), "proximal regularization of x"},
              ParamInfo{"alpha", "number", num(d.alpha), "over-relaxation in (0, 2)"},
              ParamInfo{"polish", "bool", "true", "refine to an exact active-set solution"},
              ParamInfo{"warm_start", "bool", "true", "start from the previous solution"},
              ParamInfo{"adaptive_rho", "bool", "true", "adapt rho from the residual ratio"},
              ParamInfo{"reuse_factorization", "bool", "true",
                        "warm starts first try the previous polishing factorization"},
              ParamInfo{"scaling_iterations", "number", std::to_string(d.scalingIterations),
                        "Ruiz equilibration passes (0: none)"},
          }},
      [](const mrqp::ConfigNode& config) -> std::unique_ptr<mrqp::QpSolver> {
        return std::make_unique<mrqp::SparseQpSolver>(
            mrqp::SparseQpSolver::Options::fromConfig(config));
      });
}

/// @file
/// Registers the dense active-set solver as the "dense-active-set" solver type.

#include <memory>

#include "dense_active_set.hpp"
#include "mrqp/plugin/plugin.hpp"

MRQP_PLUGIN("dense_active_set") {
  using mrqp::ParamInfo;
  mrqp::TypeInfo info{
      "dense-active-set",
      "Dense dual active-set QP solver (Goldfarb-Idnani); needs H positive definite",
      {
          ParamInfo{"max_iterations", "number", "0",
                    "cap on active-set changes per solve; 0 = 10*(n + me + mi)"},
          ParamInfo{"warm_start", "bool", "true",
                    "start from the previous active set when the QP sizes are unchanged"},
          ParamInfo{"feasibility_tolerance", "number", "1e-9",
                    "accepted constraint violation, relative to 1 + |row value|"},
      }};
  registrar.addSolver(std::move(info),
                      [](const mrqp::ConfigNode& c) -> std::unique_ptr<mrqp::QpSolver> {
                        mrqp::DenseActiveSetSolver::Options options;
                        options.maxIterations = c.get<int>("max_iterations", options.maxIterations);
                        if (options.maxIterations < 0)
                          c["max_iterations"].fail("expected a number >= 0");
                        options.warmStart = c.get<bool>("warm_start", options.warmStart);
                        options.feasibilityTolerance =
                            c.getPositive("feasibility_tolerance", options.feasibilityTolerance);
                        return std::make_unique<mrqp::DenseActiveSetSolver>(options);
                      });
}

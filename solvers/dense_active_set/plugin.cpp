/// @file
/// Registers the dense active-set solver as the "dense-active-set" solver type.

#include <memory>

#include "dense_active_set.hpp"
#include "mrqp/config/schema.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace {

using Options = mrqp::DenseActiveSetSolver::Options;

const mrqp::Binding<Options>& binding() {
  static const mrqp::Binding<Options> b = std::move(
      mrqp::Binding<Options>(
          "dense-active-set",
          "Dense dual active-set QP solver (Goldfarb-Idnani); needs H positive definite")
          .field(
              "max_iterations", &Options::maxIterations,
              {.doc =
                   "cap on active-set changes per solve (then MaxIterations); 0 = 10*(n + me + mi)",
               .min = 0.0})
          .field("warm_start", &Options::warmStart,
                 {.doc = "start from the previous active set when the QP sizes are unchanged"})
          .field("feasibility_tolerance", &Options::feasibilityTolerance,
                 {.doc = "accepted violation of a side, relative to 1 + max(|row value|, |bound|)",
                  .min = 0.0,
                  .exclusiveMin = true}));
  return b;
}

}  // namespace

MRQP_PLUGIN("dense_active_set") {
  registrar.addSolver({"dense-active-set", binding().schema()->doc(), binding().schema()},
                      [](const mrqp::ConfigNode& c) -> std::unique_ptr<mrqp::QpSolver> {
                        return std::make_unique<mrqp::DenseActiveSetSolver>(binding().load(c));
                      });
}

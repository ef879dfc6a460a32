/// @file
/// Registers the sparse ADMM solver as the "sparse" solver type.

#include <memory>

#include "mrqp/plugin/plugin.hpp"
#include "sparse_qp.hpp"

MRQP_PLUGIN("sparse") {
  const auto& schema = mrqp::SparseQpSolver::Options::binding().schema();
  registrar.addSolver({"sparse", schema->doc(), schema},
                      [](const mrqp::ConfigNode& config) -> std::unique_ptr<mrqp::QpSolver> {
                        return std::make_unique<mrqp::SparseQpSolver>(
                            mrqp::SparseQpSolver::Options::fromConfig(config));
                      });
}

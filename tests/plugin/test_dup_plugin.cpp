// Registers a type name that test_good already registered.
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/qp_solver.hpp"

MRQP_PLUGIN("test_dup") {
  registrar.addSolver({"test-echo", "Duplicate of test_good's type", {}},
                      [](const mrqp::ConfigNode&) { return std::unique_ptr<mrqp::QpSolver>(); });
}

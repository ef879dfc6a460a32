// Registers one type, then throws a standard exception from its registration.
#include <stdexcept>

#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/qp_solver.hpp"

MRQP_PLUGIN("test_throw") {
  registrar.addSolver({"test-half-registered", "Registered before the throw", {}},
                      [](const mrqp::ConfigNode&) { return std::unique_ptr<mrqp::QpSolver>(); });
  throw std::runtime_error("cannot find my calibration file");
}

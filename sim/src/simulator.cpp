#include "mrqp/sim/simulator.hpp"

#include <fmt/format.h>

#include "mrqp/error.hpp"

namespace mrqp {

std::unique_ptr<Simulator> makeSimulator(const std::string& backend, const SimOptions& options) {
  if (backend == "bullet") return makeBulletSimulator(options);
  if (backend == "ode") return makeOdeSimulator(options);
  throw ConfigError(fmt::format("unknown simulator backend '{}' (known: bullet, ode)", backend));
}

}  // namespace mrqp

#include "mrqp/sim/simulator.hpp"

#include <fmt/format.h>

#include <cmath>

#include "mrqp/error.hpp"

namespace mrqp {

// Both backends call these before they touch their engine, so that one bad option gives one
// error type and one message whichever backend a scenario picks.

void checkSimOptions(const SimOptions& options) {
  if (!(options.timeStep > 0) || !std::isfinite(options.timeStep))
    throw ConfigError(
        fmt::format("simulator options: timeStep must be a positive number of "
                    "seconds (got {})",
                    options.timeStep));
  if (!(options.groundFriction >= 0))
    throw ConfigError(fmt::format("simulator options: groundFriction must be >= 0 (got {})",
                                  options.groundFriction));
  if (!(options.contactPatchRadius >= 0))
    throw ConfigError(fmt::format("simulator options: contactPatchRadius must be >= 0 m (got {})",
                                  options.contactPatchRadius));
}

void checkSimEntity(const std::string& name, const Model* model, const Eigen::VectorXd& q0,
                    const Eigen::VectorXd& v0, const SimEntityOptions& options) {
  if (!model) throw ConfigError(fmt::format("simulator: entity '{}' has no model", name));
  if (q0.size() != model->nq())
    throw ConfigError(
        fmt::format("simulator: entity '{}': q0 has size {}, the model '{}' needs "
                    "nq = {}",
                    name, q0.size(), model->name(), model->nq()));
  if (v0.size() != 0 && v0.size() != model->nv())
    throw ConfigError(
        fmt::format("simulator: entity '{}': v0 has size {}, the model '{}' needs "
                    "nv = {} (or 0: at rest)",
                    name, v0.size(), model->name(), model->nv()));
  const Eigen::Index joints = model->nv() - model->firstActuatedDof();
  auto checkSize = [&](const Eigen::VectorXd& x, const char* field) {
    if (x.size() != 0 && x.size() != joints)
      throw ConfigError(
          fmt::format("simulator: entity '{}': {} has size {}, expected 0 or {} "
                      "(one per joint)",
                      name, field, x.size(), joints));
  };
  checkSize(options.kp, "kp");
  checkSize(options.kd, "kd");
  checkSize(options.springStiffness, "springStiffness");
  checkSize(options.springDamping, "springDamping");
  checkSize(options.springRest, "springRest");
  if (!(options.friction >= 0))
    throw ConfigError(fmt::format("simulator: entity '{}': friction must be >= 0 (got {})", name,
                                  options.friction));
}

void checkPairFriction(int entityA, int entityB, double mu) {
  if (!(mu >= 0))
    throw ConfigError(
        fmt::format("simulator: friction between entities {} and {} must be >= 0 "
                    "(got {})",
                    entityA, entityB, mu));
}

std::unique_ptr<Simulator> makeSimulator(const std::string& backend, const SimOptions& options) {
  if (backend == "bullet") return makeBulletSimulator(options);
  if (backend == "ode") return makeOdeSimulator(options);
  throw ConfigError(fmt::format("unknown simulator backend '{}' (known: bullet, ode)", backend));
}

}  // namespace mrqp

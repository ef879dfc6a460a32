#pragma once
/// @file
/// What task and constraint factories get besides their YAML: the world they act on.

#include <string>

#include "mrqp/config/config.hpp"
#include "mrqp/control/controller.hpp"
#include "mrqp/control/world.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/task.hpp"

namespace mrqp {

/// Handed to task and constraint factories.
struct ControlContext {
  World* world = nullptr;
  ControllerOptions options;
};

/// Reads an entity name at `key` and returns its index; a ConfigError at that key lists the
/// known entities when it is unknown.
int configEntity(const ConfigNode& node, const World& world, std::string_view key = "entity");
/// Reads a frame (link or surface) name of entity `entity` at `key`; ConfigError listing the
/// known frames when unknown.
int configFrame(const ConfigNode& node, const World& world, int entity,
                std::string_view key = "frame");
/// Reads a surface name of `entity` at `key`; ConfigError listing the surfaces when unknown.
int configSurface(const ConfigNode& node, const World& world, int entity,
                  std::string_view key = "surface");
/// Reads `name` (default: the type name) of a task or constraint.
std::string configName(const ConfigNode& node, const std::string& typeName);
/// Reads an optional list of `fallback.size()` non-negative numbers at `key` (per-axis
/// weights, half-extents); a ConfigError at that key says "expected <expected>" otherwise.
Eigen::VectorXd configNonNegativeVector(const ConfigNode& node, std::string_view key,
                                        const Eigen::VectorXd& fallback, std::string_view expected);
/// Reads the parameters every task has (`weight`, `stiffness`, both non-negative) into it.
void configureTask(const ConfigNode& node, Task& task, double defaultWeight,
                   double defaultStiffness);
/// ParamInfo of the parameters every task has, for TypeInfo lists.
std::vector<ParamInfo> commonTaskParams(double defaultWeight, double defaultStiffness);

}  // namespace mrqp

#pragma once
/// @file
/// What task and constraint factories get besides their YAML: the world they act on.

#include <string>

#include "mrqp/config/config.hpp"
#include "mrqp/config/schema.hpp"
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
/// Declares the keys every task has (`name`, `weight`, `stiffness`; members of the same
/// names in C) first in a task's binding; their defaults are C's.
template <class C>
Binding<C>& taskFields(Binding<C>& b) {
  return b.field("name", &C::name, {.doc = "unique name of this task in the controller"})
      .field("weight", &C::weight, {.doc = "weight of the task in the cost", .min = 0.0})
      .field("stiffness", &C::stiffness,
             {.doc = "kappa of eq. (7); damping is 2 sqrt(kappa)", .unit = "1/s^2", .min = 0.0});
}

}  // namespace mrqp

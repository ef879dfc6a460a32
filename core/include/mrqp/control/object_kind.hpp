#pragma once
/// @file
/// Kinds of scenario objects (box, bag, door, table, urdf, and any a plugin adds): a kind is
/// a factory from its YAML section to a model, the entity kind and its joint springs. The
/// scenario loader reads the keys every object has (kind, position, rpy, yaw, on,
/// friction, what the controller believes of its inertia) and places the model; the kind's schema
/// declares only its own keys.

#include <memory>
#include <string>
#include <vector>

#include "mrqp/control/entity.hpp"
#include "mrqp/model/model.hpp"

namespace mrqp {

/// What an object kind builds.
struct ObjectDefinition {
  /// The model in its own frame: a floating-base object is put where the scenario says by
  /// its configuration, a fixed-base one (door, table) is placed by the loader.
  std::shared_ptr<const Model> model;
  EntityKind kind = EntityKind::Object;  ///< Object, Articulated or Environment.
  std::vector<JointSpring> springs;      ///< Springs on an articulated object's joints.
};

/// What an object kind's factory gets besides its YAML section.
struct ObjectContext {
  std::string name;  ///< The object's name in the scenario (its model is named after it).
};

/// The keys every object section has, read by the scenario loader and hidden from the
/// kind's factory: kind, position, rpy, yaw, on, friction, controller_mass, controller_com.
const std::vector<std::string>& commonObjectKeys();

}  // namespace mrqp

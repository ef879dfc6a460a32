#include "mrqp/control/context.hpp"

#include <fmt/format.h>

namespace mrqp {
namespace {

std::string list(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size() && i < 60; ++i) out += (i ? ", " : "") + v[i];
  if (v.size() > 60) out += ", ...";
  return out.empty() ? "none" : out;
}

}  // namespace

int configEntity(const ConfigNode& node, const World& world, std::string_view key) {
  const ConfigNode n = node.required(key);
  const std::string name = n.as<std::string>();
  if (auto i = world.findEntity(name)) return *i;
  std::vector<std::string> names;
  for (int i = 0; i < world.numEntities(); ++i) names.push_back(world.entity(i).name());
  n.fail(fmt::format("unknown entity '{}' (entities: {})", name, list(names)));
}

int configFrame(const ConfigNode& node, const World& world, int entity, std::string_view key) {
  const ConfigNode n = node.required(key);
  const std::string name = n.as<std::string>();
  const Model& m = world.entity(entity).model();
  if (auto f = m.findFrame(name)) return *f;
  std::vector<std::string> names;
  for (const Frame& f : m.frames()) names.push_back(f.name);
  n.fail(fmt::format("entity '{}' has no link or surface '{}' (known: {})",
                     world.entity(entity).name(), name, list(names)));
}

int configSurface(const ConfigNode& node, const World& world, int entity, std::string_view key) {
  const ConfigNode n = node.required(key);
  const std::string name = n.as<std::string>();
  const Model& m = world.entity(entity).model();
  if (auto s = m.findSurface(name)) return *s;
  std::vector<std::string> names;
  for (const Surface& s : m.surfaces()) names.push_back(s.name);
  n.fail(fmt::format("entity '{}' has no surface '{}' (surfaces: {})", world.entity(entity).name(),
                     name, list(names)));
}

}  // namespace mrqp

// kind: urdf — any object from a URDF file: free-floating (a box of your own), or fixed to the
// world (an articulated cabinet, a static shelf).

#include <fmt/format.h>

#include "mrqp/error.hpp"
#include "mrqp/model/urdf.hpp"
#include "object_fields.hpp"

namespace {

struct UrdfConfig {
  std::string urdf, surfaces;
  std::vector<std::string> packagePaths;
  bool floating = true;
};

const mrqp::Binding<UrdfConfig>& binding() {
  using U = UrdfConfig;
  static const mrqp::Binding<U> b = std::move(
      mrqp::Binding<U>("urdf", "an object from a URDF file")
          .field(
              "urdf", &U::urdf,
              {.doc = "the URDF, relative to this YAML file", .required = true, .format = "path"})
          .field("surfaces", &U::surfaces, {.doc = "its contact surfaces (YAML)", .format = "path"})
          .field("package_paths", &U::packagePaths,
                 {.doc = "folders package:// URIs are found in", .format = "path"})
          .choice(
              "base", &U::floating, {{"floating", true}, {"fixed", false}},
              {.doc = "free-floating, or fixed where `position` puts it (static if no joints)"}));
  return b;
}

mrqp::ObjectDefinition make(const UrdfConfig& c, const mrqp::ConfigNode& n,
                            const mrqp::ObjectContext&) {
  mrqp::UrdfOptions opt;
  for (const std::string& p : c.packagePaths) opt.packagePaths.push_back(n.resolvePath(p));
  opt.base = c.floating ? mrqp::BaseKind::Floating : mrqp::BaseKind::Fixed;
  if (!c.surfaces.empty()) opt.surfacesFile = n.resolvePath(c.surfaces);
  auto model = std::make_shared<const mrqp::Model>(mrqp::loadUrdf(n.resolvePath(c.urdf), opt));
  const mrqp::EntityKind kind = c.floating        ? mrqp::EntityKind::Object
                                : model->nv() > 0 ? mrqp::EntityKind::Articulated
                                                  : mrqp::EntityKind::Environment;
  return {model, kind, {}};
}

}  // namespace

MRQP_PLUGIN("object_urdf") {
  mrqp::objects::registerObjectKind(registrar, binding(), make);
}

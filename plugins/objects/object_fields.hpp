#pragma once
// What the project's object kinds share: the `color` key, and registering a kind.

#include <memory>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/object_kind.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace mrqp::objects {

/// Declares `color` ([r, g, b] or [r, g, b, a] in 0..1) for the Vector4d member `rgba` of C.
template <class C>
Binding<C>& colorField(Binding<C>& b) {
  SchemaField f = anyField("color", {.doc = "[r, g, b] or [r, g, b, a]", .min = 0.0, .max = 1.0});
  f.kind = ValueKind::Vector;
  f.defaultValue = defaultText(Eigen::VectorXd(C{}.rgba));
  return b.custom(std::move(f), [](const ConfigNode& n, C& c) {
    const std::vector<double> v = n.as<std::vector<double>>();
    if (v.size() != 3 && v.size() != 4) n.fail("expected [r, g, b] or [r, g, b, a] in 0..1");
    c.rgba = Eigen::Vector4d(v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0);
  });
}

/// Registers object kind `name` built by `make(config, node, context)` from the C read by
/// `binding`.
template <class C, class Make>
void registerObjectKind(PluginRegistrar& registrar, const Binding<C>& binding, Make make) {
  registrar.addObjectKind({binding.schema()->name(), binding.schema()->doc(), binding.schema()},
                          [&binding, make](const ConfigNode& n, const ObjectContext& ctx) {
                            return make(binding.load(n), n, ctx);
                          });
}

}  // namespace mrqp::objects

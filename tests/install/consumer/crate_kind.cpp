// An object kind built outside the mrqp tree: `kind: consumer_crate`, a cube of side `side`.
// The scenario loader reads the keys every object has (position, on, friction...) and places
// it; this plugin declares and reads its own.
#include <mrqp/config/schema.hpp>
#include <mrqp/control/object_kind.hpp>
#include <mrqp/model/objects.hpp>
#include <mrqp/plugin/plugin.hpp>

namespace {

struct CrateConfig {
  double side = 0.2, mass = 1.0;
};

const mrqp::Binding<CrateConfig>& binding() {
  static const mrqp::Binding<CrateConfig> b =
      std::move(mrqp::Binding<CrateConfig>("consumer_crate", "A cube (an out-of-tree object kind)")
                    .field("side", &CrateConfig::side,
                           {.doc = "side length", .unit = "m", .min = 0.0, .exclusiveMin = true})
                    .field("mass", &CrateConfig::mass,
                           {.doc = "its mass", .unit = "kg", .min = 0.0, .exclusiveMin = true}));
  return b;
}

}  // namespace

MRQP_PLUGIN("consumer_crate_kind") {
  registrar.addObjectKind({"consumer_crate", binding().schema()->doc(), binding().schema()},
                          [](const mrqp::ConfigNode& n, const mrqp::ObjectContext& ctx) {
                            const CrateConfig c = binding().load(n);
                            mrqp::BoxParams p;
                            p.size = Eigen::Vector3d::Constant(c.side);
                            p.mass = c.mass;
                            p.rgba = Eigen::Vector4d(0.3, 0.6, 0.3, 1.0);
                            return mrqp::ObjectDefinition{
                                std::make_shared<const mrqp::Model>(mrqp::makeBox(ctx.name, p)),
                                mrqp::EntityKind::Object,
                                {}};
                          });
}

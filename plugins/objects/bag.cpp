// kind: bag — a free-floating bag with a rigid handle bar on top (model/objects.hpp: makeBag).

#include "mrqp/model/objects.hpp"
#include "object_fields.hpp"

namespace {

using mrqp::BagParams;

const mrqp::Binding<BagParams>& binding() {
  static const mrqp::Binding<BagParams> b = [] {
    mrqp::Binding<BagParams> s("bag", "a free-floating bag with a handle bar on top");
    s.field("size", &BagParams::size,
            {.doc = "body [x y z]", .unit = "m", .min = 0.0, .exclusiveMin = true})
        .field("mass", &BagParams::mass,
               {.doc = "its mass", .unit = "kg", .min = 0.0, .exclusiveMin = true})
        .field("handle_height", &BagParams::handleHeight,
               {.doc = "handle bar above the body's top",
                .unit = "m",
                .min = 0.0,
                .exclusiveMin = true});
    return mrqp::objects::colorField(s);
  }();
  return b;
}

mrqp::ObjectDefinition make(const BagParams& p, const mrqp::ConfigNode&,
                            const mrqp::ObjectContext& ctx) {
  return {std::make_shared<const mrqp::Model>(mrqp::makeBag(ctx.name, p)),
          mrqp::EntityKind::Object,
          {}};
}

}  // namespace

MRQP_PLUGIN("object_bag") {
  mrqp::objects::registerObjectKind(registrar, binding(), make);
}

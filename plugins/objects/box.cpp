// kind: box — a free-floating box of uniform density, grasped by its Left and Right faces
// (model/objects.hpp: makeBox).

#include <cmath>

#include "mrqp/model/objects.hpp"
#include "object_fields.hpp"

namespace {

using mrqp::BoxParams;

const mrqp::Binding<BoxParams>& binding() {
  static const mrqp::Binding<BoxParams> b = [] {
    mrqp::Binding<BoxParams> s("box", "a free-floating box of uniform density");
    s.field("size", &BoxParams::size,
            {.doc = "full side lengths [x y z]",
             .unit = "m",
             .min = 0.0,
             .exclusiveMin = true,
             .expected = "three positive lengths (m)"})
        .field("mass", &BoxParams::mass,
               {.doc = "its mass", .unit = "kg", .min = 0.0, .exclusiveMin = true})
        .field("grip_offset", &BoxParams::gripOffset,
               {.doc = "[x, z] offset of Left and Right from their faces' centres (shrunk to fit)",
                .unit = "m"})
        .field(
            "com_offset", &BoxParams::comOffset,
            {.doc = "its centre of mass from its centre (a box loaded off-centre)", .unit = "m"});
    return mrqp::objects::colorField(s);
  }();
  return b;
}

mrqp::ObjectDefinition make(const BoxParams& p, const mrqp::ConfigNode& n,
                            const mrqp::ObjectContext& ctx) {
  if (2 * std::abs(p.gripOffset.x()) >= p.size.x() || 2 * std::abs(p.gripOffset.y()) >= p.size.z())
    n["grip_offset"].fail("expected [x, z] offsets (m) within the box's side faces");
  for (int i = 0; i < 3; ++i)
    if (2 * std::abs(p.comOffset[i]) >= p.size[i])
      n["com_offset"].fail("expected a centre of mass inside the box (each |offset| < size / 2)");
  return {std::make_shared<const mrqp::Model>(mrqp::makeBox(ctx.name, p)),
          mrqp::EntityKind::Object,
          {}};
}

}  // namespace

MRQP_PLUGIN("object_box") {
  mrqp::objects::registerObjectKind(registrar, binding(), make);
}

// kind: table — a static table, its origin on the floor under the top's centre
// (model/objects.hpp: makeTable).

#include "mrqp/model/objects.hpp"
#include "object_fields.hpp"

namespace {

using mrqp::TableParams;

const mrqp::Binding<TableParams>& binding() {
  static const mrqp::Binding<TableParams> b = [] {
    mrqp::Binding<TableParams> s("table", "a static table (part of the environment)");
    s.field("height", &TableParams::height,
            {.doc = "height of the top surface", .unit = "m", .min = 0.0, .exclusiveMin = true})
        .field("top", &TableParams::topSize,
               {.doc = "top size along x, y", .unit = "m", .min = 0.0, .exclusiveMin = true})
        .field("thickness", &TableParams::thickness,
               {.doc = "top thickness", .unit = "m", .min = 0.0, .exclusiveMin = true});
    return mrqp::objects::colorField(s);
  }();
  return b;
}

mrqp::ObjectDefinition make(const TableParams& p, const mrqp::ConfigNode&,
                            const mrqp::ObjectContext& ctx) {
  return {std::make_shared<const mrqp::Model>(mrqp::makeTable(ctx.name, p)),
          mrqp::EntityKind::Environment,
          {}};
}

}  // namespace

MRQP_PLUGIN("object_table") {
  mrqp::objects::registerObjectKind(registrar, binding(), make);
}

// kind: door — a fixed frame with a leaf on a vertical hinge, optionally sprung
// (tau = -stiffness (q - rest) - damping qdot), and a handle bar (model/objects.hpp: makeDoor).

#include "mrqp/model/objects.hpp"
#include "object_fields.hpp"

namespace {

struct DoorConfig : mrqp::DoorParams {
  double stiffness = 0;  ///< Hinge spring (N m/rad).
  double damping = 1;    ///< Hinge damping (N m s/rad).
  double rest = 0;       ///< Angle the spring pulls to (rad).
};

const mrqp::Binding<DoorConfig>& binding() {
  using D = DoorConfig;
  using P = mrqp::DoorParams;
  static const mrqp::Binding<D> b = [&] {
    mrqp::Binding<D> s("door", "a door: a leaf on a vertical hinge, sprung, with a handle bar");
    s.field("width", &P::width, mrqp::positive("leaf width", "m"))
        .field("height", &P::height, mrqp::positive("leaf height", "m"))
        .field("thickness", &P::thickness, mrqp::positive("leaf thickness", "m"))
        .field("mass", &P::mass, mrqp::positive("leaf mass", "kg"))
        .field("handle_height", &P::handleHeight, mrqp::positive("handle above the floor", "m"))
        .field("handle_inset", &P::handleInset,
               mrqp::positive("handle from the leaf's free edge", "m"))
        .choice("hinge", &P::hingeOnLeft, {{"left", true}, {"right", false}},
                {.doc = "the hinge's side, seen from -x"})
        .choice("handle_side", &P::gripFromFreeEdge, {{"hinge", false}, {"free_edge", true}},
                {.doc = "the bar's side its Handle surface is on, normal pointing that way"})
        .field("max_opening", &P::maxOpening, mrqp::positive("hinge range [0, max_opening]", "rad"))
        .field("stiffness", &D::stiffness, {.doc = "hinge spring", .unit = "N m/rad", .min = 0.0})
        .field("damping", &D::damping, {.doc = "hinge damping", .unit = "N m s/rad", .min = 0.0})
        .field("rest", &D::rest,
               {.doc = "angle the spring pulls to, and the initial angle", .unit = "rad"});
    return mrqp::objects::colorField(s);
  }();
  return b;
}

mrqp::ObjectDefinition make(const DoorConfig& c, const mrqp::ConfigNode&,
                            const mrqp::ObjectContext& ctx) {
  return {std::make_shared<const mrqp::Model>(mrqp::makeDoor(ctx.name, c)),
          mrqp::EntityKind::Articulated,
          {{0, c.stiffness, c.damping, c.rest}}};
}

}  // namespace

MRQP_PLUGIN("object_door") {
  mrqp::objects::registerObjectKind(registrar, binding(), make);
}

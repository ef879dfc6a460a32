// contact: no slip between the two surfaces of every contact in the QP — their points move
// together, J_A qdd_A + Jdot_A v_A = J_B qdd_B + Jdot_B v_B, with a stabilizing term that
// damps the relative velocity and corrects the drift from the pose latched at contact.

#include <fmt/format.h>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/constraint.hpp"

namespace mrqp {
namespace {

struct ContactConfig {
  std::string name = "contact";
  double damping = 20, stiffness = 100;
};

const Binding<ContactConfig>& binding() {
  using C = ContactConfig;
  static const Binding<C> b = std::move(
      Binding<C>("contact",
                 "No-slip contact between the surfaces of every contact (robot, objects, "
                 "environment)")
          .field("name", &C::name, {.doc = "unique name in the controller"})
          .field(
              "damping", &C::damping,
              {.doc = "gain on the relative velocity of the surfaces", .unit = "1/s", .min = 0.0})
          .field("stiffness", &C::stiffness,
                 {.doc = "gain on the drift from the pose latched at contact",
                  .unit = "1/s^2",
                  .min = 0.0}));
  return b;
}

class ContactConstraint final : public Constraint {
 public:
  ContactConstraint(const ContactConfig& cfg, const ControlContext& ctx)
      : Constraint(cfg.name), world_(*ctx.world) {
    stiffness_ = cfg.stiffness;
    damping_ = cfg.damping;
  }

  std::string typeName() const override { return "contact"; }

  void layoutChanged(const VariableLayout& layout) override {
    sets_.clear();
    parts_.clear();
    static const char* axes[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
    for (const VariableBlock& f : layout.blocks()) {
      if (f.kind != VariableBlock::Kind::ContactForce) continue;
      const Contact& c = world_.contact(f.owner);
      auto a = layout.accelerationBlock(c.entityA);
      auto b = layout.accelerationBlock(c.entityB);
      // A grip on an object the QP leaves out has forces but no motion to agree with.
      if ((!a && !b) || world_.contactOneSided(f.owner)) continue;
      ConstraintRows set;
      set.reset(ConstraintRows::Type::Equality, 6);
      Part part{f.owner, a ? set.addBlock(layout, *a) : -1, b ? set.addBlock(layout, *b) : -1};
      for (int r = 0; r < 6; ++r)
        set.rowNames()[static_cast<std::size_t>(r)] =
            fmt::format("{}[{}] {}", name(), c.name, axes[r]);
      sets_.push_back(std::move(set));
      parts_.push_back(part);
    }
  }

  void update() override {
    for (std::size_t s = 0; s < sets_.size(); ++s) {
      const Part& p = parts_[s];
      ConstraintRows& set = sets_[s];
      const ContactKinematics& k = world_.contactKinematics(p.contact);
      if (p.slotA >= 0) set.coefficients(p.slotA) = k.JA;
      if (p.slotB >= 0) set.coefficients(p.slotB) = -k.JB;
      set.lower() =
          -(k.biasA - k.biasB) - damping_ * (k.velocityA - k.velocityB) - stiffness_ * k.drift;
    }
  }

 private:
  struct Part {
    int contact, slotA, slotB;
  };
  const World& world_;
  double stiffness_, damping_;
  std::vector<Part> parts_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("constraint_contact") {
  registrar.addConstraint({"contact", mrqp::binding().schema()->doc(), mrqp::binding().schema()},
                          [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                            return std::make_unique<mrqp::ContactConstraint>(
                                mrqp::binding().load(c), ctx);
                          });
}

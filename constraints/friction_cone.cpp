// friction_cone: linearized Coulomb cones, 4 generators per contact point with the
// contact's friction coefficient; the generator weights are non-negative, and optionally
// the total normal force of a contact is at least a minimum. Grasp contacts have 6 axis
// generators per point instead (any force direction): their weights are non-negative too.

#include <fmt/format.h>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/constraint.hpp"

namespace mrqp {
namespace {

struct FrictionConeConfig {
  std::string name = "friction_cone";
  double minNormalForce = 0;
};

const Binding<FrictionConeConfig>& binding() {
  using C = FrictionConeConfig;
  static const Binding<C> b = std::move(
      Binding<C>("friction_cone",
                 "Linearized friction cones (4 generators per point, non-negative weights)")
          .field("name", &C::name, {.doc = "unique name in the controller"})
          .field("min_normal_force", &C::minNormalForce,
                 {.doc = "least total normal force of every contact; a contact's own value wins "
                         "when larger",
                  .unit = "N",
                  .min = 0.0}));
  return b;
}

class FrictionConeConstraint final : public Constraint {
 public:
  FrictionConeConstraint(const FrictionConeConfig& cfg, const ControlContext& ctx)
      : Constraint(cfg.name), world_(*ctx.world) {
    minNormal_ = cfg.minNormalForce;
  }

  std::string typeName() const override { return "friction_cone"; }

  void layoutChanged(const VariableLayout& layout) override {
    sets_.clear();
    normalRows_.clear();
    for (int bi = 0; bi < static_cast<int>(layout.blocks().size()); ++bi) {
      const VariableBlock& f = layout.block(bi);
      if (f.kind != VariableBlock::Kind::ContactForce) continue;
      const Contact& c = world_.contact(f.owner);
      ConstraintRows bounds;
      bounds.reset(ConstraintRows::Type::Bounds, f.size, bi);
      bounds.lower().setZero();
      for (int k = 0; k < f.size; ++k)
        bounds.rowNames()[static_cast<std::size_t>(k)] =
            fmt::format("{}[{}] p{}.g{} >= 0", name(), c.name, k / c.generatorsPerPoint(),
                        k % c.generatorsPerPoint());
      sets_.push_back(std::move(bounds));
      const double fmin = std::max(minNormal_, c.minNormalForce);
      // A grasp may pull: no minimum push there.
      if (fmin > 0 && c.kind == ContactKind::Unilateral) {
        ConstraintRows row;
        row.reset(ConstraintRows::Type::Inequality, 1);
        row.addBlock(layout, bi);
        row.lower()[0] = fmin;
        row.rowNames()[0] = fmt::format("{}[{}] normal force >= {} N", name(), c.name, fmin);
        normalRows_.push_back({static_cast<int>(sets_.size()), f.owner});
        sets_.push_back(std::move(row));
      }
    }
  }

  void update() override {
    for (const auto& [set, contact] : normalRows_) {
      const ContactKinematics& k = world_.contactKinematics(contact);
      const Eigen::Vector3d n = -k.frameA.rotation().col(2);
      sets_[static_cast<std::size_t>(set)].coefficients(0).row(0).noalias() =
          n.transpose() * k.generators;
    }
  }

 private:
  const World& world_;
  double minNormal_;
  std::vector<std::pair<int, int>> normalRows_;  // (row set, contact)
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("constraint_friction_cone") {
  registrar.addConstraint(
      {"friction_cone", mrqp::binding().schema()->doc(), mrqp::binding().schema()},
      [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
        return std::make_unique<mrqp::FrictionConeConstraint>(mrqp::binding().load(c), ctx);
      });
}

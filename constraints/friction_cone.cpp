// friction_cone: linearized Coulomb cones, 4 generators per contact point with the
// contact's friction coefficient; the generator weights are non-negative (and bounded above
// while a contact's load is ramped in or out), and optionally the total normal force of a
// contact is at least a minimum. Grasp contacts have 6 axis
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
    boundRows_.clear();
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
      boundRows_.push_back({static_cast<int>(sets_.size()), f.owner});
      sets_.push_back(std::move(bounds));
      // A grasp may pull: no minimum push there. A least force being ramped in has its row
      // from the start of the ramp (its bound grows every tick).
      const bool least = minNormal_ > 0 || c.minNormalForce > 0 ||
                         (c.minForceRamp.active && c.minForceRamp.to > 0);
      if (least && c.kind == ContactKind::Unilateral) {
        ConstraintRows row;
        row.reset(ConstraintRows::Type::Inequality, 1);
        row.addBlock(layout, bi);
        const double fmin =
            std::max(minNormal_, c.minForceRamp.active ? c.minForceRamp.to : c.minNormalForce);
        row.rowNames()[0] = fmt::format("{}[{}] normal force >= {} N", name(), c.name, fmin);
        normalRows_.push_back({static_cast<int>(sets_.size()), f.owner});
        sets_.push_back(std::move(row));
      }
    }
  }

  void update() override {
    // Generator weights are bounded above only while a contact's load is ramped.
    for (const auto& [set, contact] : boundRows_)
      sets_[static_cast<std::size_t>(set)].upper().setConstant(
          world_.contact(contact).maxGeneratorWeight);
    for (const auto& [set, contact] : normalRows_) {
      const ContactKinematics& k = world_.contactKinematics(contact);
      const Eigen::Vector3d n = -k.frameA.rotation().col(2);
      ConstraintRows& row = sets_[static_cast<std::size_t>(set)];
      row.coefficients(0).row(0).noalias() = n.transpose() * k.generators;
      row.lower()[0] = std::max(minNormal_, world_.contact(contact).minNormalForce);
    }
  }

 private:
  const World& world_;
  double minNormal_;
  std::vector<std::pair<int, int>> normalRows_, boundRows_;  // (row set, contact)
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

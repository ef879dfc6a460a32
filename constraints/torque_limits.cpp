// torque_limits: the actuated rows of every entity's equation of motion, with the torques
// they imply bounded: −τmax ≤ M qdd + N − Σ ±Jᵀ G λ ≤ τmax (torques are not variables).

#include <fmt/format.h>

#include <map>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/control/equation_of_motion_rows.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/constraint.hpp"

namespace mrqp {
namespace {

struct TorqueLimitsConfig {
  std::string name = "torque_limits";
  double scale = 1.0;
  std::map<std::string, double> limits;  // joint -> limit, overriding the model's
};

const Binding<TorqueLimitsConfig>& binding() {
  using C = TorqueLimitsConfig;
  static const Binding<C> b = std::move(
      Binding<C>("torque_limits",
                 "Joint torques implied by the accelerations and forces within the effort limits")
          .field("name", &C::name, {.doc = "unique name in the controller"})
          .field("scale", &C::scale,
                 {.doc = "fraction of the model's effort limits", .min = 0.0, .exclusiveMin = true})
          .field("limits", &C::limits,
                 {.doc = "joint name -> limit, overriding the model",
                  .unit = "N m",
                  .min = 0.0,
                  .exclusiveMin = true,
                  .expected = "a positive torque limit (N m)"}));
  return b;
}

class TorqueLimitsConstraint final : public Constraint {
 public:
  TorqueLimitsConstraint(const TorqueLimitsConfig& cfg, const ControlContext& ctx)
      : Constraint(cfg.name), world_(*ctx.world) {
    scale_ = cfg.scale;
    for (const auto& [joint, v] : cfg.limits) overrides_[joint] = v;
  }

  std::string typeName() const override { return "torque_limits"; }

  void layoutChanged(const VariableLayout& layout) override {
    sets_.clear();
    parts_.clear();
    for (int entity : EquationOfMotionRows::entitiesOf(layout)) {
      const Entity& e = world_.entity(entity);
      if (e.actuatedDofs().empty()) continue;
      ConstraintRows set;
      Part part{EquationOfMotionRows(world_, layout, entity, e.actuatedDofs(),
                                     ConstraintRows::Type::Inequality, set),
                Eigen::VectorXd()};
      const std::vector<int>& dofs = part.rows.dofs();
      part.limit.resize(static_cast<Eigen::Index>(dofs.size()));
      for (std::size_t r = 0; r < dofs.size(); ++r) {
        const std::string& joint = e.model().dofName(dofs[r]);
        set.rowNames()[r] = fmt::format("{}[{}/{}]", name(), e.name(), joint);
        auto it = overrides_.find(joint);
        part.limit[static_cast<Eigen::Index>(r)] =
            it != overrides_.end() ? it->second : scale_ * e.model().effortLimit()[dofs[r]];
      }
      sets_.push_back(std::move(set));
      parts_.push_back(std::move(part));
    }
    for (const auto& [joint, v] : overrides_) {
      bool found = false;
      for (const Part& p : parts_)
        for (int k : p.rows.dofs())
          found = found || world_.entity(p.rows.entity()).model().dofName(k) == joint;
      if (!found)
        throw Error(
            fmt::format("constraint '{}': limits names joint '{}', which no actuated entity has",
                        name(), joint));
    }
  }

  void update() override {
    for (std::size_t s = 0; s < sets_.size(); ++s) {
      const Part& part = parts_[s];
      ConstraintRows& set = sets_[s];
      part.rows.fillCoefficients(world_, set);
      const Eigen::VectorXd& N = world_.entity(part.rows.entity()).data().nonLinearEffects();
      const std::vector<int>& dofs = part.rows.dofs();
      for (std::size_t r = 0; r < dofs.size(); ++r) {
        const auto ri = static_cast<Eigen::Index>(r);
        set.lower()[ri] = -part.limit[ri] - N[dofs[r]];
        set.upper()[ri] = part.limit[ri] - N[dofs[r]];
      }
    }
  }

 private:
  struct Part {
    EquationOfMotionRows rows;
    Eigen::VectorXd limit;  // per row (N m)
  };
  const World& world_;
  double scale_ = 1.0;
  std::map<std::string, double> overrides_;
  std::vector<Part> parts_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("constraint_torque_limits") {
  registrar.addConstraint(
      {"torque_limits", mrqp::binding().schema()->doc(), mrqp::binding().schema()},
      [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
        return std::make_unique<mrqp::TorqueLimitsConstraint>(mrqp::binding().load(c), ctx);
      });
}

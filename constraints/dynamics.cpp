// dynamics: the equation of motion of every entity in the QP, M qdd + N = Σ ±Jᵀ G λ + Sᵀ τ,
// on its unactuated rows (floating base, passive joints with springs and dampers, free
// objects): there τ is known, so the row is an equality. Actuated rows are the
// torque_limits constraint's.

#include <fmt/format.h>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/control/equation_of_motion_rows.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/constraint.hpp"

namespace mrqp {
namespace {

struct DynamicsConfig {
  std::string name = "dynamics";
};

const Binding<DynamicsConfig>& binding() {
  static const Binding<DynamicsConfig> b = std::move(
      Binding<DynamicsConfig>(
          "dynamics",
          "Equations of motion of every entity on its unactuated rows (base, passive joints, "
          "objects)")
          .field("name", &DynamicsConfig::name, {.doc = "unique name in the controller"}));
  return b;
}

class DynamicsConstraint final : public Constraint {
 public:
  DynamicsConstraint(const DynamicsConfig& cfg, const ControlContext& ctx)
      : Constraint(cfg.name), world_(*ctx.world) {}

  std::string typeName() const override { return "dynamics"; }

  void layoutChanged(const VariableLayout& layout) override {
    sets_.clear();
    parts_.clear();
    for (int entity : EquationOfMotionRows::entitiesOf(layout)) {
      const Entity& e = world_.entity(entity);
      std::vector<int> rows;
      for (int k = 0; k < e.nv(); ++k)
        if (!e.isActuated(k)) rows.push_back(k);
      if (rows.empty()) continue;
      ConstraintRows set;
      Part part{EquationOfMotionRows(world_, layout, entity, std::move(rows),
                                     ConstraintRows::Type::Equality, set),
                Eigen::VectorXd::Zero(e.nv())};
      const std::vector<int>& dofs = part.rows.dofs();
      for (std::size_t r = 0; r < dofs.size(); ++r)
        set.rowNames()[r] = fmt::format("{}[{}] {}", name(), e.name(), e.model().dofName(dofs[r]));
      sets_.push_back(std::move(set));
      parts_.push_back(std::move(part));
    }
  }

  void update() override {
    for (std::size_t s = 0; s < sets_.size(); ++s) {
      Part& part = parts_[s];
      ConstraintRows& set = sets_[s];
      part.rows.fillCoefficients(world_, set);
      // τ is known on these rows (zero, or the passive springs and dampers): an equality.
      const Entity& e = world_.entity(part.rows.entity());
      const Eigen::VectorXd& N = e.data().nonLinearEffects();
      e.passiveTorques(part.passive);
      const std::vector<int>& dofs = part.rows.dofs();
      for (std::size_t r = 0; r < dofs.size(); ++r)
        set.lower()[static_cast<Eigen::Index>(r)] = part.passive[dofs[r]] - N[dofs[r]];
    }
  }

 private:
  struct Part {
    EquationOfMotionRows rows;
    Eigen::VectorXd passive;  // preallocated: update() must not allocate
  };
  const World& world_;
  std::vector<Part> parts_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("constraint_dynamics") {
  registrar.addConstraint({"dynamics", mrqp::binding().schema()->doc(), mrqp::binding().schema()},
                          [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                            return std::make_unique<mrqp::DynamicsConstraint>(
                                mrqp::binding().load(c), ctx);
                          });
}

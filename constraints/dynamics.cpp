// dynamics: the equation of motion of every entity in the QP, M qdd + N = Σ ±Jᵀ G λ + Sᵀ τ,
// on its unactuated rows (floating base, passive joints with springs and dampers, free
// objects): there τ is known, so the row is an equality. Actuated rows are the
// torque_limits constraint's.

#include <fmt/format.h>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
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
    for (const VariableBlock& b : layout.blocks()) {
      if (b.kind != VariableBlock::Kind::Acceleration) continue;
      const Entity& e = world_.entity(b.owner);
      Part part;
      part.entity = b.owner;
      for (int k = 0; k < e.nv(); ++k)
        if (!e.isActuated(k)) part.rows.push_back(k);
      if (part.rows.empty()) continue;
      ConstraintRows set;
      set.reset(ConstraintRows::Type::Equality, static_cast<int>(part.rows.size()));
      set.addBlock(layout, layout.accelerationBlock(b.owner).value());
      for (const VariableBlock& f : layout.blocks()) {
        if (f.kind != VariableBlock::Kind::ContactForce) continue;
        const Contact& c = world_.contact(f.owner);
        if (c.entityA != b.owner && c.entityB != b.owner) continue;
        set.addBlock(layout, layout.forceBlock(f.owner).value());
        part.contacts.push_back({f.owner, c.entityA == b.owner});
      }
      for (std::size_t r = 0; r < part.rows.size(); ++r)
        set.rowNames()[r] =
            fmt::format("{}[{}] {}", name(), e.name(), e.model().dofName(part.rows[r]));
      part.passive.setZero(e.nv());
      sets_.push_back(std::move(set));
      parts_.push_back(std::move(part));
    }
  }

  void update() override {
    for (std::size_t s = 0; s < sets_.size(); ++s) {
      Part& part = parts_[s];
      ConstraintRows& set = sets_[s];
      const Entity& e = world_.entity(part.entity);
      const Eigen::MatrixXd& M = e.data().massMatrix();
      const Eigen::VectorXd& N = e.data().nonLinearEffects();
      e.passiveTorques(part.passive);
      Eigen::MatrixXd& C = set.coefficients(0);
      for (std::size_t r = 0; r < part.rows.size(); ++r) {
        const int k = part.rows[r];
        C.row(static_cast<Eigen::Index>(r)) = M.row(k);
        set.lower()[static_cast<Eigen::Index>(r)] = part.passive[k] - N[k];
      }
      for (std::size_t i = 0; i < part.contacts.size(); ++i) {
        const ContactKinematics& k = world_.contactKinematics(part.contacts[i].contact);
        const Eigen::MatrixXd& JtG = part.contacts[i].isA ? k.JAtG : k.JBtG;
        // A receives +Gλ, B the opposite (Newton's third law): moved to the left-hand side.
        const double sign = part.contacts[i].isA ? -1.0 : 1.0;
        Eigen::MatrixXd& Cf = set.coefficients(static_cast<int>(i) + 1);
        for (std::size_t r = 0; r < part.rows.size(); ++r)
          Cf.row(static_cast<Eigen::Index>(r)) = sign * JtG.row(part.rows[r]);
      }
    }
  }

 private:
  struct ContactRef {
    int contact;
    bool isA;
  };
  struct Part {
    int entity = -1;
    std::vector<int> rows;
    std::vector<ContactRef> contacts;
    Eigen::VectorXd passive;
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

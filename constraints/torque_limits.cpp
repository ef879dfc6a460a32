// torque_limits: the actuated rows of every entity's equation of motion, with the torques
// they imply bounded: −τmax ≤ M qdd + N − Σ ±Jᵀ G λ ≤ τmax (torques are not variables).

#include <fmt/format.h>

#include <map>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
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
    for (const VariableBlock& b : layout.blocks()) {
      if (b.kind != VariableBlock::Kind::Acceleration) continue;
      const Entity& e = world_.entity(b.owner);
      if (e.actuatedDofs().empty()) continue;
      Part part;
      part.entity = b.owner;
      part.rows = e.actuatedDofs();
      ConstraintRows set;
      set.reset(ConstraintRows::Type::Inequality, static_cast<int>(part.rows.size()));
      set.addBlock(layout, *layout.accelerationBlock(b.owner));
      for (const VariableBlock& f : layout.blocks()) {
        if (f.kind != VariableBlock::Kind::ContactForce) continue;
        const Contact& c = world_.contact(f.owner);
        if (c.entityA != b.owner && c.entityB != b.owner) continue;
        set.addBlock(layout, *layout.forceBlock(f.owner));
        part.contacts.push_back({f.owner, c.entityA == b.owner});
      }
      part.limit.resize(static_cast<Eigen::Index>(part.rows.size()));
      for (std::size_t r = 0; r < part.rows.size(); ++r) {
        const std::string& joint = e.model().dofName(part.rows[r]);
        set.rowNames()[r] = fmt::format("{}[{}/{}]", name(), e.name(), joint);
        auto it = overrides_.find(joint);
        part.limit[static_cast<Eigen::Index>(r)] =
            it != overrides_.end() ? it->second : scale_ * e.model().effortLimit()[part.rows[r]];
      }
      sets_.push_back(std::move(set));
      parts_.push_back(std::move(part));
    }
    for (const auto& [joint, v] : overrides_) {
      bool found = false;
      for (const Part& p : parts_)
        for (int k : p.rows) found = found || world_.entity(p.entity).model().dofName(k) == joint;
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
      const Entity& e = world_.entity(part.entity);
      const Eigen::MatrixXd& M = e.data().massMatrix();
      const Eigen::VectorXd& N = e.data().nonLinearEffects();
      Eigen::MatrixXd& C = set.coefficients(0);
      for (std::size_t r = 0; r < part.rows.size(); ++r) {
        const auto ri = static_cast<Eigen::Index>(r);
        const int k = part.rows[r];
        C.row(ri) = M.row(k);
        set.lower()[ri] = -part.limit[ri] - N[k];
        set.upper()[ri] = part.limit[ri] - N[k];
      }
      for (std::size_t i = 0; i < part.contacts.size(); ++i) {
        const ContactKinematics& k = world_.contactKinematics(part.contacts[i].contact);
        const Eigen::MatrixXd& JtG = part.contacts[i].isA ? k.JAtG : k.JBtG;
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
    Eigen::VectorXd limit;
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

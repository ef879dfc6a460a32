// joint_limits: joint position limits through a velocity damper (the velocity towards a
// limit shrinks linearly to zero between an interaction and a safety distance) and
// velocity limits, as bounds on the accelerations over one control period, on every
// actuated joint (passive joints end on mechanical stops, which the QP does not model).

#include <fmt/format.h>

#include "mrqp/control/context.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/constraint.hpp"

namespace mrqp {
namespace {

class JointLimitsConstraint final : public Constraint {
 public:
  JointLimitsConstraint(const ConfigNode& cfg, const ControlContext& ctx)
      : Constraint(configName(cfg, "joint_limits")), world_(*ctx.world) {
    dt_ = cfg.getPositive("dt", ctx.options.dt);
    di_ = cfg.getPositive("interaction_distance", 0.1);
    ds_ = cfg.getNonNegative("safety_distance", 0.01);
    if (!(ds_ < di_)) cfg["safety_distance"].fail("must be smaller than interaction_distance");
    xi_ = cfg.getPositive("damping", 0.5);
    velocityScale_ = cfg.getPositive("velocity_scale", 1.0);
    maxBrake_ = cfg.getPositive("max_deceleration", 200.0);
  }

  std::string typeName() const override { return "joint_limits"; }

  void layoutChanged(const VariableLayout& layout) override {
    sets_.clear();
    entities_.clear();
    for (int bi = 0; bi < static_cast<int>(layout.blocks().size()); ++bi) {
      const VariableBlock& b = layout.block(bi);
      if (b.kind != VariableBlock::Kind::Acceleration) continue;
      const Entity& e = world_.entity(b.owner);
      if (e.actuatedDofs().empty()) continue;
      ConstraintRows set;
      set.reset(ConstraintRows::Type::Bounds, b.size, bi);
      for (int k = 0; k < b.size; ++k)
        set.rowNames()[static_cast<std::size_t>(k)] =
            fmt::format("{}[{}/{}]", name(), e.name(), e.model().dofName(k));
      sets_.push_back(std::move(set));
      entities_.push_back(b.owner);
    }
  }

  void update() override {
    for (std::size_t s = 0; s < sets_.size(); ++s) {
      const Entity& e = world_.entity(entities_[s]);
      const Model& m = e.model();
      ConstraintRows& set = sets_[s];
      for (int k = m.firstActuatedDof(); k < e.nv(); ++k) {
        // Passive joints stop on mechanical limits the QP does not model: only motors can
        // be asked to respect a limit.
        if (!e.isActuated(k)) continue;
        const int iq = m.body(m.dofBody(k)).idxQ;
        const double q = e.q()[iq], v = e.v()[k];
        double lo = -kInf, hi = kInf;
        const double vmax = velocityScale_ * m.velocityLimit()[k];
        if (std::isfinite(vmax)) {
          lo = (-vmax - v) / dt_;
          hi = (vmax - v) / dt_;
        }
        const double qmin = m.lowerPositionLimit()[iq], qmax = m.upperPositionLimit()[iq];
        if (std::isfinite(qmin)) {
          const double d = q - qmin;
          if (d < di_) lo = std::max(lo, (-xi_ * (d - ds_) / (di_ - ds_) - v) / dt_);
        }
        if (std::isfinite(qmax)) {
          const double d = qmax - q;
          if (d < di_) hi = std::min(hi, (xi_ * (d - ds_) / (di_ - ds_) - v) / dt_);
        }
        // The damper never asks for more than maxBrake_ of deceleration: a joint swung fast
        // into its band would otherwise demand torques no motor has, and the QP would be
        // infeasible instead of letting the joint overshoot into its safety margin.
        hi = std::max(hi, std::min(0.0, -maxBrake_));
        lo = std::min(lo, std::max(0.0, maxBrake_));
        // Beyond a limit already (an initial state, a push): the damper bounds cross; keep
        // the one that moves the joint back inside rather than making the QP infeasible.
        if (lo > hi) {
          if (std::isfinite(qmin) && q - qmin < ds_)
            hi = lo;
          else
            lo = hi;
        }
        set.lower()[k] = lo;
        set.upper()[k] = hi;
      }
    }
  }

 private:
  const World& world_;
  double dt_, di_, ds_, xi_, velocityScale_, maxBrake_;
  std::vector<int> entities_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("constraint_joint_limits") {
  registrar.addConstraint(
      {"joint_limits",
       "Joint position limits (velocity damper) and velocity limits on every entity's joints",
       {{"name", "string", "joint_limits", "unique name in the controller"},
        {"dt", "number", "controller dt", "period over which velocities change (s)"},
        {"interaction_distance", "number", "0.1",
         "distance to a limit where the damper starts (rad or m)"},
        {"safety_distance", "number", "0.01",
         "distance to a limit where the velocity must be zero"},
        {"damping", "number", "0.5",
         "damper gain xi (velocity at the interaction distance, rad/s per rad)"},
        {"velocity_scale", "number", "1", "fraction of the model's velocity limits"},
        {"max_deceleration", "number", "200",
         "largest deceleration the damper demands (rad/s^2): beyond it the joint overshoots into "
         "its safety distance rather than the QP failing"}}},
      [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
        return std::make_unique<mrqp::JointLimitsConstraint>(c, ctx);
      });
}

// joint_limits: joint position limits through a velocity damper (the velocity towards a
// limit shrinks linearly to zero at a safety distance, `damping` at the interaction
// distance, on a line that is continuous everywhere) and
// velocity limits, as bounds on the accelerations over one control period, on every
// actuated joint (passive joints end on mechanical stops, which the QP does not model).

#include <fmt/format.h>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/error.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/constraint.hpp"

namespace mrqp {
namespace {

struct JointLimitsConfig {
  std::string name = "joint_limits";
  std::optional<double> dt;  // the controller's period when absent
  double interactionDistance = 0.1, safetyDistance = 0.01, damping = 0.5;
  double velocityScale = 1.0, maxDeceleration = 200.0;
  bool continuous = true;
};

const Binding<JointLimitsConfig>& binding() {
  using C = JointLimitsConfig;
  static const Binding<C> b = std::move(
      Binding<C>("joint_limits",
                 "Joint position limits (velocity damper) and velocity limits on every entity's "
                 "joints")
          .field("name", &C::name, {.doc = "unique name in the controller"})
          .field("dt", &C::dt,
                 {.doc = "period over which velocities change",
                  .unit = "s",
                  .min = 0.0,
                  .exclusiveMin = true,
                  .defaultText = "the controller's dt"})
          .field("interaction_distance", &C::interactionDistance,
                 positive("distance to a limit where the damper allows `damping` (its line "
                          "goes on beyond, up to the velocity limit)",
                          "rad or m"))
          .field("safety_distance", &C::safetyDistance,
                 {.doc = "distance to a limit where the velocity must be zero (< "
                         "interaction_distance)",
                  .unit = "rad or m",
                  .min = 0.0})
          .field(
              "damping", &C::damping,
              positive("damper gain xi (velocity at the interaction distance per distance)", "1/s"))
          .field("velocity_scale", &C::velocityScale,
                 positive("fraction of the model's velocity limits", ""))
          .field("max_deceleration", &C::maxDeceleration,
                 positive("largest deceleration the damper demands: beyond it the joint "
                          "overshoots into its safety distance rather than the QP failing",
                          "rad/s^2"))
          .field("continuous", &C::continuous,
                 {.doc = "the damper's line goes on beyond the interaction distance, so that a "
                         "joint meets a continuous velocity bound (false: the damper starts at "
                         "the interaction distance, a step for a joint faster than `damping`)"}));
  return b;
}

class JointLimitsConstraint final : public Constraint {
 public:
  JointLimitsConstraint(const JointLimitsConfig& cfg, const ControlContext& ctx)
      : Constraint(cfg.name), world_(*ctx.world) {
    dt_ = cfg.dt.value_or(ctx.options.dt);
    di_ = cfg.interactionDistance;
    ds_ = cfg.safetyDistance;
    if (!(ds_ < di_))
      throw Error(
          fmt::format("constraint '{}': safety_distance ({}) must be smaller than "
                      "interaction_distance ({})",
                      cfg.name, ds_, di_));
    xi_ = cfg.damping;
    velocityScale_ = cfg.velocityScale;
    maxBrake_ = cfg.maxDeceleration;
    continuous_ = cfg.continuous;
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
        // The damper's line continues beyond the interaction distance (until the velocity
        // limit takes over): cut off there, a joint entering the band faster than `damping`
        // met a velocity bound that stepped down in one tick, and braked at the full
        // max_deceleration (a 40 N m torque step at a wrist). Met on the line, it brakes
        // at slope × speed instead.
        const double slope = xi_ / (di_ - ds_);
        if (std::isfinite(qmin) && (continuous_ || q - qmin < di_))
          lo = std::max(lo, (-slope * (q - qmin - ds_) - v) / dt_);
        if (std::isfinite(qmax) && (continuous_ || qmax - q < di_))
          hi = std::min(hi, (slope * (qmax - q - ds_) - v) / dt_);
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
  bool continuous_ = true;
  std::vector<int> entities_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("constraint_joint_limits") {
  registrar.addConstraint(
      {"joint_limits", mrqp::binding().schema()->doc(), mrqp::binding().schema()},
      [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
        const mrqp::JointLimitsConfig config = mrqp::binding().load(c);
        if (!(config.safetyDistance < config.interactionDistance))
          c["safety_distance"].fail("must be smaller than interaction_distance");
        return std::make_unique<mrqp::JointLimitsConstraint>(config, ctx);
      });
}

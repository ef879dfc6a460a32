// torque_rate: keeps an entity's joint torques near the last tick's, ½ w ‖τ(qdd, λ) − τ_prev‖²
// with τ from its equation of motion (the actuated rows torque_limits bounds). The QP's optimum
// jumps when its active set changes (a contact's load moving between the feet, a limit met):
// an instantaneous controller then steps its torques within one tick. This term makes every
// torque change cost, so the optimum moves over several ticks instead (issue 17's steps).

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/control/equation_of_motion_rows.hpp"
#include "mrqp/error.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/task.hpp"

namespace mrqp {
namespace {

struct TorqueRateConfig {
  std::string name = "torque_rate";
  double weight = 1.0, stiffness = 0.0;  // stiffness unused (taskFields declares it)
  std::string entity;
};

const Binding<TorqueRateConfig>& binding() {
  using C = TorqueRateConfig;
  static const Binding<C> b = [] {
    Binding<C> s("torque_rate",
                 "Joint torques kept near the last tick's: every torque step costs (N m)");
    taskFields(s).field("entity", &C::entity,
                        {.doc = "entity whose actuated torques are smoothed",
                         .required = true,
                         .format = "entity"});
    return s;
  }();
  return b;
}

class TorqueRateTask final : public Task {
 public:
  TorqueRateTask(const TorqueRateConfig& cfg, const ControlContext& ctx)
      : Task(cfg.name, cfg.weight), world_(*ctx.world) {
    entity_ = world_.entityId(cfg.entity);
    if (world_.entity(entity_).actuatedDofs().empty())
      throw Error(fmt::format("task '{}': entity '{}' has no actuated joints", cfg.name,
                              world_.entity(entity_).name()));
  }

  std::string typeName() const override { return "torque_rate"; }

  void layoutChanged(const VariableLayout& layout) override {
    if (!layout.accelerationBlock(entity_))
      throw Error(fmt::format("task '{}': entity '{}' is not in the QP", name(),
                              world_.entity(entity_).name()));
    eom_.emplace(world_, layout, entity_, world_.entity(entity_).actuatedDofs(),
                 ConstraintRows::Type::Inequality, scratch_);
    const int n = static_cast<int>(eom_->dofs().size());
    rows_.reset(n);
    for (int i = 0; i < scratch_.numBlocks(); ++i) rows_.addBlock(layout, scratch_.layoutBlock(i));
    error_.setZero(n);
    errorSpeed_.setZero(n);
  }

  void update() override {
    eom_->fillCoefficients(world_, scratch_);
    for (int i = 0; i < scratch_.numBlocks(); ++i) rows_.jacobian(i) = scratch_.coefficients(i);
    const Entity& e = world_.entity(entity_);
    const Eigen::VectorXd& N = e.data().nonLinearEffects();
    const std::vector<int>& dofs = eom_->dofs();
    // The last solved tick's torques; before any (all zero, or not yet sized) the residual
    // is the torque itself made free: desired = what the row will be (no pull to zero).
    const bool primed = e.tau().size() == e.nv() && e.tau().squaredNorm() > 0;
    for (std::size_t r = 0; r < dofs.size(); ++r) {
      const auto ri = static_cast<Eigen::Index>(r);
      rows_.bias()[ri] = N[dofs[r]];
      rows_.desired()[ri] = primed ? e.tau()[dofs[r]] : N[dofs[r]];
      error_[ri] = 0;
    }
    if (!primed)
      for (int i = 0; i < rows_.numBlocks(); ++i) rows_.jacobian(i).setZero();
  }

 private:
  const World& world_;
  int entity_ = -1;
  ConstraintRows scratch_;  // the equation's coefficients, copied into the task's rows
  std::optional<EquationOfMotionRows> eom_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_torque_rate") {
  registrar.addTask({"torque_rate", mrqp::binding().schema()->doc(), mrqp::binding().schema()},
                    [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                      mrqp::configEntity(c, *ctx.world);
                      return std::make_unique<mrqp::TorqueRateTask>(mrqp::binding().load(c), ctx);
                    });
}

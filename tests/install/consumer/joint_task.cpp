// A task plugin built outside the mrqp tree: holds one joint of an entity at a target angle.
// Its keys are declared once (a Binding), which the registry checks and `mrqp plugins` lists.
#include <fmt/format.h>

#include <mrqp/config/schema.hpp>
#include <mrqp/control/context.hpp>
#include <mrqp/error.hpp>
#include <mrqp/plugin/plugin.hpp>
#include <mrqp/qp/task.hpp>

namespace {

struct JointTaskConfig {
  std::string name = "consumer_joint";
  double weight = 1, stiffness = 20;
  std::string entity, joint;
  double target = 0;
};

const mrqp::Binding<JointTaskConfig>& binding() {
  using C = JointTaskConfig;
  static const mrqp::Binding<C> b = [] {
    mrqp::Binding<C> s("consumer_joint", "Holds one joint at a target (an out-of-tree task)");
    mrqp::taskFields(s)
        .field("entity", &C::entity, {.doc = "the entity", .required = true, .format = "entity"})
        .field("joint", &C::joint, {.doc = "its joint", .required = true, .format = "joint"})
        .field("target", &C::target, {.doc = "the joint's target", .unit = "rad"});
    return s;
  }();
  return b;
}

class JointTask final : public mrqp::Task {
 public:
  JointTask(const JointTaskConfig& c, const mrqp::ControlContext& ctx)
      : Task(c.name, c.weight), world_(*ctx.world), target_(c.target) {
    setStiffness(c.stiffness);
    entity_ = world_.entityId(c.entity);
    const mrqp::Model& m = world_.entity(entity_).model();
    const auto body = m.findJoint(c.joint);
    if (!body) throw mrqp::Error(fmt::format("consumer_joint: no joint '{}'", c.joint));
    dof_ = m.body(*body).idxV;
    q_ = m.body(*body).idxQ;
    error_.setZero(1);
    errorSpeed_.setZero(1);
  }
  std::string typeName() const override { return "consumer_joint"; }
  void layoutChanged(const mrqp::VariableLayout& layout) override {
    rows_.reset(1);
    rows_.setSelection(layout, *layout.accelerationBlock(entity_), {dof_});
  }
  void update() override {
    const mrqp::Entity& e = world_.entity(entity_);
    error_[0] = e.q()[q_] - target_;
    errorSpeed_[0] = e.v()[dof_];
    setDesiredFromErrors(Eigen::VectorXd::Zero(1));
  }

 private:
  const mrqp::World& world_;
  int entity_ = 0, dof_ = 0, q_ = 0;
  double target_;
};

}  // namespace

MRQP_PLUGIN("consumer_joint_task") {
  registrar.addTask({"consumer_joint", binding().schema()->doc(), binding().schema()},
                    [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                      return std::make_unique<JointTask>(binding().load(c), ctx);
                    });
}

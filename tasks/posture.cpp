// posture: joint-space target with per-joint weights (the low-weight rest posture task of
// the paper's eq. (2), and any joint target, e.g. a door's hinge angle). The typed handle is
// mrqp/tasks/posture_task.hpp.

#include <fmt/format.h>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/error.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/tasks/posture_task.hpp"

namespace mrqp {
namespace {

class PostureTaskImpl final : public PostureTask {
 public:
  PostureTaskImpl(const PostureTaskConfig& cfg, const ControlContext& ctx)
      : PostureTask(cfg.name, cfg.weight), world_(*ctx.world) {
    setStiffness(cfg.stiffness);
    entity_ = world_.entityId(cfg.entity);
    const Entity& e = world_.entity(entity_);
    const Model& m = e.model();
    first_ = m.firstActuatedDof();
    const int n = m.nv() - first_;
    if (n == 0)
      throw Error(fmt::format("task '{}': entity '{}' has no joints for a posture task", cfg.name,
                              e.name()));
    target_.resize(n);
    for (int k = 0; k < n; ++k) target_[k] = e.q()[m.body(m.dofBody(first_ + k)).idxQ];
    if (cfg.posture != "current") {
      if (!m.postures().count(cfg.posture))
        throw Error(fmt::format("task '{}': entity '{}' has no posture '{}'", cfg.name, e.name(),
                                cfg.posture));
      const Eigen::VectorXd q = m.postureConfiguration(cfg.posture);
      for (int k = 0; k < n; ++k) target_[k] = q[m.body(m.dofBody(first_ + k)).idxQ];
      latchOnStart_ = false;
    }
    for (const auto& [joint, value] : cfg.joints) {
      target_[jointIndex(cfg, joint)] = value;
      latchOnStart_ = false;
    }
    weights_.setOnes(n);
    for (const auto& [joint, w] : cfg.jointWeights) weights_[jointIndex(cfg, joint)] = w;
    error_.setZero(n);
    errorSpeed_.setZero(n);
    refVel_.setZero(n);
    refAcc_.setZero(n);
  }

  std::string typeName() const override { return kType; }

  void start() override {
    if (!latchOnStart_) return;
    const Entity& e = world_.entity(entity_);
    const Model& m = e.model();
    for (int k = 0; k < target_.size(); ++k) target_[k] = e.q()[m.body(m.dofBody(first_ + k)).idxQ];
  }

  void layoutChanged(const VariableLayout& layout) override {
    auto block = layout.accelerationBlock(entity_);
    if (!block)
      throw Error(fmt::format("task '{}': entity '{}' is not in the QP", name(),
                              world_.entity(entity_).name()));
    const int n = static_cast<int>(target_.size());
    rows_.reset(n);
    std::vector<int> cols(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) cols[static_cast<std::size_t>(k)] = first_ + k;
    rows_.setSelection(layout, *block, std::move(cols));
    rows_.dimensionWeights() = weights_;
  }

  void update() override {
    const Entity& e = world_.entity(entity_);
    const Model& m = e.model();
    for (int k = 0; k < target_.size(); ++k) {
      error_[k] = e.q()[m.body(m.dofBody(first_ + k)).idxQ] - target_[k];
      errorSpeed_[k] = e.v()[first_ + k] - refVel_[k];
    }
    setDesiredFromErrors(refAcc_);
  }

  void setTarget(const Eigen::VectorXd& p, const Eigen::VectorXd& v,
                 const Eigen::VectorXd& a) override {
    if (p.size() != target_.size())
      throw Error(fmt::format("task '{}': target has {} values, expected {}", name(), p.size(),
                              target_.size()));
    target_ = p;
    refVel_ = v.size() == p.size() ? v : Eigen::VectorXd::Zero(p.size());
    refAcc_ = a.size() == p.size() ? a : Eigen::VectorXd::Zero(p.size());
  }

 private:
  // Index of joint `name` among the actuated ones.
  int jointIndex(const PostureTaskConfig& cfg, const std::string& joint) const {
    const Model& m = world_.entity(entity_).model();
    auto b = m.findJoint(joint);
    if (!b)
      throw Error(
          fmt::format("task '{}': entity '{}' has no joint '{}'", cfg.name, cfg.entity, joint));
    return m.body(*b).idxV - first_;
  }

  const World& world_;
  int entity_ = -1;
  int first_ = 0;
  bool latchOnStart_ = true;
  Eigen::VectorXd target_, weights_, refVel_, refAcc_;
};

const Binding<PostureTaskConfig>& binding() {
  using C = PostureTaskConfig;
  static const Binding<C> b = [] {
    Binding<C> s("posture", "Joint-space target (rest posture) with per-joint weights");
    taskFields(s)
        .field("entity", &C::entity,
               {.doc = "entity whose joints are driven", .required = true, .format = "entity"})
        .field("posture", &C::posture,
               {.doc = "named posture of the entity's model (e.g. half_sitting), or `current`"})
        .field("joints", &C::joints,
               {.doc = "joint name -> target, overriding the posture", .unit = "rad or m"})
        .field("joint_weights", &C::jointWeights,
               {.doc = "joint name -> per-joint weight (others 1)",
                .min = 0.0,
                .expected = "a non-negative weight"});
    return s;
  }();
  return b;
}

// The YAML's entity, posture and joint names, checked where they are written.
void checkNames(const ConfigNode& cfg, const World& world) {
  const int id = configEntity(cfg, world);
  const Entity& e = world.entity(id);
  const Model& m = e.model();
  if (m.nv() == m.firstActuatedDof())
    cfg["entity"].fail(fmt::format("entity '{}' has no joints for a posture task", e.name()));
  if (cfg.has("posture")) {
    const std::string p = cfg.get<std::string>("posture");
    if (p != "current" && !m.postures().count(p))
      cfg["posture"].fail(fmt::format("entity '{}' has no posture '{}'", e.name(), p));
  }
  for (const char* key : {"joints", "joint_weights"}) {
    const ConfigNode j = cfg[key];
    for (const std::string& name : j.keys())
      if (!m.findJoint(name))
        j[name].fail(fmt::format("entity '{}' has no joint '{}'", e.name(), name));
  }
}

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_posture") {
  registrar.addTask({"posture", "Joint-space target (rest posture) with per-joint weights",
                     mrqp::binding().schema()},
                    [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                      mrqp::checkNames(c, *ctx.world);
                      return std::make_unique<mrqp::PostureTaskImpl>(mrqp::binding().load(c), ctx);
                    });
  mrqp::registerTypedTask<mrqp::PostureTask>(
      registrar, [](const mrqp::PostureTaskConfig& c, const mrqp::ControlContext& ctx) {
        return std::make_unique<mrqp::PostureTaskImpl>(c, ctx);
      });
}

// posture: joint-space target with per-joint weights (the low-weight rest posture task of
// the paper's eq. (2), and any joint target, e.g. a door's hinge angle).

#include <fmt/format.h>

#include "mrqp/control/context.hpp"
#include "mrqp/error.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace mrqp {
namespace {

class PostureTask final : public Task {
 public:
  PostureTask(const ConfigNode& cfg, const ControlContext& ctx)
      : Task(configName(cfg, "posture")), world_(*ctx.world) {
    configureTask(cfg, *this, 1.0, 10.0);
    entity_ = configEntity(cfg, world_);
    const Entity& e = world_.entity(entity_);
    const Model& m = e.model();
    first_ = m.firstActuatedDof();
    const int n = m.nv() - first_;
    if (n == 0)
      cfg["entity"].fail(fmt::format("entity '{}' has no joints for a posture task", e.name()));
    target_.resize(n);
    for (int k = 0; k < n; ++k) target_[k] = e.q()[m.body(m.dofBody(first_ + k)).idxQ];
    latchOnStart_ = true;
    if (cfg.has("posture")) {
      const std::string p = cfg.get<std::string>("posture");
      if (p != "current") {
        if (!m.postures().count(p))
          cfg["posture"].fail(fmt::format("entity '{}' has no posture '{}'", e.name(), p));
        const Eigen::VectorXd q = m.postureConfiguration(p);
        for (int k = 0; k < n; ++k) target_[k] = q[m.body(m.dofBody(first_ + k)).idxQ];
        latchOnStart_ = false;
      }
    }
    weights_.setOnes(n);
    if (cfg.has("joints")) {
      const ConfigNode j = cfg["joints"];
      for (const std::string& name : j.keys()) {
        auto b = m.findJoint(name);
        if (!b) j[name].fail(fmt::format("entity '{}' has no joint '{}'", e.name(), name));
        target_[m.body(*b).idxV - first_] = j[name].as<double>();
      }
      latchOnStart_ = false;
    }
    if (cfg.has("joint_weights")) {
      const ConfigNode j = cfg["joint_weights"];
      for (const std::string& name : j.keys()) {
        auto b = m.findJoint(name);
        if (!b) j[name].fail(fmt::format("entity '{}' has no joint '{}'", e.name(), name));
        const double w = j[name].as<double>();
        if (w < 0) j[name].fail("expected a non-negative weight");
        weights_[m.body(*b).idxV - first_] = w;
      }
    }
    error_.setZero(n);
    errorSpeed_.setZero(n);
    refVel_.setZero(n);
    refAcc_.setZero(n);
  }

  std::string typeName() const override { return "posture"; }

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
  const World& world_;
  int entity_ = -1;
  int first_ = 0;
  bool latchOnStart_ = true;
  Eigen::VectorXd target_, weights_, refVel_, refAcc_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_posture") {
  auto params = mrqp::commonTaskParams(1.0, 10.0);
  params.push_back({"entity", "string", "", "entity whose joints are driven", true});
  params.push_back({"posture", "string", "current",
                    "named posture of the entity's model (e.g. half_sitting), or 'current'"});
  params.push_back(
      {"joints", "map", "", "joint name -> target (rad or m), overriding the posture"});
  params.push_back({"joint_weights", "map", "1", "joint name -> per-joint weight"});
  registrar.addTask({"posture", "Joint-space target (rest posture) with per-joint weights", params},
                    [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                      return std::make_unique<mrqp::PostureTask>(c, ctx);
                    });
}

// transform: position and/or orientation of a link frame or a surface of any entity, with
// per-axis weights, tracking a reference pose, twist and acceleration set every tick.

#include <fmt/format.h>

#include "mrqp/control/context.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace mrqp {
namespace {

class TransformTask final : public Task {
 public:
  TransformTask(const ConfigNode& cfg, const ControlContext& ctx)
      : Task(configName(cfg, "transform")), world_(*ctx.world) {
    configureTask(cfg, *this, 100.0, 50.0);
    entity_ = configEntity(cfg, world_);
    frame_ = configFrame(cfg, world_, entity_);
    dims_ = configNonNegativeVector(cfg, "dimensions", Vector6d::Ones(),
                                    "6 non-negative weights [x, y, z, rx, ry, rz]");
    const std::string comp = cfg.getChoice("components", {"all", "position", "orientation"}, "all");
    if (comp == "position") dims_.tail<3>().setZero();
    if (comp == "orientation") dims_.head<3>().setZero();
    if (cfg.has("target")) {
      const ConfigNode t = cfg["target"];
      t.checkKeys({"xyz", "rpy"});
      target_ = SE3::fromRpyXyz(t.get<Eigen::Vector3d>("rpy", Eigen::Vector3d::Zero()),
                                t.get<Eigen::Vector3d>("xyz", Eigen::Vector3d::Zero()));
      latch_ = false;
    }
    error_.setZero(6);
    errorSpeed_.setZero(6);
    refVel_.setZero();
    refAcc_.setZero();
  }

  std::string typeName() const override { return "transform"; }

  void start() override {
    if (!latch_) return;
    Entity& e = world_.entity(entity_);
    forwardKinematics(e.model(), e.data(), e.q());
    target_ = updateFramePlacement(e.model(), e.data(), frame_);
  }

  void layoutChanged(const VariableLayout& layout) override {
    auto b = layout.accelerationBlock(entity_);
    if (!b)
      throw Error(fmt::format("task '{}': entity '{}' is not in the QP", name(),
                              world_.entity(entity_).name()));
    rows_.reset(6);
    rows_.addBlock(layout, *b);
    rows_.dimensionWeights() = dims_;
  }

  void update() override {
    const Entity& e = world_.entity(entity_);
    const Model& m = e.model();
    frameJacobian(m, e.data(), frame_, ReferenceFrame::LocalWorldAligned, rows_.jacobian(0));
    rows_.bias() =
        frameClassicalAcceleration(m, e.data(), frame_, ReferenceFrame::LocalWorldAligned);
    const SE3& M = e.data().framePlacement(frame_);
    error_.head<3>() = M.translation() - target_.translation();
    error_.tail<3>() = log3(M.rotation() * target_.rotation().transpose());
    errorSpeed_ = frameVelocity(m, e.data(), frame_, ReferenceFrame::LocalWorldAligned) - refVel_;
    setDesiredFromErrors(refAcc_);
  }

  void setTargetPose(const SE3& pose, const Vector6d& v, const Vector6d& a) override {
    target_ = pose;
    refVel_ = v;
    refAcc_ = a;
  }

 private:
  World& world_;
  int entity_ = -1, frame_ = -1;
  bool latch_ = true;
  SE3 target_;
  Vector6d dims_, refVel_, refAcc_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_transform") {
  auto params = mrqp::commonTaskParams(100.0, 50.0);
  params.push_back({"entity", "string", "", "entity owning the frame", true});
  params.push_back({"frame", "string", "", "link or surface name", true});
  params.push_back({"target", "map", "current pose", "{xyz: [m], rpy: [rad]} in the world"});
  params.push_back({"components", "string", "all", "all, position or orientation"});
  params.push_back(
      {"dimensions", "vector", "[1,1,1,1,1,1]", "per-axis weights [x y z rx ry rz] (world axes)"});
  registrar.addTask({"transform", "Pose of a link frame or surface (end-effector task)", params},
                    [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                      return std::make_unique<mrqp::TransformTask>(c, ctx);
                    });
}

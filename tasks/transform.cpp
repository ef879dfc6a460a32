// transform: position and/or orientation of a link frame or a surface of any entity, with
// per-axis weights, tracking a reference pose, twist and acceleration set every tick. The
// typed handle is mrqp/tasks/transform_task.hpp.

#include <fmt/format.h>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/tasks/transform_task.hpp"

namespace mrqp {
namespace {

class TransformTaskImpl final : public TransformTask {
 public:
  TransformTaskImpl(const TransformTaskConfig& cfg, const ControlContext& ctx)
      : TransformTask(cfg.name, cfg.weight), world_(*ctx.world) {
    setStiffness(cfg.stiffness);
    entity_ = world_.entityId(cfg.entity);
    const Model& m = world_.entity(entity_).model();
    const auto frame = m.findFrame(cfg.frame);
    if (!frame)
      throw Error(fmt::format("task '{}': entity '{}' has no link or surface '{}'", cfg.name,
                              cfg.entity, cfg.frame));
    frame_ = *frame;
    dims_ = cfg.dimensions;
    if (cfg.components == TransformTaskConfig::Components::Position) dims_.tail<3>().setZero();
    if (cfg.components == TransformTaskConfig::Components::Orientation) dims_.head<3>().setZero();
    if (cfg.target) {
      target_ = *cfg.target;
      latch_ = false;
    }
    error_.setZero(6);
    errorSpeed_.setZero(6);
    refVel_.setZero();
    refAcc_.setZero();
  }

  std::string typeName() const override { return kType; }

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

// `target: {xyz: [m], rpy: [rad]}` in the world.
void readTarget(const ConfigNode& t, TransformTaskConfig& c) {
  t.checkKeys({"xyz", "rpy"});
  c.target = SE3::fromRpyXyz(t.get<Eigen::Vector3d>("rpy", Eigen::Vector3d::Zero()),
                             t.get<Eigen::Vector3d>("xyz", Eigen::Vector3d::Zero()));
}

const Binding<TransformTaskConfig>& binding() {
  using C = TransformTaskConfig;
  using Comp = C::Components;
  SchemaField target = anyField(
      "target", {.doc = "{xyz: [m], rpy: [rad]} in the world", .defaultText = "the current pose"});
  static const Binding<C> b = [&] {
    Binding<C> s("transform", "Pose of a link frame or surface (end-effector task)");
    taskFields(s)
        .field("entity", &C::entity,
               {.doc = "entity owning the frame", .required = true, .format = "entity"})
        .field("frame", &C::frame,
               {.doc = "link or surface name", .required = true, .format = "frame"})
        .custom(std::move(target), readTarget)
        .choice(
            "components", &C::components,
            {{"all", Comp::All}, {"position", Comp::Position}, {"orientation", Comp::Orientation}},
            {.doc = "which part of the pose is driven"})
        .field("dimensions", &C::dimensions,
               {.doc = "per-axis weights [x y z rx ry rz] (world axes)",
                .min = 0.0,
                .expected = "6 non-negative weights [x, y, z, rx, ry, rz]"});
    return s;
  }();
  return b;
}

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_transform") {
  registrar.addTask({"transform", "Pose of a link frame or surface (end-effector task)",
                     mrqp::binding().schema()},
                    [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                      mrqp::configFrame(c, *ctx.world, mrqp::configEntity(c, *ctx.world));
                      return std::make_unique<mrqp::TransformTaskImpl>(mrqp::binding().load(c),
                                                                       ctx);
                    });
  mrqp::registerTypedTask<mrqp::TransformTask>(
      registrar, [](const mrqp::TransformTaskConfig& c, const mrqp::ControlContext& ctx) {
        return std::make_unique<mrqp::TransformTaskImpl>(c, ctx);
      });
}

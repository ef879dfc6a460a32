// surface_orientation: make a surface's normal parallel (opposed) to a target surface's
// normal, leaving position and the rotation about the normal free — the surface-vector
// stabilization task of the paper before a contact is added.

#include "mrqp/control/context.hpp"
#include "mrqp/control/surface_relation.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace mrqp {
namespace {

class SurfaceOrientationTask final : public Task {
 public:
  SurfaceOrientationTask(const ConfigNode& cfg, const ControlContext& ctx)
      : Task(configName(cfg, "surface_orientation")),
        relation_(*ctx.world, configEntity(cfg, *ctx.world),
                  configSurface(cfg, *ctx.world, configEntity(cfg, *ctx.world)),
                  configEntity(cfg, *ctx.world, "target_entity"),
                  configSurface(cfg, *ctx.world, configEntity(cfg, *ctx.world, "target_entity"),
                                "target_surface")) {
    configureTask(cfg, *this, 100.0, 30.0);
    error_.setZero(6);
    errorSpeed_.setZero(6);
    zero_.setZero();
  }

  std::string typeName() const override { return "surface_orientation"; }

  void layoutChanged(const VariableLayout& layout) override {
    rows_.reset(6);
    relation_.layoutChanged(layout, rows_);
    // Only the tilt of the normal: rotations about the target's x and y axes.
    rows_.dimensionWeights() << 0, 0, 0, 1, 1, 0;
  }

  void update() override {
    relation_.update(rows_, error_, errorSpeed_);
    setDesiredFromErrors(zero_);
  }

 private:
  SurfaceRelation relation_;
  Vector6d zero_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_surface_orientation") {
  auto params = mrqp::commonTaskParams(100.0, 30.0);
  params.push_back({"entity", "string", "", "entity owning the moving surface (the robot)", true});
  params.push_back({"surface", "string", "", "its surface (e.g. RightHand)", true});
  params.push_back({"target_entity", "string", "", "entity owning the target surface", true});
  params.push_back({"target_surface", "string", "", "the target surface", true});
  registrar.addTask(
      {"surface_orientation", "Align a surface's normal against a target surface's", params},
      [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
        return std::make_unique<mrqp::SurfaceOrientationTask>(c, ctx);
      });
}

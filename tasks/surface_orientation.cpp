// surface_orientation: make a surface's normal parallel (opposed) to a target surface's
// normal, leaving position and the rotation about the normal free — the surface-vector
// stabilization task of the paper before a contact is added. The typed handle is
// mrqp/tasks/surface_orientation_task.hpp.

#include "mrqp/control/context.hpp"
#include "mrqp/control/surface_relation.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/tasks/surface_orientation_task.hpp"

namespace mrqp {
namespace {

class SurfaceOrientationTaskImpl final : public SurfaceOrientationTask {
 public:
  SurfaceOrientationTaskImpl(const SurfaceOrientationTaskConfig& cfg, const ControlContext& ctx)
      : SurfaceOrientationTask(cfg.name, cfg.weight),
        relation_(*ctx.world, cfg.name, cfg.entity, cfg.surface, cfg.targetEntity,
                  cfg.targetSurface) {
    setStiffness(cfg.stiffness);
    error_.setZero(6);
    errorSpeed_.setZero(6);
    zero_.setZero();
  }

  std::string typeName() const override { return kType; }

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

const Binding<SurfaceOrientationTaskConfig>& binding() {
  using C = SurfaceOrientationTaskConfig;
  static const Binding<C> b = [] {
    Binding<C> s("surface_orientation", "Align a surface's normal against a target surface's");
    taskFields(s);
    surfacePairFields(s);
    return s;
  }();
  return b;
}

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_surface_orientation") {
  registrar.addTask({"surface_orientation", "Align a surface's normal against a target surface's",
                     mrqp::binding().schema()},
                    [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                      mrqp::checkSurfacePair(c, *ctx.world);
                      return std::make_unique<mrqp::SurfaceOrientationTaskImpl>(
                          mrqp::binding().load(c), ctx);
                    });
  mrqp::registerTypedTask<mrqp::SurfaceOrientationTask>(
      registrar, [](const mrqp::SurfaceOrientationTaskConfig& c, const mrqp::ControlContext& ctx) {
        return std::make_unique<mrqp::SurfaceOrientationTaskImpl>(c, ctx);
      });
}

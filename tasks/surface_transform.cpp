// surface_transform: drive a surface of one entity onto a target surface of another
// (normals opposed, distance to zero, or to an offset along the target's normal) — the
// contact-approach task of the paper. An optional in-plane `region` leaves x and y free
// within a rectangle around the target's centre: an object set down need only land with its
// centre inside the top, and every centimetre it is carried further costs balance. The
// typed handle is mrqp/tasks/surface_transform_task.hpp.

#include <algorithm>
#include <cmath>

#include "mrqp/control/context.hpp"
#include "mrqp/control/surface_relation.hpp"
#include "mrqp/error.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/tasks/surface_transform_task.hpp"

namespace mrqp {
namespace {

class SurfaceTransformTaskImpl final : public SurfaceTransformTask {
 public:
  SurfaceTransformTaskImpl(const SurfaceTransformTaskConfig& cfg, const ControlContext& ctx)
      : SurfaceTransformTask(cfg.name, cfg.weight),
        relation_(*ctx.world, cfg.name, cfg.entity, cfg.surface, cfg.targetEntity,
                  cfg.targetSurface),
        dims_(cfg.dimensions),
        region_(cfg.region) {
    setStiffness(cfg.stiffness);
    relation_.setOffset(cfg.offset);
    error_.setZero(6);
    errorSpeed_.setZero(6);
    zero_.setZero();
  }

  std::string typeName() const override { return kType; }

  void layoutChanged(const VariableLayout& layout) override {
    rows_.reset(6);
    relation_.layoutChanged(layout, rows_);
    rows_.dimensionWeights() = dims_;
  }

  void update() override {
    relation_.update(rows_, error_, errorSpeed_);
    setDesiredFromErrors(zero_);
    // Inside the region only the damping acts; outside it, the stiffness pulls to its border.
    // error() stays the offset from the centre (the state machine judges placements by it).
    for (int i = 0; i < 2; ++i) {
      const double e = error_[i];
      const double excess = std::copysign(std::max(0.0, std::abs(e) - region_[i]), e);
      rows_.desired()[i] += stiffness() * (e - excess);
    }
  }

  void setOffset(double offset) override { relation_.setOffset(offset); }

  /// A vector target of one value sets the approach offset (m).
  void setTarget(const Eigen::VectorXd& p, const Eigen::VectorXd&,
                 const Eigen::VectorXd&) override {
    if (p.size() != 1)
      throw Error("surface_transform: the target is one value, the offset along the normal");
    setOffset(p[0]);
  }

 private:
  SurfaceRelation relation_;
  Vector6d dims_, zero_;
  Eigen::Vector2d region_;
};

const Binding<SurfaceTransformTaskConfig>& binding() {
  using C = SurfaceTransformTaskConfig;
  static const Binding<C> b = [] {
    Binding<C> s("surface_transform", "Bring a surface onto a target surface (contact approach)");
    taskFields(s);
    surfacePairFields(s)
        .field("offset", &C::offset,
               {.doc = "stop this far along the target's normal", .unit = "m"})
        .field("dimensions", &C::dimensions,
               {.doc = "weights [x y z rx ry rz] in the target frame (z: approach direction)",
                .min = 0.0,
                .expected = "6 non-negative weights [x, y, z, rx, ry, rz] in the target frame"})
        .field("region", &C::region,
               {.doc = "half-extents [x y] around the target's centre where x y are not driven",
                .unit = "m",
                .min = 0.0,
                .expected = "2 non-negative half-extents [x, y] in the target frame (m)"});
    return s;
  }();
  return b;
}

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_surface_transform") {
  registrar.addTask(
      {"surface_transform", "Bring a surface onto a target surface (contact approach)",
       mrqp::binding().schema()},
      [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
        mrqp::checkSurfacePair(c, *ctx.world);
        return std::make_unique<mrqp::SurfaceTransformTaskImpl>(mrqp::binding().load(c), ctx);
      });
  mrqp::registerTypedTask<mrqp::SurfaceTransformTask>(
      registrar, [](const mrqp::SurfaceTransformTaskConfig& c, const mrqp::ControlContext& ctx) {
        return std::make_unique<mrqp::SurfaceTransformTaskImpl>(c, ctx);
      });
}

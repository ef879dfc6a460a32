// surface_transform: drive a surface of one entity onto a target surface of another
// (normals opposed, distance to zero, or to an offset along the target's normal) — the
// contact-approach task of the paper. An optional in-plane `region` leaves x and y free
// within a rectangle around the target's centre: an object set down need only land with its
// centre inside the top, and every centimetre it is carried further costs balance.

#include <algorithm>
#include <cmath>

#include "mrqp/control/context.hpp"
#include "mrqp/control/surface_relation.hpp"
#include "mrqp/error.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace mrqp {
namespace {

class SurfaceTransformTask final : public Task {
 public:
  SurfaceTransformTask(const ConfigNode& cfg, const ControlContext& ctx)
      : Task(configName(cfg, "surface_transform")),
        relation_(*ctx.world, configEntity(cfg, *ctx.world),
                  configSurface(cfg, *ctx.world, configEntity(cfg, *ctx.world)),
                  configEntity(cfg, *ctx.world, "target_entity"),
                  configSurface(cfg, *ctx.world, configEntity(cfg, *ctx.world, "target_entity"),
                                "target_surface")) {
    configureTask(cfg, *this, 100.0, 30.0);
    relation_.setOffset(cfg.get<double>("offset", 0.0));
    dims_ = configNonNegativeVector(cfg, "dimensions", Vector6d::Ones(),
                                    "6 non-negative weights [x, y, z, rx, ry, rz] in the target "
                                    "frame");
    region_ = configNonNegativeVector(cfg, "region", Eigen::Vector2d::Zero(),
                                      "2 non-negative half-extents [x, y] in the target frame (m)");
    error_.setZero(6);
    errorSpeed_.setZero(6);
    zero_.setZero();
  }

  std::string typeName() const override { return "surface_transform"; }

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

  /// A vector target of one value sets the approach offset (m).
  void setTarget(const Eigen::VectorXd& p, const Eigen::VectorXd&,
                 const Eigen::VectorXd&) override {
    if (p.size() != 1)
      throw Error("surface_transform: the target is one value, the offset along the normal");
    relation_.setOffset(p[0]);
  }

 private:
  SurfaceRelation relation_;
  Vector6d dims_, zero_;
  Eigen::Vector2d region_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_surface_transform") {
  auto params = mrqp::commonTaskParams(100.0, 30.0);
  params.push_back({"entity", "string", "", "entity owning the moving surface (the robot)", true});
  params.push_back({"surface", "string", "", "its surface (e.g. LeftHand)", true});
  params.push_back({"target_entity", "string", "", "entity owning the target surface", true});
  params.push_back(
      {"target_surface", "string", "", "the target surface (e.g. Left of a box)", true});
  params.push_back({"offset", "number", "0", "stop this far along the target's normal (m)"});
  params.push_back({"dimensions", "vector", "[1,1,1,1,1,1]",
                    "weights [x y z rx ry rz] in the target frame (z: approach direction)"});
  params.push_back({"region", "vector", "[0,0]",
                    "half-extents [x y] around the target's centre where x y are not driven (m)"});
  registrar.addTask(
      {"surface_transform", "Bring a surface onto a target surface (contact approach)", params},
      [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
        return std::make_unique<mrqp::SurfaceTransformTask>(c, ctx);
      });
}

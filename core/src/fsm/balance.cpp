#include "mrqp/fsm/balance.hpp"

#include <algorithm>

#include "mrqp/control/support_polygon.hpp"
#include "mrqp/fsm/fsm_context.hpp"

namespace mrqp {

void Balance::rebuild(FsmContext& ctx, bool approaching) {
  const FsmComOptions& o = ctx.options.com;
  ComTaskConfig config{.name = "com",
                       .weight = o.weight,
                       .stiffness = o.stiffness,
                       .verticalWeight = approaching ? o.approachVerticalWeight : o.verticalWeight};
  const std::vector<int> entities = ctx.comEntities(robotOnly);
  // Nothing changes: the task stays (a new one is a new layout, and a step of its own).
  if (task_ && entities == entities_ && approaching == approaching_) return;
  approaching_ = approaching;
  for (int i : entities) config.entities.push_back(ctx.world.entity(i).name());
  // A CoM over other entities (a box taken into it or let go of) is somewhere else: the
  // reference moves by as much, so that the task's error does not step, and the filter then
  // takes it to its target over com.filter_time.
  if (task_ && entities != entities_)
    reference += ctx.comNow(entities, nullptr) - ctx.comNow(entities_, nullptr);
  entities_ = entities;
  task_.reset();
  task_ = ctx.addTask<ComTask>(config);
  task_->setReference(reference);
}

void Balance::update(FsmContext& ctx, double dt, const HumanFrame& frame) {
  const FsmOptions& opt = ctx.options;
  // Where the CoM should go: where a removal needs it, else h(E1) or the human's offsets.
  Eigen::Vector3d target = reference;
  if (override) {
    target.head<2>() = *override;
  } else if (opt.comReference == FsmOptions::ComReference::Human) {
    target.head<2>() = humanOffsetTarget(ctx, frame);
  } else {
    ctx.supportPolygonOf(ctx.e1, hull_);
    target.head<2>() = polygonCentroid(hull_);
  }
  if (opt.com.heightFromHuman) target.z() = ctx.map.comHeight(frame);
  const double a = opt.com.filterTime > 0 ? std::min(1.0, dt / opt.com.filterTime) : 1.0;
  reference += a * (target - reference);
  Eigen::Vector3d commanded = reference;
  commanded.head<2>() -= opt.com.feedback * measuredError;
  if (task_) task_->setReference(commanded);
}

Eigen::Vector2d Balance::humanOffsetTarget(FsmContext& ctx, const HumanFrame& frame) {
  // Eqs. (31)–(33): the human CoM as normalized offsets between support points, mapped onto
  // the robot's support points.
  const Entity& r = ctx.world.entity(ctx.robot);
  const Model& m = r.model();
  std::vector<Eigen::Vector2d> ph, pr;
  for (const std::string& s : ctx.e1) {
    if (!ctx.map.maps(s)) continue;
    ph.push_back(ctx.map.scaledHumanFrame(s, frame).translation().head<2>());
    pr.push_back(r.data().framePlacement(m.surface(m.surfaceId(s)).frame).translation().head<2>());
  }
  if (pr.empty()) {
    ctx.supportPolygonOf(ctx.e1, hull_);
    return polygonCentroid(hull_);
  }
  const Eigen::Vector2d c = ctx.map.scale() * humanCenterOfMass(frame).head<2>();
  Eigen::Vector2d psi = pr[0];
  for (std::size_t i = 1; i < ph.size(); ++i) {
    const Eigen::Vector2d d = ph[i] - ph[0];
    if (d.squaredNorm() < 1e-8) continue;
    const double phi = (c - ph[0]).dot(d) / d.squaredNorm();
    psi += phi * (pr[i] - pr[0]);
  }
  return psi;
}

}  // namespace mrqp

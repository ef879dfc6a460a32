#include "approach.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace mrqp {

void ApproachTransition::beginApproach(FsmContext& ctx, TaskHandle<SurfaceTransformTask> task,
                                       bool onEnvironment) {
  approach_ = std::move(task);
  // Weighed in over the load time: a 3000-weight task switched on in one tick steps the
  // torques as much as a contact does.
  ctx.fades.fadeIn(*approach_, approach_->weight(), ctx.time, ctx.options.approach.loadTime);
  onEnvironment_ = onEnvironment;
  closing_ = ctx.options.approach.standoff <= 0;
  if (!closing_) approach_->setOffset(ctx.options.approach.standoff);
  ctx.balance.rebuild(ctx, true);
  approaching_ = true;
  enter(ctx, TransitionPhase::Approach, "due", "pause, approach", true);
}

void ApproachTransition::teardown(FsmContext& ctx) {
  approach_.reset();
  // The CoM height, left to the approach, is held again.
  if (approaching_) ctx.balance.rebuild(ctx, false);
  approaching_ = false;
}

bool ApproachTransition::measure(const FsmContext& ctx, Progress& p) const {
  const Eigen::VectorXd& err = approach_->error();
  if (err.size() < 6) return false;
  // In the target surface's frame: z is the gap along the normal, x y the offset within the
  // surface (harmless while the surfaces overlap), rx ry the tilt between the normals.
  p.gap = std::abs(err[2]);
  p.slide = onEnvironment_ ? placementExcess(ctx, err.head<2>()) : err.head<2>().norm();
  // Placed by its centre, the margin is the tolerance.
  p.slideTolerance = placedByCentre(ctx) ? 0.001 : ctx.options.approach.slideTolerance;
  p.angle = err.segment<2>(3).norm();
  return true;
}

bool ApproachTransition::standoffStage(FsmContext& ctx, const Progress& p) {
  if (closing_) return false;
  const FsmApproachOptions& o = ctx.options.approach;
  // Aligned in front of the surface at the standoff: now move in along the normal.
  if (p.gap < 2 * o.tolerance && p.slide < p.slideTolerance && p.angle < o.angleTolerance) {
    closing_ = true;
    bestGap_ = p.gap;
    lastProgress_ = elapsed(ctx);
    approach_->setOffset(0.0);
    enter(ctx, TransitionPhase::Close, "aligned",
          fmt::format("aligned at {:.0f} mm, closing in", 1000 * o.standoff));
  } else if (elapsed(ctx) > o.timeout) {
    fail(ctx, "timeout",
         fmt::format("the pre-contact approach did not converge in {:.1f} s (gap {:.1f} mm, "
                     "offset {:.1f} mm, tilt {:.3f} rad){}",
                     o.timeout, 1000 * p.gap, 1000 * p.slide, p.angle, ctx.jointsAtLimits()));
  }
  return true;
}

void ApproachTransition::noteProgress(const FsmContext& ctx, double gap) {
  if (gap < bestGap_ - 0.0005) {
    bestGap_ = gap;
    lastProgress_ = elapsed(ctx);
  }
}

bool ApproachTransition::timedOut(FsmContext& ctx, const Progress& p) const {
  const FsmApproachOptions& o = ctx.options.approach;
  if (elapsed(ctx) <= o.timeout) return false;
  fail(ctx, "timeout",
       fmt::format("the approach did not converge in {:.1f} s (gap {:.1f} mm, offset {:.1f} mm, "
                   "tilt {:.3f} rad){}",
                   o.timeout, 1000 * p.gap, 1000 * p.slide, p.angle, ctx.jointsAtLimits()));
  return true;
}

bool ApproachTransition::placedByCentre(const FsmContext& ctx) const {
  return event_.pair == ContactPair::ObjectEnvironment &&
         ctx.options.approach.placement == Placement::Centre;
}

double ApproachTransition::placementExcess(const FsmContext& ctx,
                                           const Eigen::Vector2d& offset) const {
  // On the target surface when the moving surface lies wholly within its rectangle (an
  // object set down half over a table's edge would topple once released), or, placed by
  // its centre, when the centre is the margin inside it.
  const Entity& se = ctx.world.entity(ctx.world.entityId(ctx.entityOf(event_, true)));
  const Surface& ts = se.model().surface(se.model().surfaceId(event_.secondSurface()));
  const Entity& me = ctx.world.entity(ctx.world.entityId(ctx.entityOf(event_, false)));
  const Surface& ms = me.model().surface(me.model().surfaceId(event_.firstSurface()));
  const double r = placedByCentre(ctx)                  ? ctx.options.approach.placementMargin
                   : ms.shape == Surface::Shape::Planar ? 0.5 * ms.size.maxCoeff()
                                                        : 0.0;
  const double ox = std::max(0.0, std::abs(offset.x()) + r - ts.size.x() / 2);
  const double oy = std::max(0.0, std::abs(offset.y()) + r - ts.size.y() / 2);
  return std::hypot(ox, oy);
}

std::pair<Eigen::Vector2d, double> ApproachTransition::placementNow(const FsmContext& ctx) const {
  const Entity& me = ctx.world.entity(ctx.world.entityId(ctx.entityOf(event_, false)));
  const Entity& se = ctx.world.entity(ctx.world.entityId(ctx.entityOf(event_, true)));
  const int fa = me.model().surface(me.model().surfaceId(event_.firstSurface())).frame;
  const int fb = se.model().surface(se.model().surfaceId(event_.secondSurface())).frame;
  const SE3& oMa = me.data().framePlacement(fa);
  const SE3& oMb = se.data().framePlacement(fb);
  const Eigen::Vector3d p = oMb.rotation().transpose() * (oMa.translation() - oMb.translation());
  return {p.head<2>(), std::abs(p.z())};
}

}  // namespace mrqp

#include "set_down.hpp"

#include <fmt/format.h>

namespace mrqp {
namespace {

// An object placed by its centre is drawn this far past the placement margin (m), so that
// it settles inside the margin instead of tending to it.
constexpr double kPlacementInset = 0.01;
// A touch sensed with the object not yet in place is judged again this often (s): each
// check re-estimates the object from the simulator.
constexpr double kTouchRecheckPeriod = 0.1;

}  // namespace

void SetDownTransition::start(FsmContext& ctx) {
  if (!resolve(ctx)) return;
  const ContactEvent& e = event_;
  // A controller that does not plan the object (single-robot mode) has nothing to move:
  // the contact is only recorded.
  if (!ctx.world.entity(ctx.world.entityId(e.object)).inQp()) {
    makeContact(ctx);
    return;
  }
  const std::string& env = e.environment;
  const Entity& target = ctx.world.entity(ctx.world.entityId(env));
  state_ = fmt::format("adding {}/{}:{}", e.surface, env, e.environmentSurface);
  const bool onEnvironment = target.kind() == EntityKind::Environment;
  // An object set down is also drawn gently towards the middle of the surface, so that it
  // ends wholly on it.
  Vector6d dims;
  if (onEnvironment)
    dims << 0.3, 0.3, 1, 1, 1, 0;
  else
    dims << 1, 1, 1, 1, 1, 0.1;
  reestimate(ctx, true);
  // Placed by its centre: drawn only into the rectangle where the centre is inside by the
  // margin, and a centimetre further so that it ends there rather than tending to it.
  Eigen::Vector2d region = Eigen::Vector2d::Zero();
  const FsmApproachOptions& o = ctx.options.approach;
  if (placedByCentre(ctx)) {
    const Eigen::Vector2d half =
        0.5 * target.model().surface(target.model().surfaceId(e.environmentSurface)).size;
    region = (half.array() - o.placementMargin - kPlacementInset).max(0.0);
  }
  auto task = ctx.addTask<SurfaceTransformTask>({.name = "approach_" + e.object,
                                                 .entity = e.object,
                                                 .surface = e.surface,
                                                 .targetEntity = env,
                                                 .targetSurface = e.environmentSurface,
                                                 .weight = o.weight,
                                                 .stiffness = o.stiffness,
                                                 .dimensions = dims,
                                                 .region = region});
  beginApproach(ctx, std::move(task), onEnvironment);
}

void SetDownTransition::run(FsmContext& ctx) {
  Progress p;
  if (!measure(ctx, p) || standoffStage(ctx, p)) return;
  const FsmApproachOptions& o = ctx.options.approach;
  const double touched = ctx.touch ? ctx.touch(ctx.world.entityId(event_.object),
                                               ctx.world.entityId(event_.environment))
                                   : 0.0;
  noteProgress(ctx, p.gap);
  // An object that has settled just short of the tolerance (the other tasks hold it a
  // millimetre off the table) is as good as down, rather than waiting for the timeout.
  const bool settled = p.gap < 1.5 * o.tolerance && elapsed(ctx) - lastProgress_ > 1.0;
  if (inPlace(ctx, p, p.gap < o.tolerance || settled)) {
    if (p.gap >= o.tolerance) {
      TransitionRecord r = record(TransitionPhase::Contact, "settled",
                                  fmt::format("settled {:.1f} mm from the surface", 1000 * p.gap));
      r.value = 1000 * p.gap;
      r.unit = "mm";
      phase_ = TransitionPhase::Contact;
      ctx.record(std::move(r));
    }
    makeContact(ctx);
  } else if (touched > o.touchForce && p.slide < p.slideTolerance &&
             p.angle < 2 * o.angleTolerance && ctx.time >= nextTouchCheck_) {
    judgeTouch(ctx, touched);
  } else {
    timedOut(ctx, p);
  }
}

bool SetDownTransition::judgeTouch(FsmContext& ctx, double force) {
  // Touching where the plan has it in place is not enough: an object that sagged in the
  // hands may be on the surface's edge. Judge where the simulator has it (its offset only:
  // a box tilted in the hands settles flat once let go).
  reestimate(ctx, !touchShortLogged_);
  const auto [offset, gap] = placementNow(ctx);
  const double real = placementExcess(ctx, offset);
  const double tolerance = placedByCentre(ctx) ? 0.001 : ctx.options.approach.slideTolerance;
  if (real < tolerance) {
    TransitionRecord r =
        record(TransitionPhase::Contact, "touch",
               fmt::format("touch sensed ({:.0f} N) {:.1f} mm before the planned contact", force,
                           1000 * gap));
    r.value = force;
    r.unit = std::string("N");  // (a literal assigned here trips GCC 12's false -Wrestrict)
    phase_ = TransitionPhase::Contact;
    ctx.record(std::move(r));
    makeContact(ctx);
    return true;
  }
  if (!touchShortLogged_) {
    TransitionRecord r =
        record(TransitionPhase::Close, "touch-short",
               fmt::format("touch sensed ({:.0f} N), but {:.1f} mm short of its place: going on",
                           force, 1000 * real));
    r.value = 1000 * real;
    r.unit = "mm";
    ctx.record(std::move(r));
  }
  touchShortLogged_ = true;
  nextTouchCheck_ = ctx.time + kTouchRecheckPeriod;
  return false;
}

void SetDownTransition::reestimate(FsmContext& ctx, bool report) {
  const int object = ctx.world.entityId(event_.object);
  const std::optional<double> moved = ctx.reestimateObject(object);
  if (!moved || !report) return;
  TransitionRecord r = record(TransitionPhase::Note, "re-estimated", "");
  r.subject = event_.object;
  r.value = 1000 * *moved;
  r.unit = "mm";
  r.text = fmt::format("{} re-estimated: {:.1f} mm from the controller's own", event_.object,
                       1000 * *moved);
  ctx.record(std::move(r));
}

void SetDownTransition::makeContact(FsmContext& ctx) {
  const ContactEvent& e = event_;
  ctx.fades.fadeOut(std::move(approach_), ctx.time, ctx.options.approach.loadTime);
  ctx.loadContactIn(ctx.world.addContact({e.object, e.surface, e.environment, e.environmentSurface,
                                          ctx.options.friction, 0.0, "", ContactKind::Auto}));
  finish(ctx);
}

}  // namespace mrqp

#include "make_contact.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace mrqp {

void MakeContactTransition::start(FsmContext& ctx) {
  if (!resolve(ctx)) return;
  const ContactEvent& e = event_;
  const std::string second = ctx.entityOf(e, true);
  const int secondId = ctx.world.entityId(second);
  Entity& other = ctx.world.entity(secondId);
  // An articulated object let go of earlier is planned again once grasped.
  if (other.kind() == EntityKind::Articulated && !other.inQp() &&
      ctx.qp.options().mode == ControllerMode::MultiRobot) {
    other.setInQp(true);
    ctx.world.touch();
  }
  state_ = fmt::format("adding {}/{}:{}", e.firstSurface(), second, e.secondSurface());
  // Onto the environment (floor, table) anywhere within the surface will do: only the gap
  // and the tilt are driven. Onto an object, the surfaces' centres meet.
  const bool onEnvironment = other.kind() == EntityKind::Environment;
  Vector6d dims;
  if (onEnvironment)
    dims << 0, 0, 1, 1, 1, 0;
  else
    dims << 1, 1, 1, 1, 1, 0.1;
  ctx.tracking.set(ctx, e.link, false, ctx.options.approach.loadTime);
  const FsmApproachOptions& o = ctx.options.approach;
  const double stiffness = e.pair == ContactPair::RobotEnvironment && o.environmentStiffness >= 0
                               ? o.environmentStiffness
                               : o.stiffness;
  const std::string& robot = ctx.robotName();
  align_ = ctx.addTask<SurfaceOrientationTask>({.name = "align_" + e.link,
                                                .entity = robot,
                                                .surface = e.link,
                                                .targetEntity = second,
                                                .targetSurface = e.secondSurface(),
                                                .weight = o.weight,
                                                .stiffness = stiffness});
  ctx.fades.fadeIn(*align_, o.weight, ctx.time, o.loadTime);
  auto approach = ctx.addTask<SurfaceTransformTask>({.name = "approach_" + e.link,
                                                     .entity = robot,
                                                     .surface = e.link,
                                                     .targetEntity = second,
                                                     .targetSurface = e.secondSurface(),
                                                     .weight = o.weight,
                                                     .stiffness = stiffness,
                                                     .dimensions = dims});
  // A hand put on a table lands where the human's did, not wherever the approach drifts.
  if (e.pair == ContactPair::RobotEnvironment && o.holdWeight > 0) {
    Vector6d xy;
    xy << 1, 1, 0, 0, 0, 0;
    hold_ = ctx.addTask<TransformTask>({.name = "hold_" + e.link,
                                        .entity = robot,
                                        .frame = e.link,
                                        .weight = o.holdWeight,
                                        .stiffness = stiffness,
                                        .dimensions = xy,
                                        .components = TransformTaskConfig::Components::Position});
    ctx.fades.fadeIn(*hold_, o.holdWeight, ctx.time, o.loadTime);
  }
  beginApproach(ctx, std::move(approach), onEnvironment);
}

void MakeContactTransition::run(FsmContext& ctx) {
  Progress p;
  if (!measure(ctx, p) || standoffStage(ctx, p)) return;
  noteProgress(ctx, p.gap);
  // Hands and feet close in slowly and must really touch: no sensed touch, no settling.
  if (inPlace(ctx, p, p.gap < ctx.options.approach.tolerance))
    makeContact(ctx);
  else
    timedOut(ctx, p);
}

void MakeContactTransition::makeContact(FsmContext& ctx) {
  const ContactEvent& e = event_;
  // The approach's tasks fade out while the contact takes its load.
  const double fade = ctx.options.approach.loadTime;
  ctx.fades.fadeOut(std::move(approach_), ctx.time, fade);
  ctx.fades.fadeOut(std::move(align_), ctx.time, fade);
  ctx.fades.fadeOut(std::move(hold_), ctx.time, fade);
  const std::string second = ctx.entityOf(e, true);
  // Grasps are planned with margin: a lower friction than the real one, and, once two
  // robot surfaces hold the object (one alone has nothing to squeeze against), a least grip.
  const int added = ctx.world.addContact({ctx.robotName(), e.link, second, e.secondSurface(),
                                          ctx.options.friction, 0.0, "", ContactKind::Auto});
  ctx.loadContactIn(added);
  if (e.pair == ContactPair::RobotEnvironment) {
    FsmContext::move(e.link, &ctx.e2, &ctx.e1);
  } else {
    holdObject(ctx, ctx.world.entityId(second));
  }
  finish(ctx);
}

void MakeContactTransition::holdObject(FsmContext& ctx, int object) {
  const ContactEvent& e = event_;
  World& w = ctx.world;
  std::vector<int> holding;
  for (int i = 0; i < static_cast<int>(w.contacts().size()); ++i)
    if (w.contact(i).entityA == ctx.robot && w.contact(i).entityB == object &&
        w.contact(i).kind == ContactKind::Unilateral)
      holding.push_back(i);
  if (holding.size() >= 2)
    for (int i : holding) ctx.setLeastForce(i, ctx.options.gripForce);
  // The new contact's anchor a little inside the object: position-controlled hands then
  // squeeze it through their servos.
  const int last = static_cast<int>(w.contacts().size()) - 1;
  const double depth = ctx.options.gripDepth;
  if (depth > 0 && w.contacts().back().kind == ContactKind::Unilateral && w.contactInQp(last))
    w.shiftContactAnchor(last, Eigen::Vector3d(0, 0, depth));
  FsmContext::move(e.link, &ctx.e2, &ctx.e3);
  if (w.entity(object).kind() == EntityKind::Object &&
      std::find(ctx.comObjects.begin(), ctx.comObjects.end(), object) == ctx.comObjects.end()) {
    ctx.comObjects.push_back(object);
    ctx.balance.rebuild(ctx, true);
  }
  ctx.tracking.set(ctx, e.link, true, ctx.options.approach.loadTime);
  // An object the QP does not plan (single-robot mode) is held by position alone: the
  // tracked palm goes the grip depth into it, as the planned anchor would.
  if (!w.contactInQp(last) && depth > 0)
    ctx.tracking.shiftOffset(e.link, SE3(Eigen::Matrix3d::Identity(), {0, 0, depth}));
}

void MakeContactTransition::teardown(FsmContext& ctx) {
  align_.reset();
  hold_.reset();
  ApproachTransition::teardown(ctx);
}

}  // namespace mrqp

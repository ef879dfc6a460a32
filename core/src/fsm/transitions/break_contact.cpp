#include "break_contact.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mrqp/control/support_polygon.hpp"

namespace mrqp {
namespace {

// A removal is reported when the posture it leaves needs more than this share of a joint's
// effort limit at rest: the rest of the limit is all the motion that follows has.
constexpr double kStaticsWarnRatio = 0.8;

}  // namespace

BreakContactTransition::BreakContactTransition(const ContactEvent& event, int eventId)
    : Transition(event, eventId,
                 event.pair == ContactPair::ObjectEnvironment ? TransitionKind::LiftOff
                                                              : TransitionKind::BreakContact) {}

const std::string& BreakContactTransition::moving() const {
  return event_.pair == ContactPair::ObjectEnvironment ? event_.object : event_.link;
}

void BreakContactTransition::start(FsmContext& ctx) {
  if (!resolve(ctx)) return;
  const ContactEvent& e = event_;
  // A controller that does not plan the object (single-robot mode) has nothing to move
  // when it leaves the environment: the contact is only removed.
  if (e.pair == ContactPair::ObjectEnvironment &&
      !ctx.world.entity(ctx.world.entityId(e.object)).inQp()) {
    release(ctx);
    return;
  }
  shiftCom(ctx);
}

void BreakContactTransition::shiftCom(FsmContext& ctx) {
  const ContactEvent& e = event_;
  const std::string second = ctx.entityOf(e, true);
  ctx.balance.robotOnly = e.pair == ContactPair::RobotObject;
  const std::vector<std::string> remaining =
      e.pair == ContactPair::RobotEnvironment ? ctx.supportsWithout(e.link) : ctx.e1;
  if (remaining.empty()) {
    failAt(ctx, "no-support",
           fmt::format("removing {} would leave the robot without support", e.link));
    return;
  }
  ctx.world.updateDynamics();
  ctx.supportPolygonOf(remaining, hull_);
  ctx.balance.override = polygonCentroid(hull_);
  // Lifting an object off the environment adds its mass to the balance: the combined CoM is
  // brought over the feet before the environment lets go, as for any removal.
  if (ctx.balance.robotOnly || e.pair == ContactPair::ObjectEnvironment)
    ctx.balance.rebuild(ctx, false);
  const int secondId = ctx.world.entityId(second);
  if (e.pair == ContactPair::RobotObject &&
      ctx.springTorque(secondId) > ctx.options.removal.unloadTorque) {
    // The spring's load is on the grasp: close the object in on its rest first.
    const Entity& o = ctx.world.entity(secondId);
    PostureTaskConfig unload{.name = "unload_" + second,
                             .entity = second,
                             .weight = ctx.options.removal.unloadWeight,
                             .stiffness = ctx.options.removal.unloadStiffness};
    for (const JointSpring& sp : o.springs()) unload.joints[o.model().dofName(sp.dof)] = sp.rest;
    unload_ = ctx.addTask<PostureTask>(unload);
    TransitionRecord r = record(TransitionPhase::Unload, "spring-loaded",
                                fmt::format("easing {} back (spring torque {:.1f} N m)", second,
                                            ctx.springTorque(secondId)),
                                true);
    r.subject = second;
    r.value = ctx.springTorque(secondId);
    r.unit = "N m";
    ctx.record(std::move(r));
  }
  state_ = fmt::format("removing {}/{}", moving(), second);
  const char* whose = ctx.balance.robotOnly ? "robot's" : "multi-robot";
  TransitionRecord r = record(
      TransitionPhase::ShiftCom, "due",
      fmt::format("pause, move the {} CoM over {{{}}}", whose, fmt::join(remaining, ", ")), true);
  r.supports = remaining;
  r.subject = ctx.balance.robotOnly ? "robot" : "multi-robot";
  phase_ = TransitionPhase::ShiftCom;
  ctx.record(std::move(r));
}

void BreakContactTransition::run(FsmContext& ctx) {
  if (phase_ == TransitionPhase::Retreat) {
    retreat(ctx);
    return;
  }
  if (phase_ == TransitionPhase::Release) {
    // Unloading: removed once its load is down (the ramp is the world's, over world time).
    const std::optional<int> c = findContact(ctx);
    easePartnerAnchor(ctx);
    if (!c || !ctx.world.contactRamping(*c)) release(ctx);
    return;
  }
  const ContactEvent& e = event_;
  const FsmRemovalOptions& o = ctx.options.removal;
  const std::vector<std::string> remaining =
      e.pair == ContactPair::RobotEnvironment ? ctx.supportsWithout(e.link) : ctx.e1;
  const double supportHeight = ctx.supportPolygonOf(remaining, hull_);
  Eigen::Vector3d vel;
  const Eigen::Vector3d c = ctx.comNow(ctx.comEntities(ctx.balance.robotOnly), &vel);
  const double margin = polygonMargin(hull_, c.head<2>());
  const double needed = std::min(o.margin, 0.5 * polygonMargin(hull_, polygonCentroid(hull_)));
  // Not waiting for a CoM drifting inwards to stop: the contact being removed may be what
  // props the robot up meanwhile (a hand on a box on a table), longer than it can.
  const bool ready =
      comReadyForRemoval(hull_, c, vel, c.z() - supportHeight,
                         ctx.world.entity(ctx.robot).model().gravity().norm(), needed, o.speed);
  const int held = e.pair == ContactPair::RobotObject ? ctx.world.entityId(e.object) : -1;
  const bool unloaded = held < 0 || !unload_ || ctx.springTorque(held) <= o.unloadTorque;
  if (ready && unloaded) {
    // Lifting an object off the environment leaves the robot its supports, and the check
    // knows the robot alone: only a support or a grasp let go of is checked.
    if (e.pair != ContactPair::ObjectEnvironment) checkStatics(ctx, remaining);
    unload_.reset();
    unloadContact(ctx);
  } else if (elapsed(ctx) > o.timeout) {
    std::string why =
        fmt::format("the CoM did not reach the next support polygon in {:.1f} s (margin {:.1f} mm)",
                    o.timeout, 1000 * margin);
    if (!unloaded)
      why += fmt::format(", or {} was not eased back (spring torque {:.1f} N m)", e.object,
                         ctx.springTorque(held));
    fail(ctx, "timeout", why);
  }
}

void BreakContactTransition::checkStatics(FsmContext& ctx,
                                          const std::vector<std::string>& supports) {
  const auto [worst, ratio] = ctx.staticsWorst(supports, tau_);
  if (worst < 0 || ratio <= kStaticsWarnRatio) return;
  const Model& m = ctx.world.entity(ctx.robot).model();
  TransitionRecord r = record(
      TransitionPhase::Release, "statics",
      fmt::format("on {{{}}} alone, this posture needs {:.0f} N m at {} at rest ({:.0f} % of "
                  "its {:.0f} N m limit)",
                  fmt::join(supports, ", "), std::abs(tau_[worst]), m.dofName(worst), 100 * ratio,
                  m.effortLimit()[worst]));
  r.supports = supports;
  r.subject = m.dofName(worst);
  r.value = std::abs(tau_[worst]);
  r.unit = "N m";
  ctx.record(std::move(r));
}

std::optional<int> BreakContactTransition::findContact(const FsmContext& ctx) const {
  const ContactEvent& e = event_;
  const World& w = ctx.world;
  const int a = w.entityId(ctx.entityOf(e, false)), b = w.entityId(ctx.entityOf(e, true));
  for (int i = 0; i < static_cast<int>(w.contacts().size()); ++i) {
    const Contact& c = w.contact(i);
    if (c.entityA == a && c.entityB == b &&
        w.entity(a).model().surface(c.surfaceA).name == e.firstSurface())
      return i;
  }
  return std::nullopt;
}

void BreakContactTransition::unloadContact(FsmContext& ctx) {
  World& w = ctx.world;
  const std::optional<int> c = findContact(ctx);
  const double duration = ctx.options.removal.unloadTime;
  const std::optional<int> block = c ? ctx.qp.layout().forceBlock(*c) : std::nullopt;
  const Eigen::VectorXd& x = ctx.qp.solution().x;
  if (!(duration > 0) || !block || x.size() != ctx.qp.layout().size()) {
    release(ctx);
    return;
  }
  // From the largest generator weight the QP gives it now (the bound does not bind at
  // first) down to zero: the remaining contacts take the load over meanwhile.
  const VariableBlock& f = ctx.qp.layout().block(*block);
  const double from = std::max(x.segment(f.offset, f.size).maxCoeff(), 0.0);
  w.rampContactWeights(*c, from, 0.0, duration, false);
  if (w.contact(*c).minNormalForce > 0) ctx.setLeastForce(*c, 0.0);
  // The one hand left on an object cannot squeeze it alone: its least force goes too.
  const Contact& released = w.contact(*c);
  std::vector<int> others;
  for (int i = 0; i < static_cast<int>(w.contacts().size()); ++i)
    if (i != *c && w.contact(i).entityA == released.entityA &&
        w.contact(i).entityB == released.entityB && w.contact(i).kind == ContactKind::Unilateral)
      others.push_back(i);
  if (event_.pair == ContactPair::RobotObject && others.size() == 1) {
    if (w.contact(others[0]).minNormalForce > 0) ctx.setLeastForce(others[0], 0.0);
    // ... and its anchor comes back out of the object over the same time (easePartnerAnchor).
    partner_ = others[0];
  }
  unloadStart_ = w.time();
  unloading_ = true;
  // A hand letting go stops following the human meanwhile: its tracking error, held off by
  // the contact, would otherwise pull it away at full weight the tick the contact goes.
  if (event_.pair == ContactPair::RobotObject) ctx.tracking.set(ctx, event_.link, false, duration);
  phase_ = TransitionPhase::Release;
  state_ = fmt::format("unloading {}", moving());
  TransitionRecord r =
      record(TransitionPhase::Release, "unloading",
             fmt::format("driving the load of {} to zero over {:.2f} s (from {:.1f} N per "
                         "generator)",
                         released.name, duration, from));
  r.subject = released.name;
  r.value = duration;
  r.unit = std::string("s");  // (a literal here trips GCC 12's -Wrestrict false positive)
  ctx.record(std::move(r));
}

void BreakContactTransition::easePartnerAnchor(FsmContext& ctx) {
  if (partner_ < 0) return;
  const double duration = ctx.options.removal.unloadTime;
  const double s = std::clamp((ctx.world.time() - unloadStart_) / duration, 0.0, 1.0);
  const double depth = ctx.options.gripDepth;
  ctx.world.shiftContactAnchor(partner_, Eigen::Vector3d(0, 0, -(s * depth - anchorEased_)));
  anchorEased_ = s * depth;
}

bool BreakContactTransition::relax(FsmContext& ctx) {
  if (!unloading_) return false;
  // The contact still holds what it touches in place while its load comes off (an object on
  // the floor cannot move yet): when the rest cannot carry that, the QP has no solution.
  const std::optional<int> c = findContact(ctx);
  if (c && event_.pair == ContactPair::ObjectEnvironment) {
    refuseLift(ctx, *c);
    return true;
  }
  // A hand or a foot: the gentle unloading gives way to the removal.
  const double left = c ? ctx.world.contact(*c).maxGeneratorWeight : 0.0;
  TransitionRecord r =
      record(TransitionPhase::Release, "unload-cut-short",
             fmt::format("the QP failed {:.2f} s into the unloading ({:.1f} N per generator left): "
                         "released now",
                         ctx.world.time() - unloadStart_, left));
  r.subject = c ? ctx.world.contact(*c).name : std::string();
  r.value = ctx.world.time() - unloadStart_;
  r.unit = std::string("s");
  ctx.record(std::move(r));
  release(ctx);
  return true;
}

void BreakContactTransition::refuseLift(FsmContext& ctx, int c) {
  // The robot cannot hold the object's weight with what is still on the floor taken away:
  // lifting it would drop it (and pull the robot over). The object stays where it is, its
  // contact carrying what it did, and the run stops saying what limits the robot.
  World& w = ctx.world;
  const Contact& contact = w.contact(c);
  const double left = contact.maxGeneratorWeight * contact.numGenerators();
  const Entity& object = w.entity(w.entityId(event_.object));
  const double weight = object.mass() * object.model().gravity().norm();
  w.freeContactWeights(c);
  unloading_ = false;
  const std::string& failure = ctx.qp.lastReport().failure;
  const std::size_t rows = failure.find("offending rows: ");
  const std::size_t torque = failure.find("torque_limits[");
  TransitionRecord r = record(
      TransitionPhase::Release, "cannot-lift",
      fmt::format("the robot cannot carry {} ({:.1f} kg, {:.0f} N): the QP had no solution with "
                  "at most {:.0f} N of it left on {} ({}); not lifted",
                  object.name(), object.mass(), weight, left, contact.name,
                  rows == std::string::npos ? failure : failure.substr(rows)));
  // The first joint torque limit the QP names, when it names one.
  if (torque != std::string::npos) {
    const std::size_t slash = failure.find('/', torque), end = failure.find(']', torque);
    if (slash != std::string::npos && end != std::string::npos && slash < end)
      r.subject = failure.substr(slash + 1, end - slash - 1);
  }
  r.value = weight - left;
  r.unit = std::string("N");
  ctx.fail(std::move(r));
}

void BreakContactTransition::release(FsmContext& ctx) {
  const ContactEvent& e = event_;
  World& w = ctx.world;
  unloading_ = false;
  const int a = w.entityId(ctx.entityOf(e, false)), b = w.entityId(ctx.entityOf(e, true));
  phase_ = TransitionPhase::Release;
  const std::optional<int> found = findContact(ctx);
  if (found)
    w.removeContact(*found);
  else
    ctx.record(record(TransitionPhase::Release, "no-such-contact",
                      "no such contact in the world (ignored)"));
  const bool retreat = ctx.options.approach.standoff > 0 && w.entity(a).inQp();
  if (e.pair == ContactPair::RobotEnvironment) {
    FsmContext::move(e.link, &ctx.e1, &ctx.e2);
    ctx.tracking.markBreak(ctx, e.link);
  } else if (e.pair == ContactPair::RobotObject) {
    FsmContext::move(e.link, &ctx.e3, &ctx.e2);
    ctx.tracking.set(ctx, e.link, false, ctx.options.removal.unloadTime);
  }
  if (retreat)
    beginRetreat(ctx);
  else if (e.pair != ContactPair::ObjectEnvironment)
    ctx.tracking.set(ctx, e.link, true, ctx.options.removal.unloadTime);
  if (e.pair == ContactPair::RobotObject) letGoOfObject(ctx, b);
  ctx.balance.override.reset();
  if (ctx.balance.robotOnly || e.pair == ContactPair::RobotObject) {
    ctx.balance.robotOnly = false;
    ctx.balance.rebuild(ctx, false);
  }
  if (retreat) {
    state_ = fmt::format("retreating {}", moving());
    restartClock(ctx);
    enter(ctx, TransitionPhase::Retreat, "released", "contact removed, lifting off");
    return;
  }
  finish(ctx);
}

void BreakContactTransition::beginRetreat(FsmContext& ctx) {
  // Lift off along the normal first: dragging a sole or a palm sideways while it still
  // touches pushes the robot (or the object) around. An object lifted off the floor goes
  // straight up and level, too: in the plan it is free at once, and the balance would
  // otherwise drag it along the floor towards the feet. Off the environment (floor, table)
  // the surface keeps its place within it, not the surface's centre.
  const ContactEvent& e = event_;
  const std::string first = ctx.entityOf(e, false), second = ctx.entityOf(e, true);
  const bool offEnvironment =
      ctx.world.entity(ctx.world.entityId(second)).kind() == EntityKind::Environment;
  const FsmApproachOptions& o = ctx.options.approach;
  Vector6d dims;
  if (offEnvironment)
    dims << 0, 0, 1, 1, 1, 0;
  else
    dims << 1, 1, 1, 1, 1, 0.1;
  retreat_ = ctx.addTask<SurfaceTransformTask>({.name = "retreat_" + moving(),
                                                .entity = first,
                                                .surface = e.firstSurface(),
                                                .targetEntity = second,
                                                .targetSurface = e.secondSurface(),
                                                .weight = o.weight,
                                                .stiffness = o.stiffness,
                                                .offset = o.standoff,
                                                .dimensions = dims});
  ctx.fades.fadeIn(*retreat_, o.weight, ctx.time, ctx.options.removal.unloadTime);
  if (!offEnvironment) return;
  Vector6d xy;
  xy << 1, 1, 0, 0, 0, 0;
  hold_ = ctx.addTask<TransformTask>({.name = "hold_" + moving(),
                                      .entity = first,
                                      .frame = e.firstSurface(),
                                      .weight = o.weight,
                                      .stiffness = o.stiffness,
                                      .dimensions = xy,
                                      .components = TransformTaskConfig::Components::Position});
  ctx.fades.fadeIn(*hold_, o.weight, ctx.time, ctx.options.removal.unloadTime);
}

void BreakContactTransition::letGoOfObject(FsmContext& ctx, int b) {
  World& w = ctx.world;
  bool stillHeld = false;
  std::vector<int> remaining;
  for (int i = 0; i < static_cast<int>(w.contacts().size()); ++i) {
    const Contact& c = w.contact(i);
    if (c.entityA != ctx.robot || c.entityB != b) continue;
    stillHeld = true;
    if (c.kind == ContactKind::Unilateral) remaining.push_back(i);
  }
  // One hand left cannot squeeze: drop its least grip and its anchor depth.
  if (remaining.size() == 1) {
    w.setContactMinNormalForce(remaining[0], 0.0);
    // What the unloading did not already move back (all of it without one).
    w.shiftContactAnchor(remaining[0],
                         Eigen::Vector3d(0, 0, -(ctx.options.gripDepth - anchorEased_)));
  }
  if (!stillHeld)
    ctx.comObjects.erase(std::remove(ctx.comObjects.begin(), ctx.comObjects.end(), b),
                         ctx.comObjects.end());
  // A released articulated object (a door) leaves the plan where it is: nothing acts on it
  // there any more, and its spring would swing the planned leaf, and the retreat's target on
  // its handle, away from the real one.
  Entity& o = w.entity(b);
  if (!stillHeld && o.kind() == EntityKind::Articulated && o.inQp()) {
    o.assignState(o.q(), Eigen::VectorXd::Zero(o.nv()));
    o.setInQp(false);
    w.touch();
  }
}

void BreakContactTransition::retreat(FsmContext& ctx) {
  const Eigen::VectorXd& err = retreat_->error();
  if (err.size() >= 6 && std::abs(err[2]) < 0.25 * ctx.options.approach.standoff) {
    // Tracking takes over from the retreat over the unload time.
    const double fade = ctx.options.removal.unloadTime;
    ctx.fades.fadeOut(std::move(retreat_), ctx.time, fade);
    ctx.fades.fadeOut(std::move(hold_), ctx.time, fade);
    if (event_.pair != ContactPair::ObjectEnvironment)
      ctx.tracking.set(ctx, event_.link, true, fade);
    finish(ctx);
  } else if (elapsed(ctx) > ctx.options.approach.timeout) {
    fail(ctx, "timeout",
         fmt::format("the link did not lift off its surface in {:.1f} s{}",
                     ctx.options.approach.timeout, ctx.jointsAtLimits()));
  }
}

void BreakContactTransition::teardown(FsmContext&) {
  unload_.reset();
  retreat_.reset();
  hold_.reset();
}

}  // namespace mrqp

#include "mrqp/fsm/retargeting_fsm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"

namespace mrqp {
namespace {

std::string names(const std::vector<int>& ids, const World& w) {
  std::string out;
  for (int i : ids) out += (out.empty() ? "" : ", ") + w.entity(i).name();
  return out;
}

}  // namespace

RetargetingFsm::RetargetingFsm(World& world, MultiRobotQp& controller,
                               const PluginRegistry& registry, int robot, HumanMotion motion,
                               ContactEventFile events, RetargetMap map, FsmOptions options)
    : ctx_(world, controller, registry, robot, std::move(map), std::move(options)),
      scheduler_(std::move(motion), std::move(events), ctx_.options.speed, ctx_.options.settleTime,
                 ctx_.options.liveTimeout) {
  if (scheduler_.motion().frames().empty())
    throw Error("retargeting: the demonstration has no frames");
}

RetargetingFsm::~RetargetingFsm() = default;

void RetargetingFsm::setLiveSource(std::unique_ptr<MocapSource> source, double startTime) {
  scheduler_.setLiveSource(std::move(source), startTime);
}

const std::string& RetargetingFsm::state() const {
  static const std::string tracking = "tracking", finished = "finished";
  if (transition_ && !transition_->state().empty()) return transition_->state();
  return finished_ ? finished : tracking;
}

void RetargetingFsm::start() {
  scheduler_.motion().sample(0.0, ctx_.frame);
  ctx_.ahead = ctx_.frame;
  Entity& r = ctx_.world.entity(ctx_.robot);
  const Model& m = r.model();
  std::map<std::string, SE3> poses;
  for (const auto& l : ctx_.map.links()) poses[l.surface] = ctx_.robotSurfacePose(l.surface);
  std::vector<Eigen::Matrix3d> bodies;
  for (const auto& b : ctx_.map.bodies()) {
    forwardKinematics(m, r.data(), r.q());
    bodies.push_back(updateFramePlacement(m, r.data(), m.frameId(b.frame)).rotation());
  }
  centerOfMass(m, r.data(), r.q());
  ctx_.map.calibrate(ctx_.frame, poses, m.hasFloatingBase() ? r.q()[2] : 0.0, r.data().com().z(),
                     bodies);
  ctx_.tracking.addBodies(ctx_);
  // The initial partition from the world's contacts: supports on the environment (E1),
  // surfaces on objects (E3), the other mapped surfaces free (E2).
  for (const Contact& c : ctx_.world.contacts()) {
    if (c.entityA != ctx_.robot) continue;
    const std::string s = m.surface(c.surfaceA).name;
    const Entity& other = ctx_.world.entity(c.entityB);
    if (other.kind() == EntityKind::Environment) {
      ctx_.e1.push_back(s);
      continue;
    }
    ctx_.e3.push_back(s);
    if (other.kind() == EntityKind::Object &&
        std::find(ctx_.comObjects.begin(), ctx_.comObjects.end(), c.entityB) ==
            ctx_.comObjects.end())
      ctx_.comObjects.push_back(c.entityB);
  }
  for (const std::string& s : ctx_.map.tracked())
    if (!FsmContext::contains(ctx_.e1, s) && !FsmContext::contains(ctx_.e3, s))
      ctx_.e2.push_back(s);
  ctx_.world.updateDynamics();
  ctx_.balance.reference = ctx_.comNow(ctx_.comEntities(false), nullptr);
  ctx_.balance.rebuild(ctx_, false);
  for (const std::string& s : ctx_.e2) ctx_.tracking.set(ctx_, s, true);
  for (const std::string& s : ctx_.e3) ctx_.tracking.set(ctx_, s, true);
  ctx_.tracking.phases.push_back({"start", 0, 0, {}});
  TransitionRecord rec;
  rec.supports = ctx_.e1;
  rec.reason = "started";
  rec.text =
      fmt::format("start: E1 = {{{}}}, E2 = {{{}}}, E3 = {{{}}}; scale {:.3f}; CoM of {}",
                  fmt::join(ctx_.e1, ", "), fmt::join(ctx_.e2, ", "), fmt::join(ctx_.e3, ", "),
                  ctx_.map.scale(), names(ctx_.comEntities(false), ctx_.world));
  ctx_.record(std::move(rec));
}

void RetargetingFsm::beginDue() {
  while (!transition_ && !ctx_.failed()) {
    const ContactEvent* e = scheduler_.due(ctx_.demoTime);
    if (!e) return;
    transition_ = makeTransition(*e, scheduler_.nextId());
    ctx_.current = &transition_->event();
    transition_->start(ctx_);
    if (transition_->done()) endTransition();
  }
}

void RetargetingFsm::endTransition() {
  std::vector<FsmPhase>& phases = ctx_.tracking.phases;
  if (!phases.empty()) phases.back().end = ctx_.time;
  phases.push_back(
      {fmt::format("after {}", transition_->event().describe()), ctx_.time, ctx_.time, {}});
  ctx_.current = nullptr;
  scheduler_.advance();
  transition_->teardown(ctx_);
  transition_.reset();
}

void RetargetingFsm::play(double dt) {
  ctx_.demoTime = scheduler_.play(ctx_.demoTime, dt);
  if (!scheduler_.finished()) return;
  finished_ = true;
  if (!ctx_.tracking.phases.empty()) ctx_.tracking.phases.back().end = ctx_.time;
  TransitionRecord rec;
  rec.kind = TransitionKind::Finish;
  rec.phase = TransitionPhase::Done;
  rec.reason = "completed";
  rec.supports = ctx_.e1;
  rec.text = "demonstration finished";
  ctx_.record(std::move(rec));
}

bool RetargetingFsm::relax() {
  bool relaxed = transition_ && transition_->relax(ctx_);
  // A contact still loading caps what it carries: the cap goes now.
  for (const std::string& name : ctx_.world.endLoadRamps()) {
    TransitionRecord r;
    r.kind = TransitionKind::MakeContact;
    r.phase = TransitionPhase::Note;
    r.reason = "load-ramp-ended";
    r.contact = name;
    r.subject = name;
    r.text =
        fmt::format("the QP failed while {} was being loaded: its load is not capped now", name);
    ctx_.record(std::move(r));
    relaxed = true;
  }
  return relaxed;
}

void RetargetingFsm::update(double dt) {
  ctx_.time += dt;
  ctx_.fades.update(ctx_.qp, ctx_.time);
  if (ctx_.failed()) return;
  if (scheduler_.isLive()) {
    const std::string silent = scheduler_.pollLive(dt, ctx_.demoTime);
    if (!silent.empty()) {
      TransitionRecord rec;
      rec.reason = "live-timeout";
      rec.text = silent;
      ctx_.fail(std::move(rec));
      return;
    }
  }
  if (!finished_) {
    if (!transition_) {
      beginDue();
      if (!transition_) play(dt);
    } else {
      transition_->run(ctx_);
      if (transition_->done()) endTransition();
    }
  }
  const bool moving = !transition_ && !finished_;
  const HumanMotion& motion = scheduler_.motion();
  motion.sample(ctx_.demoTime, ctx_.frame);
  const double h = std::max(dt * ctx_.options.speed, 1e-4);
  if (moving) motion.sample(std::min(ctx_.demoTime + h, motion.duration()), ctx_.ahead);
  ctx_.tracking.update(ctx_, moving, dt);
  ctx_.balance.update(ctx_, dt, ctx_.frame);
}

namespace {

// The source's whole recording, or, for a live source, its first frame (the calibration
// needs one: the sender is waited for).
HumanMotion firstMotion(const ConfigNode& n, MocapSource& source, double timeout,
                        double& liveStart) {
  if (!source.isLive()) return readAll(source);
  auto first = source.next(timeout);
  if (!first)
    n["source"].fail(
        fmt::format("live mocap '{}': no frame within {:.0f} s (is the sender "
                    "running?)",
                    source.info().name, timeout));
  liveStart = first->time;
  first->time = 0;
  return HumanMotion(source.info().name, source.info().frameRate, {*first});
}

// Every robot surface the map retargets follows a segment the demonstration has (a BVH mapping
// that leaves out LeftHand made the robot's hand follow a segment nobody recorded).
void checkSegments(const ConfigNode& n, const HumanMotion& motion, const RetargetMap& map) {
  if (motion.frames().empty()) return;
  const HumanFrame& first = motion.frames().front();
  for (const RetargetMap::Link& l : map.links()) {
    const Segment s = map.human().contactInSegment(l.humanFrame).first;
    if (!first.has(s))
      n["source"].fail(fmt::format(
          "the demonstration has no {} segment, which the retargeting map's {} follows (add it "
          "to the source's mapping, or leave {} out of the map)",
          segmentName(s), l.surface, l.surface));
  }
  for (const RetargetMap::BodyLink& b : map.bodies())
    if (!first.has(b.segment))
      n["source"].fail(
          fmt::format("the demonstration has no {} segment, which the retargeting "
                      "map's body {} follows (add it to the source's mapping)",
                      segmentName(b.segment), b.frame));
}

// The surface `surface` of entity `entity` exists (empty: the entity's only surface).
void checkSurface(const ContactEvent& e, const World& world, const std::string& entity,
                  const std::string& surface) {
  const std::optional<int> id = world.findEntity(entity);
  if (!id || surface.empty()) return;
  const Model& model = world.entity(*id).model();
  if (model.findSurface(surface)) return;
  std::string names;
  for (const auto& s : model.surfaces()) names += (names.empty() ? "" : ", ") + s.name;
  throw ConfigError(fmt::format("{}: {} has no surface '{}' for this contact event (surfaces: {})",
                                e.location, entity, surface, names));
}

// (first entity, its surface, second entity): what the FSM's make and break look a contact up by.
using ContactKey = std::tuple<std::string, std::string, std::string>;

ContactKey keyOf(const ContactEvent& e, const std::string& robot) {
  switch (e.pair) {
    case ContactPair::RobotEnvironment:
      return {robot, e.link, e.environment};
    case ContactPair::RobotObject:
      return {robot, e.link, e.object};
    case ContactPair::ObjectEnvironment:
      break;
  }
  return {e.object, e.surface, e.environment};
}

// Every event names a surface the robot has and entities and surfaces the scenario has, and
// no event makes a contact that already holds at that point of the sequence (it would fail
// only when the run reaches it).
void checkEvents(const ContactEventFile& events, const World& world, int robotId) {
  const Model& robot = world.entity(robotId).model();
  const std::string& robotName = world.entity(robotId).name();
  std::map<ContactKey, std::string> holding;  // -> where it was made
  for (const Contact& c : world.contacts())
    holding[{world.entity(c.entityA).name(),
             world.entity(c.entityA).model().surface(c.surfaceA).name,
             world.entity(c.entityB).name()}] = "at the start of the scenario";
  for (const ContactEvent& e : events.initial) holding[keyOf(e, robotName)] = e.location;
  for (const ContactEvent& e : events.events) {
    if (e.pair != ContactPair::ObjectEnvironment && !robot.findSurface(e.link))
      throw ConfigError(fmt::format("{}: the robot has no surface '{}' for this contact event",
                                    e.location, e.link));
    for (const std::string& ent : {e.object, e.environment})
      if (!ent.empty() && !world.findEntity(ent))
        throw ConfigError(fmt::format("{}: the scenario has no entity '{}' (add it under objects:)",
                                      e.location, ent));
    if (e.pair == ContactPair::RobotEnvironment) checkSurface(e, world, e.environment, e.surface);
    if (e.pair == ContactPair::RobotObject) checkSurface(e, world, e.object, e.surface);
    if (e.pair == ContactPair::ObjectEnvironment) {
      checkSurface(e, world, e.object, e.surface);
      checkSurface(e, world, e.environment, e.environmentSurface);
    }
    const ContactKey key = keyOf(e, robotName);
    if (!e.isMake()) {
      holding.erase(key);
    } else if (auto it = holding.find(key); it != holding.end()) {
      throw ConfigError(
          fmt::format("{}: '{}' makes a contact that already holds (made {}); "
                      "break it first",
                      e.location, e.describe(), it->second));
    } else {
      holding[key] = e.location;
    }
  }
}

// A robot stance contact (a foot the robot starts on) that the demonstration does not start
// with (a walk recorded mid-stride, a dance starting on one leg): the robot lifts it first,
// as the demonstration's first event at its start, the FSM moving the CoM over the rest.
void reconcileStance(ContactEventFile& events, const World& world, int robotId) {
  const std::string& robotName = world.entity(robotId).name();
  std::set<ContactKey> initial;
  for (const ContactEvent& e : events.initial) initial.insert(keyOf(e, robotName));
  const bool demoStands = std::any_of(events.initial.begin(), events.initial.end(), [](auto& e) {
    return e.pair == ContactPair::RobotEnvironment;
  });
  if (!demoStands) return;  // the demonstration's start gives no stance to reconcile with
  std::vector<ContactEvent> lifts;
  for (const Contact& c : world.contacts()) {
    if (c.entityA != robotId || world.entity(c.entityB).kind() != EntityKind::Environment) continue;
    ContactEvent e;
    e.time = events.events.empty() ? 0.0 : std::min(0.0, events.events.front().time);
    e.type = ContactEventType::Break;
    e.pair = ContactPair::RobotEnvironment;
    e.link = world.entity(robotId).model().surface(c.surfaceA).name;
    e.environment = world.entity(c.entityB).name();
    if (initial.count(keyOf(e, robotName))) continue;
    e.location = fmt::format(
        "the robot's stance ({} on {}, which the demonstration does not start with: lifted "
        "first)",
        e.link, e.environment);
    lifts.push_back(std::move(e));
  }
  events.events.insert(events.events.begin(), lifts.begin(), lifts.end());
}

}  // namespace

std::unique_ptr<RetargetingFsm> loadRetargeting(const ConfigNode& n, World& world,
                                                MultiRobotQp& controller, PluginRegistry& registry,
                                                int robot) {
  const FsmOptions o = fsmOptionsBinding().load(n);
  auto source = registry.createMocapSource(n.required("source"));
  double liveStart = 0;
  HumanMotion motion = firstMotion(n, *source, o.liveTimeout, liveStart);
  ContactEventFile events;
  try {
    events = loadContactEventFile(n.resolvePath(o.events));
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    n["events"].fail(e.what());
  }
  const Model& rmodel = world.entity(robot).model();
  RetargetMap map = RetargetMap::loadFile(n.resolvePath(o.retargeting), rmodel);
  checkSegments(n, motion, map);
  reconcileStance(events, world, robot);
  checkEvents(events, world, robot);
  auto fsm = std::make_unique<RetargetingFsm>(world, controller, registry, robot, std::move(motion),
                                              std::move(events), std::move(map), o);
  if (source->isLive()) fsm->setLiveSource(std::move(source), liveStart);
  return fsm;
}

}  // namespace mrqp

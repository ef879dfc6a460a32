/// @file
/// Registers the "kinematic" contact-event detector: it proposes the contact events of a
/// demonstration from the motion of the human's contact frames (soles, palms, grips) and the
/// scene's surfaces, tracking the objects the hands move. docs/mocap.md describes the rules.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "mrqp/config/schema.hpp"
#include "mrqp/error.hpp"
#include "mrqp/mocap/event_detector.hpp"
#include "mrqp/mocap/human_model.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace {

using Eigen::Vector3d;
using mrqp::ContactEvent;
using mrqp::ContactEventFile;
using mrqp::ContactEventType;
using mrqp::ContactPair;
using mrqp::SceneEntity;
using mrqp::SceneSurface;
using mrqp::SE3;

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// Thresholds of the detector (docs/mocap.md, "Detecting contact events").
struct Params {
  double height = 0.02;       // m: a contact makes within this distance of a surface...
  double speed = 0.1;         // m/s: ... when the link is slower than this
  double minDuration = 0.1;   // s: a change must last this long to count
  double hysteresis = 1.5;    // a contact breaks beyond hysteresis * height or * speed
  double onsetSpeed = 0.02;   // m/s: events are dated when the link is at rest
  double maxTilt = 0.5;       // rad: sole/palm normal against the surface normal
  double gripWidth = 0.06;    // m: surfaces narrower than this are grasped by grippers
  double speedWindow = 0.05;  // s: links' speeds are taken over this window (centred)
  double minFlight = 0.3;     // s: a shorter time with no support is the detector's lag
};

// The robot's supports over the events (robot-environment contacts): every interval with
// none. A gap shorter than minFlight is the detector's lag between a foot coming down and
// the other lifting (a step): the break is moved just after the make that ends it. Longer
// ones are flight phases, said in the notes with their times (a robot cannot follow them).
void closeSupportGaps(ContactEventFile& out, double minFlight) {
  auto support = [](const ContactEvent& e) { return e.pair == ContactPair::RobotEnvironment; };
  int count = static_cast<int>(std::count_if(out.initial.begin(), out.initial.end(), support));
  for (std::size_t i = 0; i < out.events.size(); ++i) {
    const ContactEvent& e = out.events[i];
    if (!support(e)) continue;
    count += e.type == ContactEventType::Make ? 1 : -1;
    if (count > 0 || e.type != ContactEventType::Break) continue;
    std::size_t j = i + 1;
    while (j < out.events.size() &&
           !(support(out.events[j]) && out.events[j].type == ContactEventType::Make))
      ++j;
    const double end = j < out.events.size() ? out.events[j].time : -1;
    if (end >= 0 && end - e.time < minFlight) {
      ContactEvent moved = e;
      moved.time = end;
      out.events.insert(out.events.begin() + static_cast<std::ptrdiff_t>(j) + 1, moved);
      out.events.erase(out.events.begin() + static_cast<std::ptrdiff_t>(i));
      --i;
      ++count;  // the break now comes after the make: support never drops to none
      continue;
    }
    out.notes.push_back(
        end >= 0 ? fmt::format("flight phase from {:.3f} to {:.3f} s: no foot or hand on the "
                               "environment for {:.2f} s (a robot cannot follow it; mrqp run "
                               "refuses it at that break)",
                               e.time, end, end - e.time)
                 : fmt::format("from {:.3f} s to the end the human touches no environment "
                               "surface (a robot cannot follow it)",
                               e.time));
  }
}

// A boolean that changes only when its raw value stays changed for minDuration; the change
// is dated at the first frame of the run.
class Debounced {
 public:
  void reset(bool state) {
    state_ = state;
    pending_ = false;
  }
  bool state() const { return state_; }
  // Feeds frame `i` (time t); returns the first frame of the run when the state flips now.
  std::optional<std::size_t> update(bool raw, std::size_t i, double t,
                                    const std::vector<double>& times, double minDuration) {
    if (raw == state_) {
      pending_ = false;
      return std::nullopt;
    }
    if (!pending_) {
      pending_ = true;
      start_ = i;
    }
    if (t - times[start_] + 1e-9 < minDuration) return std::nullopt;
    state_ = raw;
    pending_ = false;
    return start_;
  }

 private:
  bool state_ = false;
  bool pending_ = false;
  std::size_t start_ = 0;
};

// The nearest any link came to an environment surface (for the error when none touched).
struct Closest {
  double distance = std::numeric_limits<double>::infinity();
  double time = 0;
  std::string link, entity;
  void update(double d, double t, const std::string& l, const std::string& e) {
    if (d < distance) distance = d, time = t, link = l, entity = e;
  }
};

// A recording in which nothing touches anything is a mapping (or a scene) that does not fit
// the recording: said with how near the nearest link came.
mrqp::DataError noContact(const mrqp::HumanMotion& motion, const Closest& c) {
  return mrqp::DataError(fmt::format(
      "{}: no contact found: no sole or palm ever comes to rest on a surface of the scene "
      "(nearest: {} {:.3f} m from {} at {:.2f} s); check the mapping's orientation offsets "
      "(calibration, rpy) and floor, or the scene (mrqp mocap-info prints the soles' and palms' "
      "heights over time)",
      motion.name(), c.link.empty() ? "no link" : c.link, c.distance, c.entity, c.time));
}

// The robot surfaces the detector watches, in robotSurfaceNames() order.
enum class LinkKind { Sole, Palm, Grip };
struct Link {
  std::string name;
  LinkKind kind;
  int twin = -1;           // the other contact frame of the same hand (palm <-> grip)
  std::vector<SE3> poses;  // contact frame per motion frame
};

// Each link's speed at every frame, over a window centred on it (real recordings jitter by
// millimetres per frame: one frame's difference reads 0.1-0.3 m/s on a foot at rest).
std::vector<std::vector<double>> linkSpeeds(const std::vector<Link>& links,
                                            const std::vector<double>& times, double window) {
  const std::size_t n = times.size();
  const double rate = n > 1 ? static_cast<double>(n - 1) / std::max(1e-9, times.back()) : 1.0;
  const std::size_t k =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(window * rate / 2)));
  std::vector<std::vector<double>> out(links.size(), std::vector<double>(n, 0.0));
  for (std::size_t l = 0; l < links.size(); ++l)
    for (std::size_t i = 1; i < n; ++i) {
      const std::size_t a = i >= k ? i - k : 0, b = std::min(n - 1, i + k);
      out[l][i] = (links[l].poses[b].translation() - links[l].poses[a].translation()).norm() /
                  std::max(1e-9, times[b] - times[a]);
    }
  return out;
}

// What an object is doing.
enum class ObjectMode { Resting, Carried };
struct ObjectTrack {
  const SceneEntity* entity = nullptr;
  bool door = false;
  SE3 pose;          // estimated pose (door: the hinge frame, with `angle`)
  double angle = 0;  // door leaf angle
  ObjectMode mode = ObjectMode::Resting;
  SE3 restPose;      // pose when resting (it follows grasping hands only upward from here)
  int carrier = -1;  // link carrying it
  SE3 carrierRel;    // object pose in the carrier's frame
  SE3 previousPose;  // pose and angle at the frame before, for speeds in its frame
  double previousAngle = 0;
  std::vector<Vector3d> speedHistory;  // velocity of the object's origin per frame
  double holderSpeed = 0;              // fastest hand holding it now (m/s)
};

// One (link, entity surface) or (object surface, environment surface) pair and its state.
struct PairTrack {
  ContactPair pair = ContactPair::RobotEnvironment;
  int link = -1;    // robot-* pairs
  int object = -1;  // index in objects (robot-object, object-environment)
  std::string objectName;
  int entity = -1;  // the scene entity of `surface` (robot-*) or the environment
  const SceneSurface* surface = nullptr;     // robot-*: the entity's; object-env: object's
  const SceneSurface* envSurface = nullptr;  // object-environment: the environment's
  Debounced on;
  Vector3d gripLocal = Vector3d::Zero();  // robot-object: link position in the object frame
  Vector3d upRef = Vector3d::Zero();      // robot-object: link position when following began
  std::vector<double> activity;           // per frame: the speed that dates a break
  std::size_t madeAt = 0;                 // frame of the last make
  std::size_t undated = kNone;            // its event in `found` while it waits for rest
};

double rectangleDistance(const Vector3d& p, const SE3& s, const Eigen::Vector2d& size) {
  const Vector3d q = s.actInvPoint(p);
  const double dx = std::max(0.0, std::abs(q.x()) - size.x() / 2);
  const double dy = std::max(0.0, std::abs(q.y()) - size.y() / 2);
  return std::sqrt(dx * dx + dy * dy + q.z() * q.z());
}

double wrapAngle(double a) {
  return std::remainder(a, 2 * std::numbers::pi);
}

class KinematicDetector final : public mrqp::ContactEventDetector {
 public:
  explicit KinematicDetector(const Params& p) : p_(p) {}

  ContactEventFile detect(const mrqp::HumanMotion& motion,
                          const mrqp::DemoScene& scene) const override {
    const auto& frames = motion.frames();
    if (frames.empty())
      throw mrqp::DataError(fmt::format("{}: the motion holds no frames", motion.name()));
    const std::size_t n = frames.size();
    std::vector<double> times(n);
    for (std::size_t i = 0; i < n; ++i) times[i] = frames[i].time - frames.front().time;

    // Contact frames of every link the recording has (a hand-less recording still has feet).
    std::vector<Link> links;
    std::vector<std::string> notes;
    for (const std::string& name : mrqp::robotSurfaceNames()) {
      const auto [segment, local] = model_.contactInSegment(name);
      const auto missing = std::count_if(frames.begin(), frames.end(),
                                         [s = segment](const auto& f) { return !f.has(s); });
      if (missing > 0) {
        notes.push_back(fmt::format(
            "{}: the motion lacks segment {} in {} of {} frames (is it in the mapping?): no "
            "contact of {} is detected",
            name, mrqp::segmentName(segment), missing, n, name));
        continue;
      }
      Link l{name,
             name.find("Foot") != std::string::npos   ? LinkKind::Sole
             : name.find("Hand") != std::string::npos ? LinkKind::Palm
                                                      : LinkKind::Grip,
             -1,
             {}};
      l.poses.reserve(n);
      for (const auto& f : frames) l.poses.push_back(f.pose(segment) * local);
      links.push_back(std::move(l));
    }
    if (links.empty())
      throw mrqp::DataError(fmt::format(
          "{}: the motion has none of the foot and hand segments contacts need", motion.name()));
    for (auto& a : links)
      for (std::size_t b = 0; b < links.size(); ++b)
        if (a.kind != LinkKind::Sole && links[b].kind != LinkKind::Sole &&
            a.name != links[b].name && a.name.substr(0, 4) == links[b].name.substr(0, 4))
          a.twin = static_cast<int>(b);

    // Objects (tracked) and every pair that may touch.
    std::vector<ObjectTrack> objects;
    std::vector<int> objectOfEntity(scene.entities.size(), -1);
    for (std::size_t e = 0; e < scene.entities.size(); ++e) {
      const SceneEntity& ent = scene.entities[e];
      if (!ent.isObject) continue;
      ObjectTrack o;
      o.entity = &ent;
      o.door = ent.shape == "door";
      o.pose = o.restPose = ent.pose;
      o.angle = ent.hingeInitial;
      o.speedHistory.assign(n, Vector3d::Zero());
      objectOfEntity[e] = static_cast<int>(objects.size());
      objects.push_back(std::move(o));
    }
    std::vector<PairTrack> pairs;
    for (std::size_t l = 0; l < links.size(); ++l)
      for (std::size_t e = 0; e < scene.entities.size(); ++e) {
        const SceneEntity& ent = scene.entities[e];
        // Soles touch the environment only; hands touch both.
        if (ent.isObject && links[l].kind == LinkKind::Sole) continue;
        for (const SceneSurface& s : ent.surfaces) {
          const bool narrow = std::min(s.size.x(), s.size.y()) < p_.gripWidth;
          if (narrow != (links[l].kind == LinkKind::Grip)) continue;
          PairTrack t;
          t.pair = ent.isObject ? ContactPair::RobotObject : ContactPair::RobotEnvironment;
          t.link = static_cast<int>(l);
          t.entity = static_cast<int>(e);
          t.object = objectOfEntity[e];
          if (ent.isObject) t.objectName = ent.name;
          t.surface = &s;
          pairs.push_back(std::move(t));
        }
      }
    for (std::size_t o = 0; o < objects.size(); ++o) {
      if (objects[o].door) continue;  // a door rests on its hinge, not on a surface
      for (std::size_t e = 0; e < scene.entities.size(); ++e) {
        const SceneEntity& env = scene.entities[e];
        if (env.isObject) continue;
        for (const SceneSurface& os : objects[o].entity->surfaces)
          for (const SceneSurface& es : env.surfaces) {
            PairTrack t;
            t.pair = ContactPair::ObjectEnvironment;
            t.object = static_cast<int>(o);
            t.objectName = objects[o].entity->name;
            t.entity = static_cast<int>(e);
            t.surface = &os;
            t.envSurface = &es;
            pairs.push_back(std::move(t));
          }
      }
    }
    for (PairTrack& t : pairs) t.activity.assign(n, 0.0);

    struct Found {
      double time;
      std::size_t order;
      ContactEvent event;
    };
    std::vector<Found> found;
    ContactEventFile out;
    out.notes = std::move(notes);
    const std::vector<std::vector<double>> speeds = linkSpeeds(links, times, p_.speedWindow);
    std::vector<double> linkSpeed(links.size(), 0.0);
    Closest closest;
    // Events are dated where the link was at rest: slower than onset_speed, or than twice its
    // jitter in a real recording (the quarter of its frames it is slowest), else the dating
    // walks back over a whole stance of millimetre noise.
    // Likewise a sole rests on the floor below `speed`, or three times its jitter (a real
    // stance foot rolls and slides by centimetres per second).
    std::vector<double> onset(links.size(), p_.onsetSpeed), rest(links.size(), p_.speed);
    for (std::size_t l = 0; l < links.size(); ++l) {
      std::vector<double> v = speeds[l];
      auto q = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 4);
      std::nth_element(v.begin(), q, v.end());
      onset[l] = std::max(p_.onsetSpeed, 2 * *q);
      rest[l] = std::max(p_.speed, 3 * *q);
    }
    auto onsetOf = [&](const PairTrack& t) {
      return t.link >= 0 ? onset[static_cast<std::size_t>(t.link)] : p_.onsetSpeed;
    };
    for (std::size_t i = 0; i < n; ++i) {
      const double dt = i > 0 ? std::max(1e-9, times[i] - times[i - 1]) : 1.0;
      for (std::size_t l = 0; l < links.size(); ++l) linkSpeed[l] = speeds[l][i];
      // 1. Where the objects are now, from the contacts committed so far.
      for (std::size_t o = 0; o < objects.size(); ++o) {
        const Vector3d before = objects[o].pose.translation();
        trackObject(static_cast<int>(o), objects[o], pairs, links, scene, i);
        if (i > 0) objects[o].speedHistory[i] = (objects[o].pose.translation() - before) / dt;
        objects[o].holderSpeed = 0;
        for (const PairTrack& t : pairs)
          if (t.pair == ContactPair::RobotObject && t.object == static_cast<int>(o) && t.on.state())
            objects[o].holderSpeed =
                std::max(objects[o].holderSpeed, linkSpeed[static_cast<std::size_t>(t.link)]);
      }
      // 2. The raw contact state of every pair.
      std::vector<bool> raw(pairs.size(), false);
      std::vector<double> makeDistance(pairs.size(), 1e9);
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        PairTrack& t = pairs[k];
        if (t.pair == ContactPair::ObjectEnvironment) {
          const ObjectTrack& o = objects[static_cast<std::size_t>(t.object)];
          const SceneEntity& env = scene.entities[static_cast<std::size_t>(t.entity)];
          const SE3 os = o.pose * t.surface->pose;
          const SE3 es = env.pose * t.envSurface->pose;
          const Vector3d q = es.actInvPoint(os.translation());
          const bool inside = std::abs(q.x()) <= t.envSurface->size.x() / 2 &&
                              std::abs(q.y()) <= t.envSurface->size.y() / 2;
          const bool facing =
              os.rotation().col(2).dot(es.rotation().col(2)) < -std::cos(p_.maxTilt);
          const double gap = std::abs(q.z());
          const double speed = o.speedHistory[i].norm();
          // A set-down object stops at once in the estimate; the hands still on it tell
          // when it really came to rest.
          t.activity[i] = t.on.state() ? std::max(speed, o.holderSpeed) : speed;
          if (t.on.state())
            raw[k] = gap < p_.hysteresis * p_.height;
          else if (inside && facing && gap < p_.height && speed < p_.speed)
            makeDistance[k] = gap;
          continue;
        }
        const Link& link = links[static_cast<std::size_t>(t.link)];
        const SceneEntity& ent = scene.entities[static_cast<std::size_t>(t.entity)];
        const SE3& c = link.poses[i];
        if (t.pair == ContactPair::RobotEnvironment) {
          t.activity[i] = linkSpeed[static_cast<std::size_t>(t.link)];
          const SE3 s = ent.pose * t.surface->pose;
          const double d = rectangleDistance(c.translation(), s, t.surface->size);
          closest.update(d, times[i], link.name, ent.name);
          if (t.on.state()) {
            const double v = rest[static_cast<std::size_t>(t.link)];
            raw[k] = d < p_.hysteresis * p_.height && t.activity[i] < p_.hysteresis * v;
          } else if (d < p_.height && t.activity[i] < rest[static_cast<std::size_t>(t.link)] &&
                     facing(link, c, s)) {
            makeDistance[k] = d;
          }
          continue;
        }
        // Robot-object: positions and speeds in the object's frame, so that a hand holding a
        // moving object is at rest on it.
        const ObjectTrack& o = objects[static_cast<std::size_t>(t.object)];
        const Vector3d now = objectFrame(o).actInvPoint(c.translation());
        const Vector3d prev =
            i > 0 ? objectFrame(o, true).actInvPoint(link.poses[i - 1].translation()) : now;
        t.activity[i] = (now - prev).norm() / dt;
        if (t.on.state()) {
          raw[k] = (now - t.gripLocal).norm() < p_.hysteresis * p_.height &&
                   t.activity[i] < p_.hysteresis * p_.speed;
        } else {
          const SE3 s = objectFrame(o) * t.surface->pose;
          const double d = link.kind == LinkKind::Grip
                               ? (c.translation() - s.translation()).norm()
                               : rectangleDistance(c.translation(), s, t.surface->size);
          if (d < p_.height && t.activity[i] < p_.speed && facing(link, c, s)) makeDistance[k] = d;
        }
      }
      // A link (or hand) and an object make one new contact at a time: the nearest surface.
      std::vector<bool> linkBusy(links.size(), false);
      std::vector<bool> objectBusy(objects.size(), false);
      for (const PairTrack& t : pairs) {
        if (!t.on.state()) continue;
        if (t.link >= 0) {
          linkBusy[static_cast<std::size_t>(t.link)] = true;
          if (links[static_cast<std::size_t>(t.link)].twin >= 0)
            linkBusy[static_cast<std::size_t>(links[static_cast<std::size_t>(t.link)].twin)] = true;
        }
        if (t.pair == ContactPair::ObjectEnvironment)
          objectBusy[static_cast<std::size_t>(t.object)] = true;
      }
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        const PairTrack& t = pairs[k];
        if (t.on.state() || makeDistance[k] >= 1e9) continue;
        const bool busy = t.pair == ContactPair::ObjectEnvironment
                              ? objectBusy[static_cast<std::size_t>(t.object)]
                              : linkBusy[static_cast<std::size_t>(t.link)];
        if (busy) continue;
        bool nearest = true;
        for (std::size_t j = 0; j < pairs.size() && nearest; ++j) {
          if (j == k || makeDistance[j] >= 1e9 || pairs[j].pair != t.pair) continue;
          const bool rival =
              t.pair == ContactPair::ObjectEnvironment
                  ? pairs[j].object == t.object
                  : pairs[j].link == t.link ||
                        pairs[j].link == links[static_cast<std::size_t>(t.link)].twin;
          if (rival &&
              (makeDistance[j] < makeDistance[k] || (makeDistance[j] == makeDistance[k] && j < k)))
            nearest = false;
        }
        raw[k] = nearest;
      }
      // 3. Commit the changes that lasted, and let the objects react.
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        PairTrack& t = pairs[k];
        if (i == 0) {
          t.on.reset(raw[k]);
          if (raw[k]) {
            onMake(k, pairs, objects, links, i);
            out.initial.push_back(describe(t, scene, links, 0, ContactEventType::Make));
          }
          continue;
        }
        const auto start = t.on.update(raw[k], i, times[i], times, p_.minDuration);
        if (!start) {
          // A make is dated when the link comes to rest on the surface, as annotators do.
          if (t.on.state() && t.undated != kNone && t.activity[i] < onsetOf(t)) {
            found[t.undated].time = found[t.undated].event.time = times[i];
            t.madeAt = i;
            t.undated = kNone;
          }
          continue;
        }
        std::size_t at = *start;
        if (t.on.state()) {
          onMake(k, pairs, objects, links, i);
          t.undated = found.size();
          for (std::size_t j = at; j <= i && t.undated != kNone; ++j)
            if (t.activity[j] < onsetOf(t)) {
              at = j;
              t.undated = kNone;
            }
          t.madeAt = at;
        } else {
          t.undated = kNone;
          // Thresholds trip after the motion began: date the break at its onset.
          while (at > t.madeAt + 1 && t.activity[at - 1] > onsetOf(t)) --at;
          onBreak(k, pairs, objects, links, i);
        }
        found.push_back(
            {times[at], k,
             describe(t, scene, links, times[at],
                      t.on.state() ? ContactEventType::Make : ContactEventType::Break)});
      }
    }
    std::stable_sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
      return a.time < b.time || (a.time == b.time && a.order < b.order);
    });
    for (Found& f : found) out.events.push_back(std::move(f.event));
    if (out.initial.empty() && out.events.empty()) throw noContact(motion, closest);
    closeSupportGaps(out, p_.minFlight);
    return out;
  }

 private:
  // Whether a sole or palm lies flat against surface `s` (grips hold bars in any direction).
  bool facing(const Link& link, const SE3& c, const SE3& s) const {
    if (link.kind == LinkKind::Grip) return true;
    return c.rotation().col(2).dot(s.rotation().col(2)) < -std::cos(p_.maxTilt);
  }

  // The frame the object's surfaces are given in (a door's leaf turns about the hinge).
  static SE3 objectFrame(const ObjectTrack& o, bool previous = false) {
    const SE3& pose = previous ? o.previousPose : o.pose;
    const double angle = previous ? o.previousAngle : o.angle;
    if (!o.door) return pose;
    return pose * SE3(mrqp::rpyToMatrix(Vector3d(0, 0, angle)), Vector3d::Zero());
  }

  // Moves object `o` as its committed grasps and supports say.
  void trackObject(int index, ObjectTrack& o, std::vector<PairTrack>& pairs,
                   const std::vector<Link>& links, const mrqp::DemoScene& scene,
                   std::size_t i) const {
    o.previousPose = o.pose;
    o.previousAngle = o.angle;
    std::vector<PairTrack*> grasps;
    const PairTrack* support = nullptr;
    for (PairTrack& t : pairs) {
      if (t.object != index || !t.on.state()) continue;
      if (t.pair == ContactPair::RobotObject) grasps.push_back(&t);
      if (t.pair == ContactPair::ObjectEnvironment) support = &t;
    }
    if (grasps.empty()) return;
    if (o.door) {
      // The leaf turns so that the first grip stays closest to the hand, within the
      // scene's hinge range (the door's stops).
      const PairTrack& g = *grasps.front();
      const Vector3d p =
          o.pose.actInvPoint(links[static_cast<std::size_t>(g.link)].poses[i].translation());
      const double wanted =
          o.angle + wrapAngle(std::atan2(p.y(), p.x()) -
                              std::atan2(g.gripLocal.y(), g.gripLocal.x()) - o.angle);
      const double lo = std::min(o.entity->hingeInitial, o.entity->hingeFinal);
      const double hi = std::max(o.entity->hingeInitial, o.entity->hingeFinal);
      o.angle = std::clamp(wanted, lo, hi);
      return;
    }
    if (o.mode == ObjectMode::Carried) {
      const bool carrierHolds = std::any_of(
          grasps.begin(), grasps.end(), [&](const PairTrack* g) { return g->link == o.carrier; });
      if (!carrierHolds) attach(o, grasps.front()->link, links, i);
      o.pose = links[static_cast<std::size_t>(o.carrier)].poses[i] * o.carrierRel;
      return;
    }
    if (!support) {  // grasped with nothing below: it goes where the hand goes
      o.mode = ObjectMode::Carried;
      attach(o, grasps.front()->link, links, i);
      o.pose = links[static_cast<std::size_t>(o.carrier)].poses[i] * o.carrierRel;
      return;
    }
    // Grasped on its support: it follows the hands away from the support (a lift) but not
    // sideways or into it, so that a hand leaving sideways releases it.
    const SceneEntity& env = scene.entities[static_cast<std::size_t>(support->entity)];
    const Vector3d up = (env.pose * support->envSurface->pose).rotation().col(2);
    double lift = 0;
    for (const PairTrack* g : grasps)
      lift += (links[static_cast<std::size_t>(g->link)].poses[i].translation() - g->upRef).dot(up);
    lift = std::max(0.0, lift / static_cast<double>(grasps.size()));
    o.pose = SE3(o.restPose.rotation(), o.restPose.translation() + lift * up);
  }

  static void attach(ObjectTrack& o, int link, const std::vector<Link>& links, std::size_t i) {
    o.carrier = link;
    o.carrierRel = links[static_cast<std::size_t>(link)].poses[i].inverse() * o.pose;
  }

  // State changes of the objects when pair `k`'s contact is committed.
  void onMake(std::size_t k, std::vector<PairTrack>& pairs, std::vector<ObjectTrack>& objects,
              const std::vector<Link>& links, std::size_t i) const {
    PairTrack& t = pairs[k];
    if (t.pair == ContactPair::RobotObject) {
      ObjectTrack& o = objects[static_cast<std::size_t>(t.object)];
      const Vector3d p = links[static_cast<std::size_t>(t.link)].poses[i].translation();
      t.gripLocal = objectFrame(o).actInvPoint(p);
      t.upRef = p;
      if (o.mode == ObjectMode::Resting) {
        // Every hand's lift is measured from the same instant, the object's rest pose.
        o.restPose = o.pose;
        relatch(t.object, o, pairs, links, i);
      }
      return;
    }
    if (t.pair == ContactPair::ObjectEnvironment) {
      // Set down: it rests where it is, and the hands on it hold it from here.
      ObjectTrack& o = objects[static_cast<std::size_t>(t.object)];
      o.mode = ObjectMode::Resting;
      o.restPose = o.pose;
      o.carrier = -1;
      relatch(t.object, o, pairs, links, i);
    }
  }

  void onBreak(std::size_t k, std::vector<PairTrack>& pairs, std::vector<ObjectTrack>& objects,
               const std::vector<Link>& links, std::size_t i) const {
    const PairTrack& t = pairs[k];
    if (t.pair != ContactPair::ObjectEnvironment) return;
    // Lifted off: from now on it moves rigidly with the first hand holding it.
    ObjectTrack& o = objects[static_cast<std::size_t>(t.object)];
    o.mode = ObjectMode::Carried;
    for (const PairTrack& g : pairs)
      if (g.object == t.object && g.pair == ContactPair::RobotObject && g.on.state()) {
        attach(o, g.link, links, i);
        break;
      }
    relatch(t.object, o, pairs, links, i);
  }

  // Re-anchors the grasps of object `index` at the current poses (after it was set down or
  // lifted, the hands' offsets on it are measured from here).
  static void relatch(int index, const ObjectTrack& o, std::vector<PairTrack>& pairs,
                      const std::vector<Link>& links, std::size_t i) {
    for (PairTrack& g : pairs)
      if (g.object == index && g.pair == ContactPair::RobotObject && g.on.state()) {
        const Vector3d p = links[static_cast<std::size_t>(g.link)].poses[i].translation();
        g.gripLocal = objectFrame(o).actInvPoint(p);
        g.upRef = p;
      }
  }

  // The event (or initial contact) of pair `t` in the file format: the ground (a plane
  // entity) is named without its surface, as the annotated files do.
  static ContactEvent describe(const PairTrack& t, const mrqp::DemoScene& scene,
                               const std::vector<Link>& links, double time, ContactEventType type) {
    ContactEvent e;
    e.time = time;
    e.type = type;
    e.pair = t.pair;
    const SceneEntity& ent = scene.entities[static_cast<std::size_t>(t.entity)];
    const std::string entSurface =
        ent.shape == "plane" && ent.surfaces.size() == 1
            ? ""
            : (t.pair == ContactPair::ObjectEnvironment ? t.envSurface->name : t.surface->name);
    switch (t.pair) {
      case ContactPair::RobotEnvironment:
        e.link = links[static_cast<std::size_t>(t.link)].name;
        e.environment = ent.name;
        e.surface = entSurface;
        break;
      case ContactPair::RobotObject:
        e.link = links[static_cast<std::size_t>(t.link)].name;
        e.object = ent.name;
        e.surface = t.surface->name;
        break;
      case ContactPair::ObjectEnvironment:
        e.object = t.objectName;
        e.surface = t.surface->name;
        e.environment = ent.name;
        e.environmentSurface = entSurface;
        break;
    }
    return e;
  }

  Params p_;
  mrqp::HumanModel model_;
};

}  // namespace

namespace {

const mrqp::Binding<Params>& binding() {
  using mrqp::FieldSpec;
  static const mrqp::Binding<Params> b = std::move(
      mrqp::Binding<Params>("kinematic",
                            "Contact events from the height and speed of soles, palms and grips "
                            "over the scene's surfaces, objects tracked through the hands "
                            "holding them")
          .field("height", &Params::height,
                 mrqp::positive("a contact makes within this distance of a surface", "m"))
          .field("speed", &Params::speed,
                 mrqp::positive("a contact makes only while the link is slower than this", "m/s"))
          .field("min_duration", &Params::minDuration,
                 mrqp::nonNegative("a make or break must hold this long to count", "s"))
          .field("hysteresis", &Params::hysteresis,
                 {.doc = "a contact breaks beyond hysteresis * height or hysteresis * speed",
                  .min = 1.0,
                  .expected = "a factor >= 1 (a contact must not break before it makes)"})
          .field(
              "onset_speed", &Params::onsetSpeed,
              mrqp::nonNegative("makes are dated when the link comes to rest (slower than this), "
                                "breaks when it last was",
                                "m/s"))
          .field("max_tilt", &Params::maxTilt,
                 {.doc = "largest angle between a sole or palm and the surface it lies on",
                  .unit = "rad",
                  .min = 0.0,
                  .max = std::numbers::pi / 2,
                  .exclusiveMin = true,
                  .exclusiveMax = true})
          .field("grip_width", &Params::gripWidth,
                 mrqp::nonNegative("surfaces narrower than this are grasped by grippers, others by "
                                   "palms",
                                   "m"))
          .field("speed_window", &Params::speedWindow,
                 mrqp::nonNegative("links' speeds are taken over this window, centred (real "
                                   "recordings jitter frame to frame)",
                                   "s"))
          .field("min_flight", &Params::minFlight,
                 mrqp::nonNegative("a time with no support shorter than this is closed (the "
                                   "break moved after the next make); longer ones are flight "
                                   "phases, said in the notes",
                                   "s")));
  return b;
}

}  // namespace

MRQP_PLUGIN("event_detector") {
  registrar.addEventDetector(
      {"kinematic", binding().schema()->doc(), binding().schema()},
      [](const mrqp::ConfigNode& c) -> std::unique_ptr<mrqp::ContactEventDetector> {
        return std::make_unique<KinematicDetector>(binding().load(c));
      });
}

#include "mrqp/demo_gen/demonstrations.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mrqp/demo_gen/track.hpp"
#include "mrqp/error.hpp"

namespace mrqp::demo_gen {
namespace {

using V = Eigen::VectorXd;
constexpr double kPi = std::numbers::pi;

V vec(std::initializer_list<double> values) {
  V v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}
Eigen::Vector3d v3(const V& v, Eigen::Index at = 0) {
  return v.segment<3>(at);
}
// A pose from [x y z roll pitch yaw].
SE3 pose6(const V& v) {
  return SE3(rpyToMatrix(v.segment<3>(3)), v.head<3>());
}
V vec6(const SE3& p) {
  V v(6);
  v << p.translation(), matrixToRpy(p.rotation());
  return v;
}

// Rotation whose x and z axes are the given (orthonormal) directions.
Eigen::Matrix3d axesXZ(const Eigen::Vector3d& x, const Eigen::Vector3d& z) {
  Eigen::Matrix3d R;
  R.col(0) = x.normalized();
  R.col(2) = z.normalized();
  R.col(1) = R.col(2).cross(R.col(0));
  return R;
}

SceneSurface surface(std::string name, const Eigen::Vector3d& xyz, const Eigen::Matrix3d& R,
                     double sx, double sy) {
  return {std::move(name), SE3(R, xyz), Eigen::Vector2d(sx, sy)};
}

// The six faces of a box of full sides `size`, named Front (+x), Back, Left (+y), Right,
// Top (+z), Bottom; each frame's z is the outward normal.
std::vector<SceneSurface> boxFaces(const Eigen::Vector3d& size) {
  const Eigen::Vector3d h = size / 2;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  return {
      surface("Front", h.x() * X, axesXZ(Y, X), size.y(), size.z()),
      surface("Back", -h.x() * X, axesXZ(-Y, -X), size.y(), size.z()),
      surface("Left", h.y() * Y, axesXZ(X, Y), size.x(), size.z()),
      surface("Right", -h.y() * Y, axesXZ(-X, -Y), size.x(), size.z()),
      surface("Top", h.z() * Z, axesXZ(X, Z), size.x(), size.y()),
      surface("Bottom", -h.z() * Z, axesXZ(X, -Z), size.x(), size.y()),
  };
}

SceneEntity ground() {
  SceneEntity g;
  g.name = "ground";
  g.shape = "plane";
  g.surfaces = {surface("Top", Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), 10, 10)};
  return g;
}

SceneEntity table(const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
  SceneEntity t;
  t.name = "table";
  t.shape = "box";
  t.size = size;
  t.pose = SE3(Eigen::Matrix3d::Identity(), centre);
  t.surfaces = {boxFaces(size)[4]};
  return t;
}

ContactEvent contact(ContactPair pair, std::string link, std::string object, std::string surface,
                     std::string environment, std::string environmentSurface = {}) {
  ContactEvent e;
  e.pair = pair;
  e.link = std::move(link);
  e.object = std::move(object);
  e.surface = std::move(surface);
  e.environment = std::move(environment);
  e.environmentSurface = std::move(environmentSurface);
  return e;
}
ContactEvent at(double t, ContactEventType type, ContactEvent e) {
  e.time = t;
  e.type = type;
  return e;
}
constexpr auto kMake = ContactEventType::Make;
constexpr auto kBreak = ContactEventType::Break;
constexpr auto kRobotEnv = ContactPair::RobotEnvironment;
constexpr auto kRobotObj = ContactPair::RobotObject;
constexpr auto kObjEnv = ContactPair::ObjectEnvironment;

ContactEventFile feetOnGround(const std::string& name) {
  ContactEventFile f;
  f.motion = name + ".bvh";
  f.scene = name + ".scene.yaml";
  f.initial = {contact(kRobotEnv, "LeftFoot", "", "", "ground"),
               contact(kRobotEnv, "RightFoot", "", "", "ground")};
  return f;
}

// Common machinery of the scripted demonstrations: a standing goal and error context.
class Script : public DemoScript {
 public:
  Script(std::string name, double duration) : name_(std::move(name)), duration_(duration) {}
  const std::string& name() const override { return name_; }
  double duration() const override { return duration_; }
  void frameAt(double t, HumanFrame& out) const override {
    t = std::clamp(t, 0.0, duration_);
    PostureGoal g = goal(t);
    HumanPose pose;
    try {
      human_.solve(g, pose, out);
    } catch (const Error& e) {
      throw Error(fmt::format("demonstration {} at t = {:.3f} s: {}", name_, t, e.what()));
    }
  }
  ContactEventFile contactEvents() const override { return feetOnGround(name_); }

 protected:
  virtual PostureGoal goal(double t) const = 0;

  // Both feet planted, CoM between them, arms relaxed.
  PostureGoal standing() const {
    PostureGoal g;
    g.pelvis = SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, standingHeight()));
    g.feet = {human_.standingFoot(Side::Left), human_.standingFoot(Side::Right)};
    g.comTarget = Eigen::Vector2d(kStandComX, 0.0);
    return g;
  }
  // Where a standing person's CoM projects: a few centimetres in front of the ankles.
  static constexpr double kStandComX = 0.04;
  // Knees slightly bent, so that balancing can move the pelvis without stretching the legs.
  double standingHeight() const { return human_.dimensions().hipHeight - 0.01; }
  double soleCentreX() const {
    return human_.model().contactInSegment("LeftFoot").second.translation().x();
  }
  // The Hand segment pose for a contact frame of a hand ("LeftHand", "RightGripper", ...).
  SE3 wristFor(std::string_view link, const SE3& contactFrame) const {
    return human_.segmentForContact(link, contactFrame);
  }
  // The pelvis pose [z, roll, pitch, yaw] of a track value.
  void setPelvis(PostureGoal& g, const V& zrpy) const {
    g.pelvis = SE3(rpyToMatrix(zrpy.segment<3>(1)), Eigen::Vector3d(0, 0, zrpy[0]));
  }

  std::string name_;
  double duration_;
};

// ---- procedural motions -----------------------------------------------------------------

class Stand final : public Script {
 public:
  Stand() : Script("stand", 10.0) {}

 protected:
  PostureGoal goal(double t) const override {
    PostureGoal g = standing();
    // A slow sway and breathing, so that the stream is not constant.
    (*g.comTarget)[1] = 0.01 * std::sin(2 * kPi * 0.2 * t);
    g.trunk.y() = 0.02 * std::sin(2 * kPi * 0.25 * t);
    return g;
  }
};

class Wave final : public Script {
 public:
  Wave() : Script("wave", 10.0) {}

 protected:
  PostureGoal goal(double t) const override {
    PostureGoal g = standing();
    const double w = minimumJerk(t / 1.5) * (1 - minimumJerk((t - 8.5) / 1.5));
    // Right palm forward, fingers up, swinging about the palm normal.
    const Eigen::Matrix3d palmForward = axesXZ(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, -1));
    const double swing = 0.35 * std::sin(2 * kPi * 1.0 * t) * minimumJerk((t - 1.0) / 1.0);
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(swing, Eigen::Vector3d::UnitX()).toRotationMatrix() * palmForward;
    g.hands[sideIndex(Side::Right)].wrist = SE3(R, Eigen::Vector3d(0.12, -0.38, 1.55));
    g.hands[sideIndex(Side::Right)].weight = w;
    g.hands[sideIndex(Side::Right)].elbowHint = Eigen::Vector3d(0, -1, -0.3);
    return g;
  }
};

class Squat final : public Script {
 public:
  Squat() : Script("squat", 10.0) {}

 protected:
  PostureGoal goal(double t) const override {
    PostureGoal g = standing();
    const double depth = 0.5 * (1 - std::cos(2 * kPi * t / 5.0));  // two squats
    g.pelvis.translation().z() -= 0.28 * depth;
    g.pelvis.rotation() = rpyToMatrix(Eigen::Vector3d(0, 0.25 * depth, 0));
    g.trunk.y() = 0.25 * depth;
    g.neck.y() = -0.3 * depth;
    for (Side s : {Side::Left, Side::Right}) {
      g.relaxedArm[sideIndex(s)] = Eigen::Vector3d(s == Side::Left ? -0.1 : 0.1, -1.3 * depth, 0);
      g.relaxedElbow[sideIndex(s)] = 0.15 + 0.3 * depth;
    }
    return g;
  }
};

// ---- box lift -----------------------------------------------------------------------------

// Stand, squat and grasp a box on the floor by its sides, stand up holding it at chest
// height, shift onto the left leg and lift the right foot backwards, place the box on a
// table in front, release, put the right foot down, stand.
class BoxLift final : public Script {
 public:
  BoxLift() : Script("box_lift", 17.0) {
    const double hip = standingHeight();
    box_.key(0, vec({0.48, 0, kBox / 2}))
        .hold(kLift)
        .key(kClear, vec({0.52, 0, 0.55}))  // up and away from the knees first
        .key(kHeld, vec({0.32, 0, 1.10}))
        .hold(kShifted)
        .key(kAbove, vec({0.70, 0, 0.75 + kBox / 2 + 0.08}))
        .key(kPlaced, vec({0.70, 0, 0.75 + kBox / 2}));
    // [pelvis z, roll, pitch, yaw, trunk pitch, neck pitch]
    body_.key(0, vec({hip, 0, 0, 0, 0, 0}))
        .hold(2.0)
        .key(kPre, vec({0.48, 0, 0.45, 0, 0.70, -0.5}))
        .hold(kLift)
        .key(kClear, vec({0.60, 0, 0.35, 0, 0.55, -0.35}))
        .key(kHeld, vec({0.92, 0, 0.05, 0, 0.10, 0.1}))
        .key(kShifted, vec({0.90, 0.04, 0.05, 0, 0.10, 0.1}))
        .key(kAbove, vec({0.88, 0.04, 0.25, 0, 0.40, -0.1}))
        .key(kPlaced, vec({0.87, 0.04, 0.25, 0, 0.45, -0.1}))
        .hold(kRetreat)
        .key(kFootDown, vec({0.91, 0.02, 0.05, 0, 0.10, 0}))
        .key(kSettle, vec({hip, 0, 0, 0, 0, 0}));
    const double x = soleCentreX(), y = human_.dimensions().hipHalfWidth;
    com_.key(0, vec({kStandComX, 0}))
        .hold(2.0)
        .key(kPre, vec({x + 0.04, 0}))
        .hold(kLift)
        .key(kHeld, vec({kStandComX + 0.01, 0}))
        .key(kShifted, vec({x, y}))
        .hold(kFootDown)
        .key(kSettle, vec({kStandComX, 0}));
    const SE3 foot = human_.standingFoot(Side::Right);
    rightFoot_.key(0, vec6(foot))
        .hold(kShifted)
        .key(kFootBack, vec({-0.36, -0.11, 0.27, 0, 0.6, 0}))
        .hold(kRetreat)
        .key(kFootDown, vec6(foot));
    // [hand weight, palm distance from the box face]
    hands_.key(0, vec({0, 0.08}))
        .hold(2.0)
        .key(kPre, vec({1, 0.06}))
        .key(kGrasp, vec({1, 0}))
        .hold(kRelease)
        .key(kRetreat, vec({1, 0.06}))
        .key(15.0, vec({0, 0.06}));
    carried_.key(0, vec({0}))
        .hold(kLift)
        .key(kLift + 0.5, vec({kBoxMass}))
        .hold(kPlaced - 0.5)
        .key(kPlaced, vec({0}));
  }

  ContactEventFile contactEvents() const override {
    ContactEventFile f = feetOnGround(name_);
    f.initial.push_back(contact(kObjEnv, "", "box", "Bottom", "ground"));
    f.events = {
        at(kGrasp, kMake, contact(kRobotObj, "LeftHand", "box", "Left", "")),
        at(kGrasp, kMake, contact(kRobotObj, "RightHand", "box", "Right", "")),
        at(kLift, kBreak, contact(kObjEnv, "", "box", "Bottom", "ground")),
        at(kShifted, kBreak, contact(kRobotEnv, "RightFoot", "", "", "ground")),
        at(kPlaced, kMake, contact(kObjEnv, "", "box", "Bottom", "table", "Top")),
        at(kRelease, kBreak, contact(kRobotObj, "LeftHand", "box", "Left", "")),
        at(kRelease, kBreak, contact(kRobotObj, "RightHand", "box", "Right", "")),
        at(kFootDown, kMake, contact(kRobotEnv, "RightFoot", "", "", "ground")),
    };
    return f;
  }

  DemoScene scene() const override {
    DemoScene s = Script::scene();
    s.entities.push_back(table(Eigen::Vector3d(0.6, 1.0, 0.75), Eigen::Vector3d(0.85, 0, 0.375)));
    SceneEntity b;
    b.name = "box";
    b.isObject = true;
    b.shape = "box";
    b.size = Eigen::Vector3d::Constant(kBox);
    b.mass = kBoxMass;
    b.pose = boxPose(0);
    b.finalPose = boxPose(duration_);
    b.surfaces = boxFaces(b.size);
    s.entities.push_back(b);
    return s;
  }

 protected:
  PostureGoal goal(double t) const override {
    PostureGoal g = standing();
    const V body = body_.at(t);
    setPelvis(g, body.head<4>());
    g.trunk.y() = body[4];
    g.neck.y() = body[5];
    g.comTarget = com_.at(t).head<2>();
    g.feet[sideIndex(Side::Right)] = pose6(rightFoot_.at(t));
    const V h = hands_.at(t);
    const SE3 box = boxPose(t);
    for (Side side : {Side::Left, Side::Right}) {
      HandGoal& hg = g.hands[sideIndex(side)];
      hg.weight = h[0];
      hg.wrist =
          wristFor(side == Side::Left ? "LeftHand" : "RightHand", box * palmOnBox(side, h[1]));
      hg.elbowHint = Eigen::Vector3d(-0.3, side == Side::Left ? 0.9 : -0.9, -0.4);
    }
    g.extraMass = carried_.at(t)[0];
    g.extraMassPosition = box.translation();
    return g;
  }

 private:
  SE3 boxPose(double t) const { return SE3(Eigen::Matrix3d::Identity(), v3(box_.at(t))); }
  // The palm frame on the box's side face (`gap` away from it): palm toward the box,
  // fingers forward and 50 degrees down, 9 cm above the face's centre.
  SE3 palmOnBox(Side side, double gap) const {
    const double s = side == Side::Left ? 1.0 : -1.0;
    const double a = 50.0 * kPi / 180.0;
    const Eigen::Matrix3d R =
        axesXZ(Eigen::Vector3d(std::cos(a), 0, -std::sin(a)), Eigen::Vector3d(0, -s, 0));
    return SE3(R, Eigen::Vector3d(-0.03, s * (kBox / 2 + gap), 0.09));
  }

  static constexpr double kBox = 0.30, kBoxMass = 0.35;
  static constexpr double kPre = 4.0, kGrasp = 4.5, kLift = 5.0, kClear = 6.2, kHeld = 7.5,
                          kShifted = 9.5, kFootBack = 11.0, kAbove = 11.0, kPlaced = 12.0,
                          kRelease = 12.5, kRetreat = 13.0, kFootDown = 14.5, kSettle = 16.0;
  Track box_, body_, com_, rightFoot_, hands_, carried_;
};

// ---- door opening -------------------------------------------------------------------------

// Stand facing a door, reach its handle (a vertical bar on the right of the leaf) with the
// right hand, pull the door open by 40 degrees about its hinge (on the left), release,
// return to standing.
class DoorOpen final : public Script {
 public:
  DoorOpen() : Script("door_open", 13.0) {
    const double hip = standingHeight();
    angle_.key(0, vec({0})).hold(kPull).key(kOpen, vec({kOpening}));
    // [pelvis z, roll, pitch, yaw, trunk roll, trunk pitch, trunk yaw]
    body_.key(0, vec({hip, 0, 0, 0, 0, 0, 0}))
        .hold(2.0)
        .key(kPre, vec({0.91, 0, 0.10, 0.05, 0.10, 0.30, 0.10}))
        .hold(kPull)
        .key(kOpen, vec({0.92, 0, 0.0, -0.10, 0.05, -0.05, -0.20}))
        .hold(kRelease)
        .key(12.0, vec({hip, 0, 0, 0, 0, 0, 0}));
    const double x = soleCentreX();
    com_.key(0, vec({kStandComX, 0}))
        .hold(2.0)
        .key(kPre, vec({x + 0.04, -0.01}))
        .hold(kPull)
        .key(kOpen, vec({x - 0.02, -0.01}))
        .hold(kRelease)
        .key(12.0, vec({kStandComX, 0}));
    // [hand weight, distance back from the handle (-x of the leaf), to its right (-y)]
    hand_.key(0, vec({0, 0.08, 0.03}))
        .hold(2.0)
        .key(kPre, vec({1, 0.08, 0.03}))
        .key(kGrasp, vec({1, 0, 0}))
        .hold(kRelease)
        .key(kRetreat, vec({1, 0.08, 0.03}))
        .key(12.0, vec({0, 0.08, 0.03}));
  }

  ContactEventFile contactEvents() const override {
    ContactEventFile f = feetOnGround(name_);
    f.events = {
        at(kGrasp, kMake, contact(kRobotObj, "RightGripper", "door", "Handle", "")),
        at(kRelease, kBreak, contact(kRobotObj, "RightGripper", "door", "Handle", "")),
    };
    return f;
  }

  DemoScene scene() const override {
    DemoScene s = Script::scene();
    SceneEntity d;
    d.name = "door";
    d.isObject = true;
    d.shape = "door";
    d.size = Eigen::Vector3d(kThickness, kWidth, 2.0);
    d.mass = 15.0;
    d.pose = SE3(Eigen::Matrix3d::Identity(), kHinge);
    d.hingeInitial = 0;
    d.hingeFinal = kOpening;
    // The leaf spans x in [0, thickness], y in [-width, 0] of the leaf frame; its face toward
    // the human is x = 0 (normal -x). The handle is a vertical bar; its surface is the grip:
    // x up the bar, z toward the free edge (-y), where the palm closes on it.
    d.surfaces = {
        surface("Handle", kHandle, axesXZ(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY()),
                0.25, 0.03),
        surface("Front", Eigen::Vector3d(0, -kWidth / 2, 1.0),
                axesXZ(-Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX()), kWidth, 2.0)};
    s.entities.push_back(d);
    return s;
  }

 protected:
  PostureGoal goal(double t) const override {
    PostureGoal g = standing();
    const V b = body_.at(t);
    setPelvis(g, b.head<4>());
    g.trunk = b.segment<3>(4);
    g.comTarget = com_.at(t).head<2>();
    const V h = hand_.at(t);
    const SE3 leaf(rpyToMatrix(Eigen::Vector3d(0, 0, angle_.at(t)[0])), kHinge);
    // Grip frame on the bar: fingers toward the door (+x of the leaf) around the bar, palm
    // toward the hinge side (+y), thumb up: the wrist stays between the bar and the human.
    const SE3 grip(axesXZ(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()),
                   kHandle + Eigen::Vector3d(-h[1], -h[2], 0));
    HandGoal& hg = g.hands[sideIndex(Side::Right)];
    hg.weight = h[0];
    hg.wrist = wristFor("RightGripper", leaf * grip);
    hg.elbowHint = Eigen::Vector3d(-0.6, -0.8, -0.3);
    return g;
  }

 private:
  static constexpr double kPre = 4.0, kGrasp = 4.5, kPull = 5.0, kOpen = 9.0, kRelease = 9.5,
                          kRetreat = 10.0;
  static constexpr double kOpening = -40.0 * kPi / 180.0, kThickness = 0.04, kWidth = 0.75;
  const Eigen::Vector3d kHinge{0.72, 0.26, 0.0};
  const Eigen::Vector3d kHandle{-0.06, -0.68, 1.05};  // grip point (bar axis) in the leaf frame
  Track angle_, body_, com_, hand_;
};

// ---- bag retrieval ------------------------------------------------------------------------

// Stand near a table, lean forward and put the left hand flat on it, reach a bag's handle
// further away with the right hand, lift the bag 0.2 m, straighten, remove the left hand.
class BagRetrieval final : public Script {
 public:
  BagRetrieval() : Script("bag_retrieval", 15.0) {
    const double hip = standingHeight();
    bag_.key(0, vec({kBagX, kBagY, kTop + kBagSize.z() / 2}))
        .hold(kLift)
        .key(kLifted, vec({kBagX, kBagY, kTop + kBagSize.z() / 2 + 0.20}))
        .key(kStraight, vec({0.62, -0.20, kTop + kBagSize.z() / 2 + 0.22}))
        .hold(kHandOff + 0.5)
        .key(13.5, vec({0.42, -0.22, 1.0}));
    // [pelvis z, roll, pitch, yaw, trunk pitch, trunk yaw, neck pitch]
    body_.key(0, vec({hip, 0, 0, 0, 0, 0, 0}))
        .hold(2.0)
        .key(kSupportPre, vec({0.88, 0, 0.30, 0, 0.60, 0.0, -0.3}))
        .hold(kSupport)
        .key(kReachPre, vec({0.87, 0, 0.32, 0, 0.62, 0.0, -0.3}))
        .hold(kLifted)
        .key(kStraight, vec({0.84, 0, 0.28, 0, 0.55, 0.0, -0.2}))
        .hold(kHandOff + 0.5)
        .key(13.5, vec({hip, 0, 0, 0, 0, 0, 0}));
    const double x = soleCentreX();
    com_.key(0, vec({kStandComX, 0}))
        .hold(2.0)
        .key(kSupport, vec({x + 0.04, 0.0}))
        .hold(kHandOff)
        .key(13.5, vec({kStandComX, 0}));
    // [left weight, left height above the table, right weight, right height above the handle]
    hands_.key(0, vec({0, 0.06, 0, 0.08}))
        .hold(2.0)
        .key(kSupportPre, vec({1, 0.06, 0, 0.08}))
        .key(kSupport, vec({1, 0, 0, 0.08}))
        .key(kReachPre, vec({1, 0, 1, 0.08}))
        .key(kGrasp, vec({1, 0, 1, 0}))
        .hold(kHandOff)
        .key(kHandOff + 0.5, vec({1, 0.06, 1, 0}))
        .key(13.5, vec({0, 0.06, 1, 0}));
    carried_.key(0, vec({0})).hold(kLift).key(kLift + 0.5, vec({kBagMass}));
  }

  ContactEventFile contactEvents() const override {
    ContactEventFile f = feetOnGround(name_);
    f.initial.push_back(contact(kObjEnv, "", "bag", "Bottom", "table", "Top"));
    f.events = {
        at(kSupport, kMake, contact(kRobotEnv, "LeftHand", "", "Top", "table")),
        at(kGrasp, kMake, contact(kRobotObj, "RightGripper", "bag", "Handle", "")),
        at(kLift, kBreak, contact(kObjEnv, "", "bag", "Bottom", "table", "Top")),
        at(kHandOff, kBreak, contact(kRobotEnv, "LeftHand", "", "Top", "table")),
    };
    return f;
  }

  DemoScene scene() const override {
    DemoScene s = Script::scene();
    s.entities.push_back(
        table(Eigen::Vector3d(0.8, 1.2, kTop), Eigen::Vector3d(kTableNear + 0.4, 0, kTop / 2)));
    SceneEntity b;
    b.name = "bag";
    b.isObject = true;
    b.shape = "box";
    b.size = kBagSize;
    b.mass = kBagMass;
    b.pose = bagPose(0);
    b.finalPose = bagPose(duration_);
    b.surfaces = boxFaces(b.size);
    // The handle: a bar along y above the bag's top; the surface is the grip, z up (the
    // side the hand closes on), x along the bar.
    b.surfaces.push_back(surface("Handle", handleInBag(),
                                 axesXZ(Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()), 0.12,
                                 0.03));
    s.entities.push_back(b);
    return s;
  }

 protected:
  PostureGoal goal(double t) const override {
    PostureGoal g = standing();
    const V b = body_.at(t);
    setPelvis(g, b.head<4>());
    g.trunk = Eigen::Vector3d(0, b[4], b[5]);
    g.neck.y() = b[6];
    g.comTarget = com_.at(t).head<2>();
    const V h = hands_.at(t);
    // Left palm flat on the table, fingers forward.
    const SE3 palm(axesXZ(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ()),
                   kSupportPoint + Eigen::Vector3d(0, 0, h[1]));
    HandGoal& left = g.hands[sideIndex(Side::Left)];
    left.weight = h[0];
    left.wrist = wristFor("LeftHand", palm);
    left.elbowHint = Eigen::Vector3d(-0.5, 0.8, 0.0);
    // Right hand closed on the handle bar from above, fingers forward, palm down.
    const SE3 bag = bagPose(t);
    const SE3 grip(axesXZ(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ()),
                   handleInBag() + Eigen::Vector3d(0, 0, h[3]));
    HandGoal& right = g.hands[sideIndex(Side::Right)];
    right.weight = h[2];
    right.wrist = wristFor("RightGripper", bag * grip);
    right.elbowHint = Eigen::Vector3d(-0.3, -0.8, -0.5);
    g.extraMass = carried_.at(t)[0];
    g.extraMassPosition = bag.translation();
    return g;
  }

 private:
  SE3 bagPose(double t) const { return SE3(Eigen::Matrix3d::Identity(), v3(bag_.at(t))); }
  Eigen::Vector3d handleInBag() const { return Eigen::Vector3d(0, 0, kBagSize.z() / 2 + 0.08); }

  static constexpr double kTop = 0.75, kTableNear = 0.40, kBagX = 0.82, kBagY = -0.15,
                          kBagMass = 1.5;
  static constexpr double kSupportPre = 4.0, kSupport = 4.5, kReachPre = 6.5, kGrasp = 7.0,
                          kLift = 7.5, kLifted = 9.0, kStraight = 11.0, kHandOff = 11.0;
  const Eigen::Vector3d kBagSize{0.15, 0.30, 0.25};
  const Eigen::Vector3d kSupportPoint{0.50, 0.22, kTop};
  Track bag_, body_, com_, hands_, carried_;
};

}  // namespace

ContactEventFile DemoScript::contactEvents() const {
  return feetOnGround(name());
}

DemoScene DemoScript::scene() const {
  DemoScene s;
  s.demo = name();
  s.motion = name() + ".bvh";
  s.events = name() + ".events.yaml";
  s.humanHeight = human_.dimensions().height;
  s.humanMass = human_.dimensions().mass;
  s.entities.push_back(ground());
  return s;
}

const std::vector<std::string>& demoNames() {
  static const std::vector<std::string> names{"stand",    "wave",      "squat",
                                              "box_lift", "door_open", "bag_retrieval"};
  return names;
}

std::unique_ptr<DemoScript> makeDemoScript(std::string_view name) {
  if (name == "stand") return std::make_unique<Stand>();
  if (name == "wave") return std::make_unique<Wave>();
  if (name == "squat") return std::make_unique<Squat>();
  if (name == "box_lift") return std::make_unique<BoxLift>();
  if (name == "door_open") return std::make_unique<DoorOpen>();
  if (name == "bag_retrieval") return std::make_unique<BagRetrieval>();
  throw Error(
      fmt::format("unknown demonstration '{}' (known: {})", name, fmt::join(demoNames(), ", ")));
}

HumanMotion sampleDemo(const DemoScript& script, double rate) {
  if (!(rate > 0)) throw Error(fmt::format("sampleDemo: rate must be > 0, got {}", rate));
  const auto n = static_cast<std::size_t>(std::floor(script.duration() * rate + 1e-9)) + 1;
  std::vector<HumanFrame> frames(n);
  for (std::size_t i = 0; i < n; ++i) {
    frames[i].index = static_cast<long>(i);
    frames[i].time = static_cast<double>(i) / rate;
    script.frameAt(frames[i].time, frames[i]);
  }
  return HumanMotion(script.name(), rate, std::move(frames));
}

}  // namespace mrqp::demo_gen

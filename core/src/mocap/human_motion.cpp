#include "mrqp/mocap/human_motion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mrqp/error.hpp"

namespace mrqp {
namespace {

// clang-format off
constexpr std::array<const char*, kNumSegments> kSegmentNames = {
    "Pelvis", "L5", "L3", "T12", "T8", "Neck", "Head",
    "RightShoulder", "RightUpperArm", "RightForeArm", "RightHand",
    "LeftShoulder", "LeftUpperArm", "LeftForeArm", "LeftHand",
    "RightUpperLeg", "RightLowerLeg", "RightFoot", "RightToe",
    "LeftUpperLeg", "LeftLowerLeg", "LeftFoot", "LeftToe",
};
// clang-format on

std::size_t idx(Segment s) {
  return static_cast<std::size_t>(s);
}

// de Leva (1996), Table 4, male column. The CoM fraction is measured from the first endpoint.
constexpr double kHeadMass = 0.0694, kHeadCom = 0.5002;              // VERT-CERV
constexpr double kTrunkMass = 0.4346, kTrunkCom = 0.5138;            // CERV-MIDH
constexpr double kUpperTrunkMass = 0.1596, kUpperTrunkCom = 0.5066;  // CERV-XYPH
constexpr double kMidTrunkMass = 0.1633, kMidTrunkCom = 0.4502;      // XYPH-OMPH
constexpr double kLowTrunkMass = 0.1117, kLowTrunkCom = 0.6115;      // OMPH-MIDH
constexpr double kUpperArmMass = 0.0271, kUpperArmCom = 0.5772;      // SJC-EJC
constexpr double kForearmMass = 0.0162, kForearmCom = 0.4574;        // EJC-WJC
constexpr double kHandMass = 0.0061, kHandCom = 0.7900;              // WJC-MET3
constexpr double kThighMass = 0.1416, kThighCom = 0.4095;            // HJC-KJC
constexpr double kShankMass = 0.0433, kShankCom = 0.4395;            // KJC-AJC
constexpr double kFootMass = 0.0137, kFootCom = 0.4415;              // HEEL-TTIP

// Landmarks that no segment origin provides, as multiples of a length measured in the same
// frame (see docs/mocap.md): the vertex above C1 along the head's z axis, in trunk lengths
// (CERV-MIDH); MET3 beyond the wrist along the hand's -z axis, in forearm lengths; heel and
// toe tip in the foot and toe frames, in shank lengths. The ratios reproduce the kinematic
// human's proportions (mrqp/mocap/human_model.hpp), which follow standard adult proportions.
constexpr double kVertexPerTrunk = 0.31;
constexpr double kMet3PerForearm = 0.35;
const Eigen::Vector3d kHeelPerShank(-0.14, 0.0, -0.163);
const Eigen::Vector3d kToeTipFromBallPerShank(0.15, 0.0, -0.047);
const Eigen::Vector3d kToeTipFromAnklePerShank(0.476, 0.0, -0.163);
// Fallback lengths (m) when the segment that scales a landmark is missing.
constexpr double kDefaultTrunk = 0.55, kDefaultForearm = 0.26, kDefaultShank = 0.43;

}  // namespace

const char* segmentName(Segment segment) {
  return kSegmentNames[idx(segment)];
}

std::optional<Segment> segmentFromName(std::string_view name) {
  for (std::size_t i = 0; i < kNumSegments; ++i)
    if (name == kSegmentNames[i]) return static_cast<Segment>(i);
  return std::nullopt;
}

std::optional<Segment> segmentParent(Segment s) {
  using S = Segment;
  switch (s) {
    case S::Pelvis:
      return std::nullopt;
    case S::L5:
      return S::Pelvis;
    case S::L3:
      return S::L5;
    case S::T12:
      return S::L3;
    case S::T8:
      return S::T12;
    case S::Neck:
      return S::T8;
    case S::Head:
      return S::Neck;
    case S::RightShoulder:
      return S::T8;
    case S::RightUpperArm:
      return S::RightShoulder;
    case S::RightForeArm:
      return S::RightUpperArm;
    case S::RightHand:
      return S::RightForeArm;
    case S::LeftShoulder:
      return S::T8;
    case S::LeftUpperArm:
      return S::LeftShoulder;
    case S::LeftForeArm:
      return S::LeftUpperArm;
    case S::LeftHand:
      return S::LeftForeArm;
    case S::RightUpperLeg:
      return S::Pelvis;
    case S::RightLowerLeg:
      return S::RightUpperLeg;
    case S::RightFoot:
      return S::RightLowerLeg;
    case S::RightToe:
      return S::RightFoot;
    case S::LeftUpperLeg:
      return S::Pelvis;
    case S::LeftLowerLeg:
      return S::LeftUpperLeg;
    case S::LeftFoot:
      return S::LeftLowerLeg;
    case S::LeftToe:
      return S::LeftFoot;
  }
  return std::nullopt;
}

const std::array<Segment, kNumSegments>& allSegments() {
  static const std::array<Segment, kNumSegments> all = [] {
    std::array<Segment, kNumSegments> a{};
    for (std::size_t i = 0; i < kNumSegments; ++i) a[i] = static_cast<Segment>(i);
    return a;
  }();
  return all;
}

HumanMotion::HumanMotion(std::string name, double frameRate, std::vector<HumanFrame> frames)
    : name_(std::move(name)), frameRate_(frameRate), frames_(std::move(frames)) {
  if (!std::isfinite(frameRate_) || frameRate_ < 0)
    throw DataError(
        fmt::format("{}: frame rate {} is not a non-negative number", name_, frameRate_));
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    checkFrameFinite(frames_[i], name_);
    if (i > 0 && !(frames_[i].time > frames_[i - 1].time))
      throw DataError(fmt::format("{}: frame {} at t = {} s does not come after frame {} at {} s",
                                  name_, frames_[i].index, frames_[i].time, frames_[i - 1].index,
                                  frames_[i - 1].time));
  }
}

bool HumanMotion::append(const HumanFrame& frame) {
  checkFrameFinite(frame, name_);
  if (!frames_.empty() && !(frame.time > frames_.back().time)) return false;
  frames_.push_back(frame);
  return true;
}

double HumanMotion::duration() const {
  return frames_.empty() ? 0.0 : frames_.back().time - frames_.front().time;
}

void HumanMotion::sample(double t, HumanFrame& out) const {
  if (frames_.empty()) throw Error(fmt::format("{}: cannot sample an empty motion", name_));
  if (!(t > frames_.front().time)) {  // also catches NaN: the first frame, not garbage
    out = frames_.front();
    return;
  }
  if (t >= frames_.back().time) {
    out = frames_.back();
    return;
  }
  const auto upper = std::upper_bound(frames_.begin(), frames_.end(), t,
                                      [](double v, const HumanFrame& f) { return v < f.time; });
  const HumanFrame& b = *upper;
  const HumanFrame& a = *(upper - 1);
  const double alpha = (t - a.time) / (b.time - a.time);
  out.time = t;
  out.index = a.index;
  out.valid = a.valid & b.valid;
  for (std::size_t i = 0; i < kNumSegments; ++i) {
    const SE3& pa = a.poses[i];
    const SE3& pb = b.poses[i];
    const Eigen::Quaterniond qa(pa.rotation()), qb(pb.rotation());
    out.poses[i].rotation() = qa.slerp(alpha, qb).toRotationMatrix();
    out.poses[i].translation() = (1 - alpha) * pa.translation() + alpha * pb.translation();
  }
}

const std::vector<AnthropometricSegment>& anthropometricTable() {
  static const std::vector<AnthropometricSegment> table = {
      {"Head", "VERT-CERV", "Neck + Head: CERV = Neck origin (jT1C7), VERT estimated above Head",
       kHeadMass, kHeadCom},
      {"Upper trunk", "CERV-XYPH", "T8 + shoulders: Neck origin to T8 origin (jT9T8)",
       kUpperTrunkMass, kUpperTrunkCom},
      {"Middle trunk", "XYPH-OMPH", "T12 + L3: T8 origin to L3 origin (jL4L3)", kMidTrunkMass,
       kMidTrunkCom},
      {"Lower trunk", "OMPH-MIDH", "L5 + Pelvis: L3 origin to the mid-point of the hip joints",
       kLowTrunkMass, kLowTrunkCom},
      {"Trunk", "CERV-MIDH", "fallback when L3 or T8 is missing: Neck origin to mid-hip",
       kTrunkMass, kTrunkCom},
      {"Upper arm", "SJC-EJC", "UpperArm: its origin to the ForeArm origin", kUpperArmMass,
       kUpperArmCom},
      {"Forearm", "EJC-WJC", "ForeArm: its origin to the Hand origin", kForearmMass, kForearmCom},
      {"Hand", "WJC-MET3", "Hand: its origin to MET3 estimated along the hand's -z", kHandMass,
       kHandCom},
      {"Thigh", "HJC-KJC", "UpperLeg: its origin to the LowerLeg origin", kThighMass, kThighCom},
      {"Shank", "KJC-AJC", "LowerLeg: its origin to the Foot origin", kShankMass, kShankCom},
      {"Foot", "HEEL-TTIP", "Foot + Toe: heel and toe tip estimated in the foot and toe frames",
       kFootMass, kFootCom},
  };
  return table;
}

Eigen::Vector3d humanCenterOfMass(const HumanFrame& f) {
  using S = Segment;
  double mass = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const auto add = [&](double m, const Eigen::Vector3d& from, const Eigen::Vector3d& to, double c) {
    sum += m * (from + c * (to - from));
    mass += m;
  };
  const auto origin = [&](S s) -> const Eigen::Vector3d& { return f.pose(s).translation(); };

  std::optional<Eigen::Vector3d> midHip;
  if (f.has(S::LeftUpperLeg) && f.has(S::RightUpperLeg))
    midHip = 0.5 * (origin(S::LeftUpperLeg) + origin(S::RightUpperLeg));
  else if (f.has(S::Pelvis))
    midHip = origin(S::Pelvis);
  const bool hasCerv = f.has(S::Neck);
  const double trunkLength = hasCerv && midHip ? (origin(S::Neck) - *midHip).norm() : kDefaultTrunk;

  if (hasCerv && f.has(S::Head)) {
    const Eigen::Vector3d vertex =
        origin(S::Head) + f.pose(S::Head).rotation().col(2) * (kVertexPerTrunk * trunkLength);
    add(kHeadMass, vertex, origin(S::Neck), kHeadCom);
  }
  if (hasCerv && midHip && f.has(S::T8) && f.has(S::L3)) {
    add(kUpperTrunkMass, origin(S::Neck), origin(S::T8), kUpperTrunkCom);
    add(kMidTrunkMass, origin(S::T8), origin(S::L3), kMidTrunkCom);
    add(kLowTrunkMass, origin(S::L3), *midHip, kLowTrunkCom);
  } else if (hasCerv && midHip) {
    add(kTrunkMass, origin(S::Neck), *midHip, kTrunkCom);
  }

  for (int side = 0; side < 2; ++side) {
    const bool right = side == 1;
    const S upperArm = right ? S::RightUpperArm : S::LeftUpperArm;
    const S foreArm = right ? S::RightForeArm : S::LeftForeArm;
    const S hand = right ? S::RightHand : S::LeftHand;
    const S upperLeg = right ? S::RightUpperLeg : S::LeftUpperLeg;
    const S lowerLeg = right ? S::RightLowerLeg : S::LeftLowerLeg;
    const S foot = right ? S::RightFoot : S::LeftFoot;
    const S toe = right ? S::RightToe : S::LeftToe;

    if (f.has(upperArm) && f.has(foreArm))
      add(kUpperArmMass, origin(upperArm), origin(foreArm), kUpperArmCom);
    if (f.has(foreArm) && f.has(hand))
      add(kForearmMass, origin(foreArm), origin(hand), kForearmCom);
    if (f.has(hand)) {
      const double forearm =
          f.has(foreArm) ? (origin(hand) - origin(foreArm)).norm() : kDefaultForearm;
      const Eigen::Vector3d met3 =
          origin(hand) - f.pose(hand).rotation().col(2) * (kMet3PerForearm * forearm);
      add(kHandMass, origin(hand), met3, kHandCom);
    }
    if (f.has(upperLeg) && f.has(lowerLeg))
      add(kThighMass, origin(upperLeg), origin(lowerLeg), kThighCom);
    if (f.has(lowerLeg) && f.has(foot)) add(kShankMass, origin(lowerLeg), origin(foot), kShankCom);
    if (f.has(foot)) {
      const double shank =
          f.has(lowerLeg) ? (origin(foot) - origin(lowerLeg)).norm() : kDefaultShank;
      const SE3& fp = f.pose(foot);
      const Eigen::Vector3d heel = fp.actPoint(kHeelPerShank * shank);
      const Eigen::Vector3d tip = f.has(toe) ? f.pose(toe).actPoint(kToeTipFromBallPerShank * shank)
                                             : fp.actPoint(kToeTipFromAnklePerShank * shank);
      add(kFootMass, heel, tip, kFootCom);
    }
  }
  if (mass <= 0)
    throw DataError(
        fmt::format("humanCenterOfMass: frame {} (t = {} s) has none of the segments "
                    "the anthropometric table needs",
                    f.index, f.time));
  return sum / mass;
}

void checkFrameFinite(const HumanFrame& frame, std::string_view origin) {
  if (!std::isfinite(frame.time))
    throw DataError(
        fmt::format("{}: frame {}: time is not finite ({})", origin, frame.index, frame.time));
  for (std::size_t i = 0; i < kNumSegments; ++i) {
    if (!frame.valid.test(i)) continue;
    const SE3& p = frame.poses[i];
    if (!p.rotation().allFinite() || !p.translation().allFinite())
      throw DataError(fmt::format("{}: frame {} (t = {} s): the pose of segment {} is not finite",
                                  origin, frame.index, frame.time, kSegmentNames[i]));
  }
}

}  // namespace mrqp

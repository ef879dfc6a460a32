// Mapping proposals for BVH rigs whose joint names say what they are (Character Creator /
// iClone `CC_Base_*`, Mixamo `mixamorig:*`, CMU's own BVH names, Xsens / this project's 23
// segment names): the joints of each segment, and the file's up axis, units and calibration
// pose read from a frame of the file.

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "mrqp/error.hpp"
#include "mrqp/mocap/bvh.hpp"

namespace mrqp {
namespace {

// Joint names of one rig, indexed by Segment (empty: the rig has none).
struct Rig {
  const char* name;
  std::array<const char*, kNumSegments> joints;
};

// Pelvis L5 L3 T12 T8 Neck Head RShoulder RUpperArm RForeArm RHand LShoulder LUpperArm
// LForeArm LHand RUpperLeg RLowerLeg RFoot RToe LUpperLeg LLowerLeg LFoot LToe.
const std::array<Rig, 4>& rigs() {
  static const std::array<Rig, 4> r{{
      {"Character Creator / iClone (CC_Base_*)",
       {"CC_Base_Pelvis",     "CC_Base_Waist",       "CC_Base_Spine01",   "",
        "CC_Base_Spine02",    "CC_Base_NeckTwist01", "CC_Base_Head",      "CC_Base_R_Clavicle",
        "CC_Base_R_Upperarm", "CC_Base_R_Forearm",   "CC_Base_R_Hand",    "CC_Base_L_Clavicle",
        "CC_Base_L_Upperarm", "CC_Base_L_Forearm",   "CC_Base_L_Hand",    "CC_Base_R_Thigh",
        "CC_Base_R_Calf",     "CC_Base_R_Foot",      "CC_Base_R_ToeBase", "CC_Base_L_Thigh",
        "CC_Base_L_Calf",     "CC_Base_L_Foot",      "CC_Base_L_ToeBase"}},
      {"Mixamo (mixamorig:*)", {"mixamorig:Hips",         "mixamorig:Spine",
                                "mixamorig:Spine1",       "",
                                "mixamorig:Spine2",       "mixamorig:Neck",
                                "mixamorig:Head",         "mixamorig:RightShoulder",
                                "mixamorig:RightArm",     "mixamorig:RightForeArm",
                                "mixamorig:RightHand",    "mixamorig:LeftShoulder",
                                "mixamorig:LeftArm",      "mixamorig:LeftForeArm",
                                "mixamorig:LeftHand",     "mixamorig:RightUpLeg",
                                "mixamorig:RightLeg",     "mixamorig:RightFoot",
                                "mixamorig:RightToeBase", "mixamorig:LeftUpLeg",
                                "mixamorig:LeftLeg",      "mixamorig:LeftFoot",
                                "mixamorig:LeftToeBase"}},
      {"CMU BVH (Hips, LowerBack, ...)",
       {"Hips",     "LowerBack",    "Spine",        "",
        "Spine1",   "Neck",         "Head",         "RightShoulder",
        "RightArm", "RightForeArm", "RightHand",    "LeftShoulder",
        "LeftArm",  "LeftForeArm",  "LeftHand",     "RightUpLeg",
        "RightLeg", "RightFoot",    "RightToeBase", "LeftUpLeg",
        "LeftLeg",  "LeftFoot",     "LeftToeBase"}},
      {"Xsens MVN / mrqp (the 23 segment names)",
       {"Pelvis",
        "L5",
        "L3",
        "T12",
        "T8",
        "Neck",
        "Head",
        "RightShoulder",
        "RightUpperArm",
        "RightForeArm",
        "RightHand",
        "LeftShoulder",
        "LeftUpperArm",
        "LeftForeArm",
        "LeftHand",
        "RightUpperLeg",
        "RightLowerLeg",
        "RightFoot",
        "RightToe",
        "LeftUpperLeg",
        "LeftLowerLeg",
        "LeftFoot",
        "LeftToe"}},
  }};
  return r;
}

// Index in Rig::joints of `s`.
std::size_t slot(Segment s) {
  return static_cast<std::size_t>(s);
}

// The rig whose pelvis, thighs, feet and hands the file has (the most joints found wins).
const Rig* recognise(const BvhData& data, int& found) {
  const Rig* best = nullptr;
  found = 0;
  for (const Rig& rig : rigs()) {
    bool core = true;
    for (Segment s : {Segment::Pelvis, Segment::LeftUpperLeg, Segment::RightUpperLeg,
                      Segment::LeftFoot, Segment::RightFoot, Segment::LeftHand, Segment::RightHand})
      core = core && data.jointIndex(rig.joints[slot(s)]) >= 0;
    int n = 0;
    for (const char* j : rig.joints) n += *j && data.jointIndex(j) >= 0;
    if (core && n > found) best = &rig, found = n;
  }
  return best;
}

// The rig's joint of `s` when the file has it, else "".
std::string jointOf(const BvhData& data, const Rig& rig, Segment s) {
  const char* j = rig.joints[slot(s)];
  return *j && data.jointIndex(j) >= 0 ? j : "";
}

// The pose the actor holds at the frame (its joints' positions `at`, `up` the vertical):
// legs straight down, upper arms hanging (N-pose) or raised sideways (T-pose); "" otherwise,
// with what is not in `why`.
template <class At>
std::string calibrationPose(const At& at, Eigen::Index up, std::string& why) {
  auto down = [&](Segment a, Segment b) {
    const Eigen::Vector3d d = at(b) - at(a);
    return -d[up] / std::max(1e-12, d.norm());
  };
  for (auto [a, b] : {std::pair{Segment::LeftUpperLeg, Segment::LeftLowerLeg},
                      std::pair{Segment::LeftLowerLeg, Segment::LeftFoot},
                      std::pair{Segment::RightUpperLeg, Segment::RightLowerLeg},
                      std::pair{Segment::RightLowerLeg, Segment::RightFoot}})
    if (down(a, b) < 0.95) {
      why = fmt::format("the {} is {:.0f} deg off the vertical", segmentName(a),
                        std::acos(std::clamp(down(a, b), -1.0, 1.0)) * 180 / std::numbers::pi);
      return "";
    }
  const double l = down(Segment::LeftUpperArm, Segment::LeftForeArm);
  const double r = down(Segment::RightUpperArm, Segment::RightForeArm);
  if (l > 0.9 && r > 0.9) return "n-pose";
  if (std::abs(l) < 0.2 && std::abs(r) < 0.2) return "t-pose";
  why = "the upper arms neither hang nor are raised sideways";
  return "";
}

// The segments: section, each with the orientation offset of the calibration frame (when
// there is one), so that the mapping serves every file of the rig, not only this one.
std::string segmentsYaml(const BvhData& data, const Rig& rig, const BvhMappingProposal& p,
                         int frame) {
  BvhMapping m;
  m.source = "the proposed mapping";
  m.upAxis = p.upAxis == "y" ? BvhMapping::UpAxis::Y : BvhMapping::UpAxis::Z;
  m.autoHeading = true;  // as the written mapping: offsets for an actor turned to +x
  for (Segment s : allSegments())
    if (const std::string j = jointOf(data, rig, s); !j.empty()) {
      BvhMapping::Entry e;
      e.joint = j;
      m.segments[static_cast<std::size_t>(s)] = e;
    }
  std::array<Eigen::Matrix3d, kNumSegments> offsets;
  if (!p.pose.empty())
    offsets = calibrationOffsets(data, m, frame,
                                 p.pose == "t-pose" ? BvhMapping::CalibrationPose::TPose
                                                    : BvhMapping::CalibrationPose::NPose);
  std::string yaml = "segments:\n";
  for (Segment s : allSegments()) {
    const std::string j = jointOf(data, rig, s);
    if (j.empty()) {
      yaml += fmt::format("  # {}: no joint in this rig\n", segmentName(s));
    } else if (p.pose.empty()) {
      yaml += fmt::format("  {}: {}\n", segmentName(s), j);
    } else {
      const Eigen::Vector3d a = matrixToRpy(offsets[static_cast<std::size_t>(s)]);
      yaml += fmt::format("  {}: {{joint: {}, rpy: [{:.4f}, {:.4f}, {:.4f}]}}\n", segmentName(s), j,
                          a.x(), a.y(), a.z());
    }
  }
  return yaml;
}

}  // namespace

BvhMappingProposal proposeBvhMapping(const BvhData& data, int frame) {
  int found = 0;
  const Rig* rig = recognise(data, found);
  if (!rig) {
    std::string names;
    for (const Rig& r : rigs()) names += fmt::format("{}{}", names.empty() ? "" : "; ", r.name);
    throw DataError(fmt::format(
        "{}: the joint names are none of the rigs mrqp knows ({}): write the mapping by hand "
        "(docs/mocap.md)",
        data.source, names));
  }
  if (frame < 0 || static_cast<std::size_t>(frame) >= data.numFrames())
    throw DataError(
        fmt::format("{}: no frame {} (the file has {})", data.source, frame, data.numFrames()));
  std::vector<SE3> g;
  data.globalTransforms(static_cast<std::size_t>(frame), g);
  auto at = [&](Segment s) {
    return g[static_cast<std::size_t>(data.jointIndex(rig->joints[slot(s)]))].translation();
  };
  BvhMappingProposal p;
  p.rig = rig->name;
  p.found = found;
  // Up: the axis the pelvis-to-head line runs along (a head joint, else the neck's).
  const Segment top = jointOf(data, *rig, Segment::Head).empty() ? Segment::Neck : Segment::Head;
  const Eigen::Vector3d up = at(top) - at(Segment::Pelvis);
  Eigen::Index axis = 0;
  up.cwiseAbs().maxCoeff(&axis);
  if (axis == 0 || up[axis] < 0)
    throw DataError(fmt::format(
        "{}: frame {}: the head is not above the pelvis along y or z (pelvis to head {:.3g} "
        "{:.3g} {:.3g}): the actor is not upright in it; try another --frame",
        data.source, frame, up.x(), up.y(), up.z()));
  p.upAxis = std::string(1, axis == 1 ? 'y' : 'z');
  // Units from the pelvis height above the feet (a human's is ~0.9 m).
  const double hip = at(Segment::Pelvis)[axis] -
                     std::min(at(Segment::LeftFoot)[axis], at(Segment::RightFoot)[axis]);
  p.units = std::string(hip > 200 ? "mm" : hip > 20 ? "cm" : "m");
  p.pose = calibrationPose(at, axis, p.why);
  std::string yaml = fmt::format(
      "# BVH joints -> human segments, proposed by `mrqp mapping --propose` for {}\n"
      "# ({} rig, {} of its joints found). Review it: docs/mocap.md has every key.\n"
      "up_axis: {}\nunits: {}\n"
      "# The actor faces +x at the first frame (from the hips).\nheading: auto\n"
      "# The floor: the lowest sole points over the recording.\nfloor: auto\n",
      data.source, rig->name, found, p.upAxis, p.units);
  if (p.pose.empty())
    yaml += fmt::format(
        "# NO ORIENTATION OFFSETS: frame {} is no calibration pose ({}), so the segments\n"
        "# below keep the rig's zero pose. Propose from a frame (--frame) or another file of\n"
        "# this rig where the actor stands straight in an N-pose or a T-pose.\n",
        frame, p.why);
  else
    yaml += fmt::format(
        "# Orientation offsets (rpy) from frame {} of {}, an {}: they are the rig's,\n"
        "# so this mapping serves every file of this rig.\n",
        frame, data.source, p.pose == "t-pose" ? "T-pose" : "N-pose");
  yaml += segmentsYaml(data, *rig, p, frame);
  p.yaml = std::move(yaml);
  return p;
}

}  // namespace mrqp

#include "mrqp/demo_gen/human_poser.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mrqp/error.hpp"

namespace mrqp::demo_gen {
namespace {

using S = Segment;

std::size_t idx(Segment s) {
  return static_cast<std::size_t>(s);
}

Eigen::Vector3d mirror(const Eigen::Vector3d& v, Side side) {
  return side == Side::Left ? v : Eigen::Vector3d(v.x(), -v.y(), v.z());
}

struct Limb {
  Segment upper, lower, end;
};
Limb leg(Side s) {
  return s == Side::Left ? Limb{S::LeftUpperLeg, S::LeftLowerLeg, S::LeftFoot}
                         : Limb{S::RightUpperLeg, S::RightLowerLeg, S::RightFoot};
}
Limb arm(Side s) {
  return s == Side::Left ? Limb{S::LeftUpperArm, S::LeftForeArm, S::LeftHand}
                         : Limb{S::RightUpperArm, S::RightForeArm, S::RightHand};
}
Segment shoulder(Side s) {
  return s == Side::Left ? S::LeftShoulder : S::RightShoulder;
}

// A unit vector perpendicular to `axis`, as close as possible to `hint`.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& axis, const Eigen::Vector3d& hint) {
  Eigen::Vector3d h = hint - hint.dot(axis) * axis;
  if (h.norm() < 1e-9) {
    // Hint along the axis: any perpendicular keeps the solution defined.
    h = axis.unitOrthogonal();
  }
  return h.normalized();
}

// Frame with z = `z` and x = the part of `x` perpendicular to it.
Eigen::Matrix3d frameZX(const Eigen::Vector3d& z, const Eigen::Vector3d& x) {
  Eigen::Matrix3d R;
  const Eigen::Vector3d zz = z.normalized();
  const Eigen::Vector3d xx = perpendicular(zz, x);
  R.col(0) = xx;
  R.col(1) = zz.cross(xx);
  R.col(2) = zz;
  return R;
}

// Two-link IK: the middle joint of a chain from `root` to `target` with link lengths l1, l2,
// displaced from the root-target line toward `bend`.
struct TwoLink {
  Eigen::Vector3d joint;    // middle joint position
  Eigen::Vector3d reached;  // end position (the target, or the closest reachable point)
  Eigen::Vector3d side;     // unit vector perpendicular to the first link, in the chain's
                            // plane, on the side the middle joint is pushed to
  double excess = 0;        // how far the target is out of reach
};
TwoLink twoLink(const Eigen::Vector3d& root, const Eigen::Vector3d& target, double l1, double l2,
                const Eigen::Vector3d& bend) {
  TwoLink out;
  const Eigen::Vector3d d = target - root;
  double dist = d.norm();
  const Eigen::Vector3d dir = dist > 1e-12 ? Eigen::Vector3d(d / dist) : Eigen::Vector3d(0, 0, -1);
  if (dist > l1 + l2) {
    out.excess = dist - (l1 + l2);
    dist = l1 + l2;
  }
  const double minDist = std::abs(l1 - l2) + 1e-6;
  if (dist < minDist) {
    out.excess = minDist - dist;
    dist = minDist;
  }
  out.reached = root + dist * dir;
  const double a = (l1 * l1 - l2 * l2 + dist * dist) / (2 * dist);
  const double r = std::sqrt(std::max(0.0, l1 * l1 - a * a));
  const Eigen::Vector3d h = perpendicular(dir, bend);
  out.joint = root + a * dir + r * h;
  // (a h - r dir) / l1 is the first link's direction (a dir + r h) / l1 turned by 90 degrees
  // in the plane: continuous as the chain straightens (r -> 0, side -> h).
  out.side = (a * h - r * dir).normalized();
  return out;
}

}  // namespace

HumanPoser::HumanPoser(const HumanDimensions& d) : model_(d) {
  offsets_.fill(Eigen::Vector3d::Zero());
  const auto set = [&](Segment s, const Eigen::Vector3d& v) { offsets_[idx(s)] = v; };
  set(S::L5, {0, 0, d.lumbar[0]});
  set(S::L3, {0, 0, d.lumbar[1]});
  set(S::T12, {0, 0, d.lumbar[2]});
  set(S::T8, {0, 0, d.lumbar[3]});
  set(S::Neck, {0, 0, d.t8ToNeck});
  set(S::Head, {0, 0, d.neck});
  for (Side side : {Side::Left, Side::Right}) {
    const Limb a = arm(side), l = leg(side);
    set(shoulder(side), mirror(d.t8ToShoulder, side));
    set(a.upper, mirror(d.shoulderToArm, side));
    set(a.lower, {0, 0, -d.upperArm});
    set(a.end, {0, 0, -d.forearm});
    set(l.upper, mirror({0, d.hipHalfWidth, 0}, side));
    set(l.lower, {0, 0, -d.thigh});
    set(l.end, {0, 0, -d.shank});
    set(side == Side::Left ? S::LeftToe : S::RightToe, mirror(d.ankleToBall, side));
  }
  if (d.hipHeight - d.thigh - d.shank + d.ankleToHeel.z() < -1e-9 ||
      d.hipHeight - d.thigh - d.shank <= 0)
    throw Error("HumanDimensions: the legs are longer than the hip height allows");
}

void HumanPoser::forwardKinematics(const HumanPose& pose, HumanFrame& out) const {
  // MVNX order lists parents before children.
  for (Segment s : allSegments()) {
    const auto parent = segmentParent(s);
    if (!parent) {
      out.poses[idx(s)] = pose.pelvis;
    } else {
      const SE3& p = out.poses[idx(*parent)];
      out.poses[idx(s)] = SE3(p.rotation() * pose[s], p.actPoint(offsets_[idx(s)]));
    }
  }
  out.valid.set();
}

HumanPose HumanPoser::nPose() const {
  HumanPose p;
  p.pelvis = SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, dimensions().hipHeight));
  return p;
}

SE3 HumanPoser::standingFoot(Side side) const {
  const HumanDimensions& d = dimensions();
  return SE3(Eigen::Matrix3d::Identity(),
             Eigen::Vector3d(0, side == Side::Left ? d.hipHalfWidth : -d.hipHalfWidth,
                             d.hipHeight - d.thigh - d.shank));
}

double HumanPoser::solveLeg(Side side, HumanPose& pose, const SE3& foot,
                            const std::optional<Eigen::Vector3d>& kneeHint) const {
  const Limb l = leg(side);
  const Eigen::Vector3d hip = pose.pelvis.actPoint(offsets_[idx(l.upper)]);
  const Eigen::Vector3d hint = kneeHint.value_or(foot.rotation().col(0));
  const TwoLink ik = twoLink(hip, foot.translation(), dimensions().thigh, dimensions().shank, hint);
  // The knee is a hinge about the thigh's y axis and flexes the shank toward the thigh's -x:
  // the thigh's x points to the side the knee is pushed to, and the shank shares its y.
  const Eigen::Matrix3d thigh = frameZX(hip - ik.joint, ik.side);
  Eigen::Matrix3d shank;
  shank.col(1) = thigh.col(1);
  shank.col(2) = (ik.joint - ik.reached).normalized();
  shank.col(0) = shank.col(1).cross(shank.col(2));
  pose[l.upper] = pose.pelvis.rotation().transpose() * thigh;
  pose[l.lower] = thigh.transpose() * shank;
  pose[l.end] = shank.transpose() * foot.rotation();
  return ik.excess;
}

double HumanPoser::solveArm(Side side, HumanPose& pose, const HumanFrame& frame, const SE3& wrist,
                            const std::optional<Eigen::Vector3d>& elbowHint) const {
  const Limb a = arm(side);
  const SE3& sh = frame.pose(shoulder(side));
  const Eigen::Vector3d root = sh.actPoint(offsets_[idx(a.upper)]);
  const Eigen::Vector3d hint =
      elbowHint.value_or(Eigen::Vector3d(-0.35, side == Side::Left ? 0.6 : -0.6, -0.7));
  const TwoLink ik =
      twoLink(root, wrist.translation(), dimensions().upperArm, dimensions().forearm, hint);
  // The elbow flexes about the upper arm's y and swings the forearm toward the upper arm's
  // +x, which is opposite to the side the elbow is pushed to.
  const Eigen::Matrix3d upper = frameZX(root - ik.joint, -ik.side);
  Eigen::Matrix3d fore;
  fore.col(1) = upper.col(1);
  fore.col(2) = (ik.joint - ik.reached).normalized();
  fore.col(0) = fore.col(1).cross(fore.col(2));
  pose[a.upper] = sh.rotation().transpose() * upper;
  pose[a.lower] = upper.transpose() * fore;
  pose[a.end] = fore.transpose() * wrist.rotation();
  return ik.excess;
}

void HumanPoser::solve(const PostureGoal& goal, HumanPose& pose, HumanFrame& frame) const {
  pose = HumanPose();
  pose.pelvis = goal.pelvis;
  const Eigen::Matrix3d trunk = rpyToMatrix(goal.trunk / 4);
  for (Segment s : {S::L5, S::L3, S::T12, S::T8}) pose[s] = trunk;
  const Eigen::Matrix3d neck = rpyToMatrix(goal.neck / 2);
  pose[S::Neck] = neck;
  pose[S::Head] = neck;
  for (Side side : {Side::Left, Side::Right})
    pose[shoulder(side)] = rpyToMatrix(goal.shoulders[sideIndex(side)]);
  // Relaxed arms hang with gravity: their rotation is given in the trunk's heading frame
  // (world vertical, the chest's yaw), which the pelvis translations of the balance loop
  // below do not change.
  forwardKinematics(pose, frame);
  const Eigen::Vector3d chest = frame.pose(S::T8).rotation().col(0);
  const Eigen::Matrix3d heading =
      Eigen::AngleAxisd(std::atan2(chest.y(), chest.x()), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  std::array<Eigen::Matrix3d, 2> relaxedUpper;
  for (Side side : {Side::Left, Side::Right}) {
    const std::size_t k = sideIndex(side);
    relaxedUpper[k] = frame.pose(shoulder(side)).rotation().transpose() * heading *
                      rpyToMatrix(goal.relaxedArm[k]);
    pose[arm(side).upper] = relaxedUpper[k];
    pose[arm(side).lower] = rpyToMatrix(Eigen::Vector3d(0, -goal.relaxedElbow[k], 0));
  }
  const double bodyMass = dimensions().mass;
  double excess = 0;
  std::string failing;
  for (int iter = 0;; ++iter) {
    excess = 0;
    failing.clear();
    for (Side side : {Side::Left, Side::Right}) {
      const double e = solveLeg(side, pose, goal.feet[sideIndex(side)]);
      if (e > excess) {
        excess = e;
        failing = side == Side::Left ? "left leg" : "right leg";
      }
    }
    // Arms need the trunk's FK; relaxed arms are already set, reaching arms are blended.
    forwardKinematics(pose, frame);
    bool armsChanged = false;
    for (Side side : {Side::Left, Side::Right}) {
      const HandGoal& h = goal.hands[sideIndex(side)];
      if (h.weight <= 0) continue;
      const Limb a = arm(side);
      HumanPose relaxed = pose;
      relaxed[a.upper] = relaxedUpper[sideIndex(side)];
      relaxed[a.lower] = rpyToMatrix(Eigen::Vector3d(0, -goal.relaxedElbow[sideIndex(side)], 0));
      relaxed[a.end] = Eigen::Matrix3d::Identity();
      HumanFrame rf;
      forwardKinematics(relaxed, rf);
      const SE3& r = rf.pose(a.end);
      const double w = std::min(h.weight, 1.0);
      const Eigen::Quaterniond q =
          Eigen::Quaterniond(r.rotation()).slerp(w, Eigen::Quaterniond(h.wrist.rotation()));
      const SE3 target(q.toRotationMatrix(), (1 - w) * r.translation() + w * h.wrist.translation());
      const double e = solveArm(side, pose, frame, target, h.elbowHint);
      // While blending, a target beyond reach just stretches the arm toward it; only a
      // fully weighted goal must be reached exactly.
      if (w >= 1 && e > excess) {
        excess = e;
        failing = side == Side::Left ? "left arm" : "right arm";
      }
      armsChanged = true;
    }
    if (armsChanged) forwardKinematics(pose, frame);
    if (!goal.comTarget) break;
    const Eigen::Vector3d com =
        (bodyMass * humanCenterOfMass(frame) + goal.extraMass * goal.extraMassPosition) /
        (bodyMass + goal.extraMass);
    const Eigen::Vector2d err = *goal.comTarget - com.head<2>();
    if (err.norm() < 1e-7) break;
    if (iter >= 60)
      throw Error(
          fmt::format("posture: the centre of mass balance did not converge (still {:.4f} m "
                      "from its target)",
                      err.norm()));
    // The CoM moves by less than the pelvis (feet and reaching hands stay), so a unit gain
    // converges without overshoot.
    pose.pelvis.translation().head<2>() += err;
  }
  if (excess > 1e-9)
    throw Error(fmt::format("posture: the {} goal is {:.4f} m out of reach", failing, excess));
}

SE3 HumanPoser::segmentForContact(std::string_view robotSurface, const SE3& contact) const {
  return contact * model_.contactInSegment(robotSurface).second.inverse();
}

}  // namespace mrqp::demo_gen

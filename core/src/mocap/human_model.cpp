#include "mrqp/mocap/human_model.hpp"

#include <fmt/format.h>

#include "mrqp/error.hpp"

namespace mrqp {
namespace {

using S = Segment;

// Which hand a contact frame is on (the palm and grip vectors are the right hand's).
enum class Hand { Left, Right };

}  // namespace

HumanModel::HumanModel(const HumanDimensions& d) : dims_(d) {}

std::pair<Segment, SE3> HumanModel::contactInSegment(std::string_view name) const {
  const auto palmFrame = [](Hand side) {
    // x toward the fingers (hand -z), z out of the palm (right hand +y, left hand -y).
    Eigen::Matrix3d R;
    const double s = side == Hand::Right ? 1.0 : -1.0;
    R.col(0) = Eigen::Vector3d(0, 0, -1);
    R.col(2) = Eigen::Vector3d(0, s, 0);
    R.col(1) = R.col(2).cross(R.col(0));
    return R;
  };
  const auto mirrorHand = [](const Eigen::Vector3d& v, Hand side) {
    return side == Hand::Right ? v : Eigen::Vector3d(v.x(), -v.y(), v.z());
  };
  const Eigen::Vector3d sole(
      (dims_.ankleToHeel.x() + dims_.ankleToBall.x() + dims_.ballToToeTip.x()) / 2, 0.0,
      dims_.ankleToHeel.z());
  const Eigen::Matrix3d soleR = Eigen::Vector3d(1, -1, -1).asDiagonal();
  if (name == "LeftFoot") return {S::LeftFoot, SE3(soleR, sole)};
  if (name == "RightFoot") return {S::RightFoot, SE3(soleR, sole)};
  if (name == "LeftHand")
    return {S::LeftHand, SE3(palmFrame(Hand::Left), mirrorHand(dims_.palm, Hand::Left))};
  if (name == "RightHand") return {S::RightHand, SE3(palmFrame(Hand::Right), dims_.palm)};
  if (name == "LeftGripper")
    return {S::LeftHand, SE3(palmFrame(Hand::Left), mirrorHand(dims_.grip, Hand::Left))};
  if (name == "RightGripper") return {S::RightHand, SE3(palmFrame(Hand::Right), dims_.grip)};
  throw Error(
      fmt::format("no human contact frame '{}' (expected LeftFoot, RightFoot, LeftHand, "
                  "RightHand, LeftGripper or RightGripper)",
                  name));
}

SE3 HumanModel::contactFrame(const HumanFrame& frame, std::string_view robotSurface) const {
  const auto [segment, local] = contactInSegment(robotSurface);
  return frame.pose(segment) * local;
}

}  // namespace mrqp

#pragma once
/// @file
/// Contact surfaces proposed from a robot's collision geometry (`mrqp model --propose-surfaces`):
/// soles on the lowest faces of the feet, palms on the most medial faces of the hands, each a
/// rectangle on a face of the boxes the simulators collide (meshes become their bounds).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mrqp/model/model.hpp"

namespace mrqp {

/// One proposed surface: a rectangle on a collision box's face, in the frame of `link`.
struct ProposedSurface {
  std::string name;  ///< LeftFoot, RightFoot, LeftHand, RightHand.
  std::string link;  ///< The link of the collision geometry it lies on.
  SE3 placement;     ///< Surface frame in the link frame (z out of the face).
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  ///< Rectangle (x, y), 90 % of the face.
  std::string why;                                 ///< Which box and face, for the YAML's comments.
};

/// Soles: on each side (the root's y), the face of the lowest collision box facing down.
/// Palms: on each side, among the links of the lowest body outside the legs (the hand, its
/// parent and its children), the face facing the body's midline that stands out most toward
/// it. Surface x points forward (world +x) at `q`; y = z x x (up the left hand, down the right
/// one, as the project's conventions and the human's palms). Throws Error naming what is
/// missing (no collision geometry, no foot on a side).
std::vector<ProposedSurface> proposeSurfaces(const Model& model, const Eigen::VectorXd& q);

/// The surfaces file of `surfaces` (the format loadSurfaces reads), with a comment per
/// surface saying where it came from.
std::string surfacesYaml(const std::vector<ProposedSurface>& surfaces, const std::string& header);

}  // namespace mrqp
